#!/usr/bin/env python3
"""Peers side by side with `stochspec bench`, on the same CPU: FINUFFT type 1 (single thread) at tolerances that
match each precision mode, and the numpy separable method (per-sample 1D phasor tables, one complex GEMM per
realization). Benchmark tools only, never runtime dependencies; run through bench/run_peers.sh, which makes the
virtual environment under build/.

Usage: peers.py BENCH.json [--quick]   (writes peers.json and peers.md beside BENCH.json)

Errors are the largest |<S> - reference| over the whole K x K grid, the reference being the numpy separable method
in complex128 (fp64) on the same points; our rows' errors come from BENCH.json (fp64 direct sums at 512
frequencies). Our time / peer time is taken at equal accuracy: the fastest of our modes whose error is no larger
than the peer's.
"""
import json
import os
import platform
import sys
import time

import finufft
import numpy as np

K = 512


def workloads(quick):
    return [("W1", 256, 8)] if quick else [("W1", 256, 20), ("W2", 1024, 100), ("W3", 4096, 20)]


def separable(x, y, dtype):
    """S over the K x K grid, rows = omega_y, columns = omega_x, S(0) = 1."""
    w = np.arange(-K // 2, K // 2)
    ax = np.exp(-2j * np.pi * np.outer(x, w)).astype(dtype)
    ay = np.exp(-2j * np.pi * np.outer(y, w)).astype(dtype)
    return (ay.T @ ax) / len(x)


def nufft(x, y, eps, dtype):
    c = np.ones(len(x), dtype=dtype)
    # finufft's modes run -K/2 .. K/2-1 (modeord 0), first index = x: transpose to rows = omega_y.
    f = finufft.nufft2d1((2 * np.pi * x).astype(c.real.dtype), (2 * np.pi * y).astype(c.real.dtype), c, (K, K),
                         eps=eps, isign=-1, nthreads=1)
    return f.T / len(x)


def measure(points, compute):
    total, start = None, time.perf_counter()
    for x, y in points:
        s = compute(x, y)
        total = s.astype(np.complex128) if total is None else total + s
    return (time.perf_counter() - start) * 1e3 / len(points), total / len(points)


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    bench_path, quick = sys.argv[1], "--quick" in sys.argv
    bench = json.load(open(bench_path, encoding="utf-8"))
    ours = [r for r in bench["benchmarks"] if r.get("status") == "ok"]
    rng = np.random.default_rng(1)
    rows = []
    for name, n, m in workloads(quick):
        points = [(rng.random(n), rng.random(n)) for _ in range(m)]
        _, ref = measure(points, lambda x, y: separable(x, y, np.complex128))
        peers = [("numpy separable complex64", None, lambda x, y: separable(x, y, np.complex64)),
                 ("numpy separable complex128", None, lambda x, y: separable(x, y, np.complex128))]
        for eps, dtype in ((1e-4, np.complex64), (1e-6, np.complex128), (1e-9, np.complex128), (1e-13, np.complex128)):
            peers.append((f"FINUFFT {np.dtype(dtype).name} eps {eps:g}", eps,
                          lambda x, y, e=eps, d=dtype: nufft(x, y, e, d)))
        for peer, eps, compute in peers:
            compute(*points[0])  # warm-up (plans, caches)
            ms, mean = measure(points, compute)
            err = float(np.max(np.abs(mean - ref)))
            match = [r for r in ours if r["workload"] == name and r["max_error"] <= max(err, 1e-16)]
            best = min(match, key=lambda r: r["time_per_realization_ms"]) if match else None
            rows.append({"workload": name, "n": n, "realizations": m, "peer": peer, "eps": eps,
                         "time_per_realization_ms": ms, "max_error": err,
                         "ours_mode": best["mode"] if best else None,
                         "ours_ms": best["time_per_realization_ms"] if best else None,
                         "ours_over_peer": best["time_per_realization_ms"] / ms if best else None})
            print(f"peers: {name} {peer:32s} {ms:9.2f} ms/realization  max error {err:.1e}", file=sys.stderr)
    out_dir = os.path.dirname(os.path.abspath(bench_path))
    result = {"context": {"date": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()), "host": platform.processor()
                          or platform.machine(), "cpus": os.cpu_count(), "numpy": np.__version__,
                          "command": " ".join(["bench/peers.py"] + sys.argv[1:]),
                          "ours_device": bench["context"]["device"]["name"],
                          "note": "same CPU; our device is lavapipe on this CPU: ratios compare like with like"},
              "peers": rows}
    json.dump(result, open(os.path.join(out_dir, "peers.json"), "w"), indent=2)
    md = ["# Peers beside stochspec on the same CPU", "",
          f"Command: `{result['context']['command']}` ({result['context']['date']}); ours from "
          f"`{os.path.basename(bench_path)}` ({bench['context']['device']['name']}).", "",
          "| workload | peer | ms / realization | max error | our fastest mode at ≤ that error | our ms | ours / peer |",
          "|---|---|---|---|---|---|---|"]
    for r in rows:
        ours_txt = (f"{r['ours_mode']} | {r['ours_ms']:.2f} | {r['ours_over_peer']:.2f}" if r["ours_mode"]
                    else "none | | ")
        md.append(f"| {r['workload']} | {r['peer']} | {r['time_per_realization_ms']:.2f} | {r['max_error']:.1e} | "
                  f"{ours_txt} |")
    open(os.path.join(out_dir, "peers.md"), "w").write("\n".join(md) + "\n")


if __name__ == "__main__":
    main()
