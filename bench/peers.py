#!/usr/bin/env python3
"""Peers side by side with `stochspec bench`, on the same CPU: FINUFFT type 1 (single thread) at tolerances that
match each precision mode, and the numpy separable method (per-sample 1D phasor tables, one complex GEMM per
realization). Benchmark tools only, never runtime dependencies; run through bench/run_peers.sh, which makes the
virtual environment under build/.

Usage: peers.py BENCH.json [--quick]   (writes peers.json and peers.md beside BENCH.json)

Our NUFFT rows (nufft32-EPS, nufft64-EPS) are also set against FINUFFT at the same EPS and precision (complex64
for our fp32 NUFFT, complex128 for fp64), with the share of our time each stage took (GPU timestamps: spreading,
FFT, the rest) and, as the floor of any FFT-based method, numpy's FFT of the same fine grid (2K x 2K) timed here.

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
    if quick:
        return [("W1", 256, 8)]
    return [("W1", 256, 20), ("W2", 1024, 100), ("W3", 4096, 20), ("W4", 65536, 4)]


# FINUFFT's tolerances: our NUFFT rows' (fp32: complex64, fp64: complex128; FINUFFT refuses 1e-6 in single
# precision, so our fp32 row at 1e-6 meets complex128) and those that match the direct modes.
FINUFFT_RUNS = [(1e-2, np.complex64), (1e-4, np.complex64), (1e-6, np.complex128), (1e-9, np.complex128),
                (1e-12, np.complex128), (1e-13, np.complex128)]


def fft_floor_ms(dtype, repetitions=5):
    """numpy's 2D FFT of a 2K x 2K grid (the NUFFT's fine grid at upsampling 2), best of a few, in ms."""
    grid = (np.random.default_rng(0).random((2 * K, 2 * K)) + 0j).astype(dtype)
    np.fft.fft2(grid)
    best = float("inf")
    for _ in range(repetitions):
        start = time.perf_counter()
        np.fft.fft2(grid)
        best = min(best, time.perf_counter() - start)
    return best * 1e3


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
        for eps, dtype in FINUFFT_RUNS:
            peers.append((f"FINUFFT {np.dtype(dtype).name} eps {eps:g}", eps,
                          lambda x, y, e=eps, d=dtype: nufft(x, y, e, d)))
        for peer, eps, compute in peers:
            compute(*points[0])  # warm-up (plans, caches)
            ms, mean = measure(points, compute)
            err = float(np.max(np.abs(mean - ref)))
            match = [r for r in ours if r["workload"] == name and r["max_error"] <= max(err, 1e-16)]
            best = min(match, key=lambda r: r["time_per_realization_ms"]) if match else None
            rows.append({"workload": name, "n": n, "realizations": m, "peer": peer, "eps": eps,
                         "dtype": None if eps is None else peer.split()[1],
                         "time_per_realization_ms": ms, "max_error": err,
                         "ours_mode": best["mode"] if best else None,
                         "ours_ms": best["time_per_realization_ms"] if best else None,
                         "ours_over_peer": best["time_per_realization_ms"] / ms if best else None})
            print(f"peers: {name} {peer:32s} {ms:9.2f} ms/realization  max error {err:.1e}", file=sys.stderr)
    floors = {d: fft_floor_ms(d) for d in (np.complex64, np.complex128)}
    versus = []
    for r in ours:
        if r.get("method") != "nufft":
            continue
        same_eps = [p for p in rows if p["workload"] == r["workload"] and p["eps"] == r["tolerance"]]
        wanted = "complex128" if r["mode"].startswith("nufft64") else "complex64"
        peer = next((p for p in same_eps if p["dtype"] == wanted), same_eps[0] if same_eps else None)
        if peer is None:
            continue
        stages = r.get("stage_ms", {})
        spent = sum(stages.get(s, 0.0) for s in ("spread", "convert", "fft", "deconvolve", "accumulate")) or 1.0
        versus.append({"workload": r["workload"], "mode": r["mode"], "eps": r["tolerance"],
                       "ours_ms": r["time_per_realization_ms"], "ours_max_error": r["max_error"],
                       "finufft": peer["dtype"], "finufft_ms": peer["time_per_realization_ms"], "finufft_max_error": peer["max_error"],
                       "ours_over_finufft": r["time_per_realization_ms"] / peer["time_per_realization_ms"],
                       "spread_share": stages.get("spread", 0.0) / spent, "fft_share": stages.get("fft", 0.0) / spent,
                       "fft_floor_ms": floors[np.complex128 if peer["dtype"] == "complex128" else np.complex64]})
    out_dir = os.path.dirname(os.path.abspath(bench_path))
    result = {"context": {"date": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()), "host": platform.processor()
                          or platform.machine(), "cpus": os.cpu_count(), "numpy": np.__version__,
                          "command": " ".join(["bench/peers.py"] + sys.argv[1:]),
                          "ours_device": bench["context"]["device"]["name"],
                          "note": "same CPU; our device is lavapipe on this CPU: ratios compare like with like"},
              "fft_floor_ms": {"complex64": floors[np.complex64], "complex128": floors[np.complex128],
                               "grid": [2 * K, 2 * K], "what": "numpy.fft.fft2, best of 5, single thread"},
              "peers": rows, "nufft_vs_finufft": versus}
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
    if versus:
        md += ["", "## Our NUFFT against FINUFFT at the same tolerance (single thread, same CPU)", "",
               f"FFT-only floor here: numpy's FFT of the {2 * K}x{2 * K} fine grid, "
               f"{floors[np.complex64]:.1f} ms (complex64) and {floors[np.complex128]:.1f} ms (complex128). "
               "Our stage shares are of the device time (spreading, the rest mostly the FFT and the deconvolution).", "",
               "| workload | ours | ms | max error | FINUFFT | ms | max error | ours / FINUFFT | spreading | FFT |",
               "|---|---|---|---|---|---|---|---|---|---|"]
        for v in versus:
            md.append(f"| {v['workload']} | {v['mode']} | {v['ours_ms']:.2f} | {v['ours_max_error']:.1e} | "
                      f"{v['finufft']} | {v['finufft_ms']:.2f} | {v['finufft_max_error']:.1e} | {v['ours_over_finufft']:.2f} | "
                      f"{100 * v['spread_share']:.0f} % | {100 * v['fft_share']:.0f} % |")
    open(os.path.join(out_dir, "peers.md"), "w").write("\n".join(md) + "\n")


if __name__ == "__main__":
    main()
