#!/usr/bin/env python3
"""Peers side by side with `stochspec bench`, on the same CPU: FINUFFT type 1 (single thread) at tolerances that
match each precision mode, and the numpy separable method (per-sample 1D phasor tables, one complex GEMM per
realization). Benchmark tools only, never runtime dependencies; run through bench/run_peers.sh, which makes the
virtual environment under build/.

Usage: peers.py BENCH.json [--quick] [--stochspec PATH] [--rounds R]   (writes peers.json and peers.md beside BENCH.json)

Our NUFFT rows (nufft32-EPS, nufft64-EPS) are also set against FINUFFT at the same EPS and precision (complex64
for our fp32 NUFFT, complex128 for fp64), with the share of our time each stage took (GPU timestamps: spreading,
FFT, the rest) and, as the floor of any FFT-based method, numpy's FFT of the same fine grid (2K x 2K) timed here.

Errors are the largest |<S> - reference| over the whole K x K grid, the reference being the numpy separable method
in complex128 (fp64) on the same points; our rows' errors come from BENCH.json (fp64 direct sums at 512
frequencies). Our time / peer time is taken at equal accuracy: the fastest of our modes whose error is no larger
than the peer's.

FINUFFT's own stages (its debug report: spreading, FFT, deconvolution; its upsampling, kernel width and fine grid)
are read from a second pass over the same points. The FFT it reports is FFTW's on FINUFFT's fine grid: the FFT
floor a CPU NUFFT reaches here.

With --stochspec PATH (the binary), our NUFFT at eps 1e-6 on W3 and W4 (fp32 and fp64 arithmetic, the upsampling
its cost model takes) and FINUFFT complex128 at 1e-6 are timed in alternation, R rounds (default 9): this
machine's speed drifts between runs by more than the distance to the issue's goal, so the ratio that counts is the
median of the rounds' ratios, each from two measurements seconds apart.
"""
import ctypes
import json
import os
import platform
import re
import subprocess
import sys
import tempfile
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


def finufft_stages(points, eps, dtype):
    """FINUFFT's debug report over the points, in ms per realization: its spreading, FFT and deconvolution, and the
    upsampling, kernel width and fine grid it chose. Its report goes to C's stdout, caught here at the descriptor."""
    libc = ctypes.CDLL(None)
    totals, chosen = {"spread": 0.0, "fft": 0.0, "deconvolve": 0.0}, {}
    with tempfile.TemporaryFile(mode="w+") as log:
        sys.stdout.flush()
        saved = os.dup(1)
        os.dup2(log.fileno(), 1)
        try:
            for x, y in points:
                c = np.ones(len(x), dtype=dtype)
                finufft.nufft2d1((2 * np.pi * x).astype(c.real.dtype), (2 * np.pi * y).astype(c.real.dtype), c,
                                 (K, K), eps=eps, isign=-1, nthreads=1, debug=1)
                libc.fflush(None)
        finally:
            os.dup2(saved, 1)
            os.close(saved)
        log.seek(0)
        report = log.read()
    for stage, label in (("spread", "spread"), ("fft", "FFT"), ("deconvolve", "deconvolve")):
        totals[stage] = 1e3 * sum(float(v) for v in re.findall(rf"tot {label}:\s+([0-9.e+-]+) s", report)) / len(points)
    for key, pattern, kind in (("upsampling", r"upsampfac=([0-9.]+)", float), ("width", r"chose ns=(\d+)", int),
                               ("fine_grid", r"\(nf1,nf2,nf3\)=\((\d+),", int)):
        found = re.findall(pattern, report)
        chosen[key] = kind(found[-1]) if found else None
    return {**totals, **chosen}


