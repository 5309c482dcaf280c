"""The CRC-16 of Protocol 2.0 as linear algebra, to check many overlapping frames cheaply.

The register update r' = r·x⁸ + b·x¹⁶ (mod P = x¹⁶ + x¹⁵ + x² + 1, see ``protocol.crc16``) is
linear over GF(2), which gives the two facts the stream parser lives on:

* the CRC of ``buf[i:j]`` from zero is ``R(j) ^ R(i)·x^(8(j−i))`` for any running register
  R over the buffer (:func:`times_x8`), so each candidate frame costs a few look-ups, not a pass
  over its bytes;
* the running register of a whole block comes out of one cumulative XOR (:func:`block_sums`):
  with V(k) = ⊕_{t<k} b_t·x^(8−8t), R(k) = (R(0) ⊕ V(k))·x^(8k).

x has order 32767 modulo P (P = (x+1)(x¹⁵+x+1), the second factor primitive), so exponents are
taken modulo 32767 and split as 128·q + r: a product by x^(8m) is two small table look-ups.
"""

from __future__ import annotations

from array import array

import numpy as np
import numpy.typing as npt

_POLY = 0x18005
#: The multiplicative order of x modulo P.
ORDER = 32767


def _mul(a: int, b: int) -> int:
    """a·b mod P (carry-less)."""
    out = 0
    while b:
        if b & 1:
            out ^= a
        b >>= 1
        a <<= 1
        if a & 0x10000:
            a ^= _POLY
    return out


def _powers(step: int, count: int) -> list[int]:
    """x^(step·k) mod P for k = 0 … count−1."""
    base, x, e = 1, 2, step % ORDER
    while e:
        if e & 1:
            base = _mul(base, x)
        x, e = _mul(x, x), e >> 1
    out, value = [], 1
    for _ in range(count):
        out.append(value)
        value = _mul(value, base)
    return out


def _rows(factors: list[int]) -> npt.NDArray[np.uint16]:
    """``rows[k, v] = v·factors[k]`` for every byte v (a product is linear in v)."""
    basis = np.array(factors, dtype=np.uint32)
    v = np.arange(256, dtype=np.uint32)
    rows = np.zeros((len(factors), 256), dtype=np.uint32)
    for bit in range(8):
        rows ^= ((v >> bit) & 1)[None, :] * basis[:, None]
        basis = np.left_shift(basis, 1, dtype=np.uint32)
        basis ^= np.where(basis & 0x10000, _POLY, 0).astype(np.uint32)
    return rows.astype(np.uint16)


def _word_rows(factors: list[int]) -> npt.NDArray[np.uint16]:
    """``rows[k, lo] ^ rows[k, 256 + hi]`` = (lo + hi·x⁸)·factors[k]: a 16-bit product."""
    return np.concatenate([_rows(factors), _rows([_mul(f, 0x100) for f in factors])], axis=1)


# y·x^(8m), m = 128q + r: ((y_lo·x^(8r)) ⊕ (y_hi·x^(8(r+1))))·x^(1024q).
_UP_R = _rows(_powers(8, 129))
_UP_Q = _word_rows(_powers(1024, 256))
# b·x^(8−8t), t = 128q + r: (b·x^(8−8r))·x^(−1024q).
_DOWN_R = _rows([_mul(p, 0x100) for p in _powers(-8, 128)])
_DOWN_Q = _word_rows(_powers(-1024, 256))
_UP_R_NP, _UP_Q_NP = _UP_R.ravel(), _UP_Q.ravel()
_DOWN_R_NP, _DOWN_Q_NP = _DOWN_R.ravel(), _DOWN_Q.ravel()
# Index parts of t = 128q + r for two periods of t, so that any window of ORDER is a slice.
_T_R8 = np.tile((np.arange(ORDER, dtype=np.intp) & 127) << 8, 2)
_T_Q9 = np.tile((np.arange(ORDER, dtype=np.intp) >> 7) << 9, 2)
# Plain arrays for the scalar path: indexing them is several times faster than NumPy's.
_UP_R_FLAT = array("H", _UP_R.tobytes())
_UP_Q_FLAT = array("H", _UP_Q.tobytes())


def times_x8(value: int, n: int) -> int:
    """``value·x^(8n)`` mod P: the register ``value`` after ``n`` zero bytes."""
    q, r = divmod(n % ORDER, 128)
    w = _UP_R_FLAT[r << 8 | value & 0xFF] ^ _UP_R_FLAT[(r + 1) << 8 | value >> 8]
    return _UP_Q_FLAT[q << 9 | w & 0xFF] ^ _UP_Q_FLAT[q << 9 | 256 | w >> 8]


def times_x8_array(values: npt.NDArray[np.uint16], n: npt.NDArray[np.int64]
                   ) -> npt.NDArray[np.uint16]:
    """:func:`times_x8` element by element."""
    q, r = np.divmod(n % ORDER, 128)
    r8 = r << 8
    w = _UP_R_NP.take(r8 + (values & 0xFF)) ^ _UP_R_NP.take(r8 + 256 + (values >> 8))
    q9 = q << 9
    return _UP_Q_NP.take(q9 + (w & 0xFF)) ^ _UP_Q_NP.take(q9 + 256 + (w >> 8))


def block_sums(data: npt.NDArray[np.uint8], t0: int = 0, v0: int = 0) -> npt.NDArray[np.uint16]:
    """V(k) = v0 ⊕ (⊕_{t<k} b_t·x^(8−8(t0+t))) for k = 0 … len(data).

    With ``t0 = v0 = 0``: the register after k bytes fed from register R(0) is
    (R(0) ⊕ V(k))·x^(8k), and the CRC from zero of ``data[i:j]`` is (V(j) ⊕ V(i))·x^(8j).
    ``t0`` and ``v0`` continue the sums of bytes that came before (``t0`` of them, summing to
    ``v0``).
    """
    out = np.empty(len(data) + 1, dtype=np.uint16)
    out[0] = v0
    s = t0 % ORDER  # t is taken modulo the order of x
    for lo in range(0, len(data), ORDER):
        block = data[lo:lo + ORDER]
        n = len(block)
        w = _DOWN_R_NP.take(_T_R8[s:s + n] + block)
        terms = _DOWN_Q_NP.take(_T_Q9[s:s + n] + (w & 0xFF)) ^ _DOWN_Q_NP.take(
            _T_Q9[s:s + n] + 256 + (w >> 8))
        terms[0] ^= out[lo]
        np.bitwise_xor.accumulate(terms, out=out[lo + 1:lo + n + 1])
    return out
