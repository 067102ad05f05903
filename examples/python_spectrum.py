#!/usr/bin/env python3
"""The paper's §2.4 point in a few lines of Python: the regular grid and uniform jitter (the grid, one random shift
per realization) share a periodogram, but not |<S>|, which predicts integration bias (docs/python.md).

    PYTHONPATH=build/python python3 examples/python_spectrum.py            # the module of the main build
    python3 examples/python_spectrum.py --n 256 --m 20 --k 128             # after `pip install ./python`
"""

import argparse

import numpy as np

import stochspec

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--n", type=int, default=256, help="points per realization (a square)")
parser.add_argument("--m", type=int, default=20, help="realizations")
parser.add_argument("--k", type=int, default=128, help="frequency grid K x K")
args = parser.parse_args()

print("device:", stochspec.devices()[0]["name"])
rows = {}
for key in ("grid", "ujitter"):
    s = stochspec.spectrum(key, n=args.n, m=args.m, k=args.k)
    rows[key] = s.radial
    print(f"{key:8s} check {'passed' if s.check_passed else 'FAILED'}, "
          f"{s.manifest['timings']['spectrum_ms_per_realization']:.2f} ms per realization")

# Points in, spectrum out: the same statistics for your own arrays (here the device's jittered points).
mine = stochspec.spectrum(stochspec.points("jitter", args.n, args.m), k=args.k)
assert np.array_equal(mine.periodogram, stochspec.spectrum("jitter", n=args.n, m=args.m, k=args.k).periodogram)

print(f"{'radius':>6} {'P grid':>10} {'P ujitter':>10} {'|<S>| grid':>13} {'|<S>| ujitter':>14}")
for r in range(0, len(rows["grid"]["radius"]), max(1, args.k // 16)):
    g, u = rows["grid"], rows["ujitter"]
    print(f"{r:6d} {g['periodogram'][r]:10.4f} {u['periodogram'][r]:10.4f} {g['amplitude'][r]:13.6f} "
          f"{u['amplitude'][r]:14.6f}")