def interleaved(stochspec, rounds, points_of):
    """Our NUFFT at 1e-6 (fp32 and fp64) and FINUFFT complex128 at 1e-6, timed in alternation on W3 and W4."""
    out = []
    for name, n, m in workloads(False):
        if name not in ("W3", "W4"):
            continue
        points = points_of(n, m)
        finufft_run = lambda x, y: nufft(x, y, 1e-6, np.complex128)
        finufft_run(*points[0])
        for arithmetic, precision in (("fp32", "exact32"), ("fp64", "fp64")):
            ours, theirs = [], []
            with tempfile.TemporaryDirectory() as tmp:
                command = [stochspec, "spectrum", "-s", "random", "-n", str(n), "-m", str(m), "-r", str(K),
                           "--method", "nufft", "--tolerance", "1e-6", "--precision", precision, "--out", tmp]
                for _ in range(rounds):
                    subprocess.run(command, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
                    manifest = json.load(open(os.path.join(tmp, "random.json"), encoding="utf-8"))
                    ours.append(manifest["timings"]["spectrum_ms_per_realization"])
                    theirs.append(measure(points, finufft_run)[0])
            nufft_plan = manifest["config"]["method"]["nufft"]
            ratios = [a / b for a, b in zip(ours, theirs)]
            out.append({"workload": name, "n": n, "realizations": m, "arithmetic": arithmetic,
                        "command": " ".join(["stochspec"] + command[1:-2]), "upsampling": nufft_plan["upsampling"],
                        "width": nufft_plan["width"], "fine_grid": nufft_plan["fine_grid"],
                        "ours_ms": ours, "finufft_ms": theirs, "ratios": ratios,
                        "median_ratio": float(np.median(ratios))})
            print(f"peers: interleaved {name} {arithmetic}: ours/FINUFFT {', '.join(f'{r:.2f}' for r in ratios)}",
                  file=sys.stderr)
    return out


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
    option = lambda name, default: sys.argv[sys.argv.index(name) + 1] if name in sys.argv else default
    stochspec, rounds = option("--stochspec", None), int(option("--rounds", "9"))
    bench = json.load(open(bench_path, encoding="utf-8"))
    ours = [r for r in bench["benchmarks"] if r.get("status") == "ok"]
    rng = np.random.default_rng(1)
    points_of = lambda n, m: [(rng.random(n), rng.random(n)) for _ in range(m)]
    rows, finufft_own = [], {}
    for name, n, m in workloads(quick):
        points = points_of(n, m)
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
        for eps, dtype in FINUFFT_RUNS:
            finufft_own[(name, eps, np.dtype(dtype).name)] = finufft_stages(points, eps, dtype)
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
                       "fft_floor_ms": floors[np.complex128 if peer["dtype"] == "complex128" else np.complex64],
                       "ours_fft_ms": stages.get("fft", 0.0) / r["realizations"],
                       "finufft_stages": finufft_own[(r["workload"], r["tolerance"], peer["dtype"])]})
    alternating = interleaved(stochspec, rounds, points_of) if stochspec and not quick else []
    out_dir = os.path.dirname(os.path.abspath(bench_path))
    result = {"context": {"date": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()), "host": platform.processor()
                          or platform.machine(), "cpus": os.cpu_count(), "numpy": np.__version__,
                          "finufft": finufft.__version__,
                          "command": " ".join(["bench/peers.py"] + sys.argv[1:]),
                          "ours_device": bench["context"]["device"]["name"],
                          "note": "same CPU; our device is lavapipe on this CPU: ratios compare like with like"},
              "fft_floor_ms": {"complex64": floors[np.complex64], "complex128": floors[np.complex128],
                               "grid": [2 * K, 2 * K], "what": "numpy.fft.fft2, best of 5, single thread"},
              "peers": rows, "nufft_vs_finufft": versus, "interleaved": alternating}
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
               "FINUFFT's own stages from its debug report (a second pass over the same points): its FFT is FFTW's on "
               "its fine grid nf (σ, kernel width w as it chose them).", "",
               "| workload | ours | ms | max error | FINUFFT | ms | max error | ours / FINUFFT | spreading | FFT "
               "| our FFT ms | FINUFFT σ, w, nf | FINUFFT spread / FFT / deconvolve ms |",
               "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
        for v in versus:
            f = v["finufft_stages"]
            md.append(f"| {v['workload']} | {v['mode']} | {v['ours_ms']:.2f} | {v['ours_max_error']:.1e} | "
                      f"{v['finufft']} | {v['finufft_ms']:.2f} | {v['finufft_max_error']:.1e} | {v['ours_over_finufft']:.2f} | "
                      f"{100 * v['spread_share']:.0f} % | {100 * v['fft_share']:.0f} % | {v['ours_fft_ms']:.2f} | "
                      f"{f['upsampling']}, {f['width']}, {f['fine_grid']} | "
                      f"{f['spread']:.2f} / {f['fft']:.2f} / {f['deconvolve']:.2f} |")
    if alternating:
        md += ["", f"## Our NUFFT and FINUFFT at ε = 1e-6 in alternation ({rounds} rounds)", "",
               "Each round runs the command once (its GPU-timestamp ms per realization) and then FINUFFT complex128 "
               "on the workload's points (wall ms per realization); the ratio is the median of the rounds' ratios.", "",
               "| workload | ours | σ, w, nf | our ms (median) | FINUFFT ms (median) | ours / FINUFFT per round | median |",
               "|---|---|---|---|---|---|---|"]
        for a in alternating:
            md.append(f"| {a['workload']} | {a['arithmetic']} `{a['command']}` | {a['upsampling']}, {a['width']}, "
                      f"{a['fine_grid']} | {np.median(a['ours_ms']):.2f} | {np.median(a['finufft_ms']):.2f} | "
                      f"{', '.join(f'{r:.2f}' for r in a['ratios'])} | {a['median_ratio']:.2f} |")
    open(os.path.join(out_dir, "peers.md"), "w").write("\n".join(md) + "\n")


if __name__ == "__main__":
    main()
