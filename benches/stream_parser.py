"""Benchmark: StreamParser throughput on garbage, in MB/s of bytes fed, by read size.

Two kinds of garbage: random bytes (a wrong baud rate, line noise), and false headers
``FF FF FD 00 01 E8 03`` back to back, each claiming a 1000-byte frame (the worst case: every
7 bytes a header whose frame must be CRC-checked once its 1000 bytes are in). A 1 Mbit/s line
delivers 0.1 MB/s. Figures are the best of a few rounds of process CPU time (not wall time, so
that other load on the machine counts less). ``--rescanning`` adds the parser this one
replaced (tests/dynamixel/rescan_parser.py) on a smaller input, for comparison.

    python benches/stream_parser.py [--mb 1] [--reads 1,64,256,1024,4096,all] [--rescanning]
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from collections.abc import Callable
from pathlib import Path

from planar2t.dynamixel.protocol import HEADER
from planar2t.dynamixel.stream import StreamParser

ROOT = Path(__file__).resolve().parents[1]


def false_headers(n: int) -> bytes:
    header = HEADER + bytes([1]) + (1000).to_bytes(2, "little")
    return (header * (n // len(header) + 1))[:n]


def throughput(make: Callable[[], object], data: bytes, read: int, rounds: int = 3) -> float:
    """MB/s of ``data`` fed in reads of ``read`` bytes (best of ``rounds``, CPU time)."""
    reads = [data[k:k + read] for k in range(0, len(data), read)]
    best = float("inf")
    for _ in range(rounds):
        parser = make()
        feed = parser.feed  # type: ignore[attr-defined]
        t = time.process_time()
        for chunk in reads:
            feed(chunk)
        best = min(best, time.process_time() - t)
    return len(data) / max(best, 1e-9) / 1e6


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--mb", type=float, default=1.0, help="megabytes of each garbage (default 1)")
    ap.add_argument("--reads", default="1,64,256,1024,4096,all",
                    help="read sizes in bytes, comma-separated ('all': one read)")
    ap.add_argument("--rescanning", action="store_true",
                    help="also time the rescanning parser it replaced (on 1/20 of the bytes)")
    args = ap.parse_args(argv)
    n = int(args.mb * 1e6)
    kinds = {"random bytes": os.urandom(n), "false headers": false_headers(n)}
    parsers: dict[str, Callable[[], object]] = {"StreamParser": StreamParser}
    if args.rescanning:
        sys.path.insert(0, str(ROOT / "tests" / "dynamixel"))
        from rescan_parser import RescanningParser

        parsers["rescanning (old)"] = RescanningParser
    print(f"{'parser':18s} {'garbage':14s} {'read (bytes)':>12s} {'MB/s':>9s}")
    for name, make in parsers.items():
        for kind, data in kinds.items():
            if make is not StreamParser:
                data = data[:n // 20]
            for read in args.reads.split(","):
                size = len(data) if read == "all" else int(read)
                # One byte at a time costs a call per byte: time a tenth of the bytes.
                sample = data[:len(data) // 10] if size == 1 else data
                mbs = throughput(make, sample, size, rounds=1 if size == 1 else 3)
                print(f"{name:18s} {kind:14s} {read:>12s} {mbs:9.2f}", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
