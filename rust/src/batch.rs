//! Batch inverse and forward kinematics written straight into the caller's output columns.
//!
//! A batch is memory-bound: per point it reads 16 bytes and writes 36 (four float64 columns and
//! a uint32 reason code). So every output is written exactly once, in parallel chunks whose
//! first touch of a page happens on the thread that fills it; nothing is staged in a Vec and
//! unzipped. Each chunk runs a straight-line loop over [`solve_ik`] / [`solve_fk`] (inlined,
//! with the library-free `atan2` of `trig.rs`) that LLVM vectorises, compiled per instruction
//! set (`simd.rs`). The check of the input (finite, within ±[`MAX_COORDINATE`]) is fused into the
//! same pass.
//!
//! The only constraint that is not straight-line code is the rod interference of designs whose
//! limbs share a plane (segment distances); it runs as a second, scalar pass over the chunk.

use crate::cancel::Cancel;
use crate::constraints::{height_interference, height_placement, interference, placement, strokes};
use crate::design::Design;
use crate::error::MAX_COORDINATE;
use crate::kinematics::{rod_run, solve_fk, solve_ik, AssemblyMode};
use crate::reason::Reason;
use crate::simd::multiversion;
use rayon::prelude::*;

/// Points per parallel task: 8192 points are 416 KiB of input and output, big enough to amortise
/// a task and small enough to balance two to a few dozen threads.
pub const CHUNK: usize = 8192;

/// The output columns of an n-point batch: four value columns (x_A5, x_B5, θ1, θ2 for the
/// inverse kinematics; x_P, y_P, θ1, θ2 for the forward) and the reason codes, each of length n.
pub struct Columns<'a> {
    /// The value columns; NaN where the reason is not 0.
    pub values: [&'a mut [f64]; 4],
    /// The reason bits per point (0 = feasible).
    pub reason: &'a mut [u32],
}

impl Columns<'_> {
    fn len(&self) -> usize {
        self.reason.len()
    }
}

/// The inverse kinematics of `points` (x_P, y_P interleaved, C order of an (n, 2) array) into
/// `out`, with every joint limit when `check_limits`. Runs on rayon when `parallel`.
///
/// Returns `Err(k)` with the flat index of the first input that is not a finite number within
/// ±[`MAX_COORDINATE`]; `out` is then unspecified. Once `cancel` is set the chunks not yet begun
/// are skipped, and `out` is unspecified too: the caller reads `cancel` afterwards.
///
/// # Panics
/// When `points.len()` is not twice the length of every output column.
pub fn ik(
    d: &Design,
    points: &[f64],
    check_limits: bool,
    out: Columns<'_>,
    parallel: bool,
    cancel: &Cancel,
) -> Result<(), usize> {
    run(points, out, parallel, cancel, |p, [a, b, c, e], r| {
        let finite = ik_chunk(d, p, check_limits, a, b, c, e, r);
        if check_limits && d.limbs_coplanar() {
            // The scalar pass: interference of the reachable points, from their height alone as
            // `check_ik` takes it (the other bits are set).
            for (i, code) in r.iter_mut().enumerate() {
                if *code & (Reason::REACH_A.0 | Reason::REACH_B.0) == 0 {
                    *code |= height_interference(d, p[2 * i + 1]).0;
                    if *code != 0 {
                        [a[i], b[i], c[i], e[i]] = [f64::NAN; 4];
                    }
                }
            }
        }
        finite
    })
}

/// The forward kinematics of `joints` (x_A5, x_B5 interleaved) in `mode` into `out`; as [`ik`].
///
/// # Panics
/// When `joints.len()` is not twice the length of every output column.
pub fn fk(
    d: &Design,
    joints: &[f64],
    mode: AssemblyMode,
    check_limits: bool,
    out: Columns<'_>,
    parallel: bool,
    cancel: &Cancel,
) -> Result<(), usize> {
    run(joints, out, parallel, cancel, |p, [a, b, c, e], r| {
        let finite = fk_chunk(d, p, mode, check_limits, a, b, c, e, r);
        if check_limits && d.limbs_coplanar() {
            for (i, code) in r.iter_mut().enumerate() {
                if *code & Reason::NO_ASSEMBLY.0 == 0 {
                    let (q, _) = solve_fk(d, p[2 * i], p[2 * i + 1], mode);
                    *code |= interference(d, &q).0;
                    if *code != 0 {
                        [a[i], b[i], c[i], e[i]] = [f64::NAN; 4];
                    }
                }
            }
        }
        finite
    })
}

type Chunk<'a> = (&'a [f64], [&'a mut [f64]; 4], &'a mut [u32]);

/// Splits input and outputs into matching chunks and runs `f` on each (in parallel when asked).
fn run<F>(input: &[f64], out: Columns<'_>, parallel: bool, cancel: &Cancel, f: F) -> Result<(), usize>
where
    F: Fn(&[f64], [&mut [f64]; 4], &mut [u32]) -> bool + Sync,
{
    let f = |p: &[f64], v: [&mut [f64]; 4], r: &mut [u32]| cancel.is_cancelled() || f(p, v, r);
    let n = out.len();
    assert!(input.len() == 2 * n && out.values.iter().all(|v| v.len() == n), "one output row per input row");
    let Columns { values: [a, b, c, e], reason } = out;
    let finite = if parallel {
        let chunks = (
            input.par_chunks(2 * CHUNK),
            a.par_chunks_mut(CHUNK),
            b.par_chunks_mut(CHUNK),
            c.par_chunks_mut(CHUNK),
            e.par_chunks_mut(CHUNK),
            reason.par_chunks_mut(CHUNK),
        );
        // `reduce`, not `all`: every chunk is written even when one holds a non-finite input.
        chunks.into_par_iter().map(|(p, a, b, c, e, r)| f(p, [a, b, c, e], r)).reduce(|| true, |x, y| x && y)
    } else {
        let chunks: Vec<Chunk> = input
            .chunks(2 * CHUNK)
            .zip(a.chunks_mut(CHUNK))
            .zip(b.chunks_mut(CHUNK))
            .zip(c.chunks_mut(CHUNK))
            .zip(e.chunks_mut(CHUNK))
            .zip(reason.chunks_mut(CHUNK))
            .map(|(((((p, a), b), c), e), r)| (p, [a, b, c, e], r))
            .collect();
        chunks.into_iter().fold(true, |ok, (p, v, r)| f(p, v, r) && ok)
    };
    if finite {
        Ok(())
    } else {
        Err(input.iter().position(|v| !(v.abs() <= MAX_COORDINATE)).expect("an input out of range was seen"))
    }
}

multiversion! {
    /// One chunk of [`ik`] without the interference: true when every input was in range.
    #[allow(clippy::too_many_arguments)]
    fn ik_chunk(d: &Design, p: &[f64], check: bool, a: &mut [f64], b: &mut [f64], t1: &mut [f64], t2: &mut [f64], r: &mut [u32]) -> bool {
        let mut finite = true;
        // Iterators, not indices: no bounds check is left in the loop, so LLVM vectorises it.
        let rows = p.chunks_exact(2).zip(a.iter_mut().zip(b.iter_mut())).zip(t1.iter_mut().zip(t2.iter_mut())).zip(r);
        for (((pt, (a, b)), (t1, t2)), r) in rows {
            let (x, y) = (pt[0], pt[1]);
            finite &= (x.abs() <= MAX_COORDINATE) & (y.abs() <= MAX_COORDINATE);
            let (q, reach) = solve_ik(d, x, y);
            let code = if check && reach.is_ok() {
                let (c1, c2) = (rod_run(d.l2, y), rod_run(d.l4, y));
                strokes(d, q.x_a5, q.x_b5) | height_placement(d, c1, c2, q.theta1, q.theta2)
            } else {
                reach
            };
            let ok = code.is_ok();
            *a = if ok { q.x_a5 } else { f64::NAN };
            *b = if ok { q.x_b5 } else { f64::NAN };
            *t1 = if ok { q.theta1 } else { f64::NAN };
            *t2 = if ok { q.theta2 } else { f64::NAN };
            *r = code.0;
        }
        finite
    }
}

multiversion! {
    /// One chunk of [`fk`] without the interference: true when every input was in range.
    #[allow(clippy::too_many_arguments)]
    fn fk_chunk(d: &Design, p: &[f64], mode: AssemblyMode, check: bool, x: &mut [f64], y: &mut [f64], t1: &mut [f64], t2: &mut [f64], r: &mut [u32]) -> bool {
        let mut finite = true;
        let rows = p.chunks_exact(2).zip(x.iter_mut().zip(y.iter_mut())).zip(t1.iter_mut().zip(t2.iter_mut())).zip(r);
        for (((pt, (x, y)), (t1, t2)), r) in rows {
            let (xa, xb) = (pt[0], pt[1]);
            finite &= (xa.abs() <= MAX_COORDINATE) & (xb.abs() <= MAX_COORDINATE);
            let (q, assembly) = solve_fk(d, xa, xb, mode);
            let code = if check && assembly.is_ok() {
                strokes(d, xa, xb) | placement(d, q.x_p, xa, xb, q.theta1, q.theta2)
            } else {
                assembly
            };
            let ok = code.is_ok();
            *x = if ok { q.x_p } else { f64::NAN };
            *y = if ok { q.y_p } else { f64::NAN };
            *t1 = if ok { q.theta1 } else { f64::NAN };
            *t2 = if ok { q.theta2 } else { f64::NAN };
            *r = code.0;
        }
        finite
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::constraints::{check, check_ik};

    fn designs() -> Vec<Design> {
        vec![
            Design::paper(),
            Design::with_lengths(220.0, 90.0, 15.0, 120.0, 25.0, 7.0, 4.0, [0, 0]).unwrap(),
            Design::with_lengths(300.0, 100.0, 20.0, 100.0, 20.0, 1.5, 4.0, [0, 0]).unwrap(),
        ]
    }

    /// n pseudo-random points over [−10, L1 + 10] × [−10, max(L2, L4) + 10].
    fn points(d: &Design, n: usize) -> Vec<f64> {
        let mut s: u64 = 12345;
        let mut next = move || {
            s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (s >> 11) as f64 / (1u64 << 53) as f64
        };
        (0..n).flat_map(|_| [next() * (d.l1 + 20.0) - 10.0, next() * (d.l2.max(d.l4) + 20.0) - 10.0]).collect()
    }

    fn columns(n: usize) -> ([Vec<f64>; 4], Vec<u32>) {
        ([vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]], vec![0; n])
    }

    fn cols<'a>(v: &'a mut [Vec<f64>; 4], r: &'a mut [u32]) -> Columns<'a> {
        let [a, b, c, e] = v;
        Columns { values: [a, b, c, e], reason: r }
    }

    #[test]
    fn batch_equals_the_scalar_path_to_the_bit() {
        for d in designs() {
            let n = 3 * CHUNK + 17;
            let p = points(&d, n);
            for (check_limits, parallel) in [(true, true), (false, true), (true, false)] {
                let (mut v, mut r) = columns(n);
                ik(&d, &p, check_limits, cols(&mut v, &mut r), parallel, &crate::cancel::NEVER).unwrap();
                for i in 0..n {
                    let (q, reach) = solve_ik(&d, p[2 * i], p[2 * i + 1]);
                    let want = if check_limits && reach.is_ok() { check_ik(&d, &q) } else { reach };
                    assert_eq!(r[i], want.0, "{d:?} point {i}");
                    let got = [v[0][i], v[1][i], v[2][i], v[3][i]];
                    let exp = if want.is_ok() { [q.x_a5, q.x_b5, q.theta1, q.theta2] } else { [f64::NAN; 4] };
                    for (g, e) in got.iter().zip(exp) {
                        assert!(g.to_bits() == e.to_bits() || (g.is_nan() && e.is_nan()), "{g} {e}");
                    }
                }
                // The forward kinematics of the sliders, in both modes.
                let joints: Vec<f64> = (0..n).flat_map(|i| [v[0][i], v[1][i]]).filter(|x| x.is_finite()).collect();
                let m = joints.len() / 2;
                for mode in [AssemblyMode::Up, AssemblyMode::Down] {
                    let (mut w, mut s) = columns(m);
                    fk(&d, &joints, mode, check_limits, cols(&mut w, &mut s), parallel, &crate::cancel::NEVER).unwrap();
                    for i in 0..m {
                        let (q, asm) = solve_fk(&d, joints[2 * i], joints[2 * i + 1], mode);
                        let want = if check_limits && asm.is_ok() { check(&d, &q) } else { asm };
                        assert_eq!(s[i], want.0);
                        if want.is_ok() {
                            assert_eq!(w[0][i].to_bits(), q.x_p.to_bits());
                            assert_eq!(w[3][i].to_bits(), q.theta2.to_bits());
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn the_first_input_out_of_range_is_named() {
        let d = Design::paper();
        let never = &crate::cancel::NEVER;
        for bad in [f64::NAN, f64::INFINITY, -2.0 * MAX_COORDINATE] {
            let mut p = points(&d, 2 * CHUNK);
            p[2 * CHUNK + 7] = bad;
            p[2 * CHUNK + 9] = f64::INFINITY;
            let (mut v, mut r) = columns(2 * CHUNK);
            assert_eq!(ik(&d, &p, true, cols(&mut v, &mut r), true, never), Err(2 * CHUNK + 7));
            let (mut v, mut r) = columns(2 * CHUNK);
            assert_eq!(fk(&d, &p, AssemblyMode::Up, false, cols(&mut v, &mut r), false, never), Err(2 * CHUNK + 7));
        }
    }

    #[test]
    fn a_cancelled_batch_skips_its_chunks() {
        let d = Design::paper();
        let p = points(&d, 4 * CHUNK);
        let (mut v, mut r) = columns(4 * CHUNK);
        r.fill(u32::MAX);
        let cancel = Cancel::new();
        cancel.cancel();
        assert_eq!(ik(&d, &p, true, cols(&mut v, &mut r), true, &cancel), Ok(()));
        assert!(r.iter().all(|&c| c == u32::MAX), "no chunk ran");
    }
}
