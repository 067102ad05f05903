#!/usr/bin/python3
"""The numbers the docs quote from committed results are the numbers in those results.

Usage: check_numbers.py REPO

Each claim below names a doc, the paragraph it is in (the text from a marker to the next blank line) and how the
number is computed from a file under results/; the check fails if the number, formatted as the doc writes it, is
not in that paragraph. When a results file is regenerated and a doc is not, this test says which number is stale.
"""

import json
import re
import sys
from pathlib import Path

REPO = Path(sys.argv[1]) if len(sys.argv) > 1 else Path(__file__).resolve().parents[2]
RENDER = "results/render/llvmpipe-llvm-15.0.6-256-bits"


def load(path):
    return json.loads((REPO / path).read_text(encoding="utf-8"))


def paragraph(doc, marker):
    text = (REPO / doc).read_text(encoding="utf-8")
    at = text.find(marker)
    if at < 0:
        return None
    end = text.find("\n\n", at)
    return text[at : end if end >= 0 else len(text)]


def short(v):
    """2 significant digits as the docs write them: 3.2e-6, 1.4e-2."""
    return re.sub(r"e([-+])0*(\d)", r"e\1\2", f"{v:.1e}").replace("e+", "e")


def mse(sheet, strategy, spp):
    rows = load(f"{RENDER}/{sheet}/summary.json")["renders"]
    return next(r["mse"] for r in rows if r["strategy"] == strategy and r["spp"] == spp)


def effect(sheet, name):
    e = next(e for e in load(f"{RENDER}/{sheet}/summary.json")["effect_costs"]["effects"] if e["effect"] == name)
    return f"{round(e['cost_ms'])} ms of {round(e['ms_with'])}"


def fig2_row(stem, label):
    j = load(f"results/fig2/{stem}.json")
    t, m = j["timings"], j["config"]["realizations"]
    g = t["gpu_ms"]
    return (f"| {label} | {t['spectrum_ms_per_realization']:.2f} | {g['outer_product'] / m:.2f} | "
            f"{g['phasors'] / m:.2f} | {g['accumulate'] / m:.2f} | {j['check']['mean_max_abs_error']:.1e} |")


def seconds(path):
    return f"{round(load(path)['timings']['wall_ms'] / 1000)} s"


BENCH = "results/bench/llvmpipe-llvm-15.0.6-256-bits-on-amd-epyc"


def nufft_row(workload, label):
    """A row of docs/nufft.md's speed table: exact32 and the fp32 NUFFT at 1e-6 (bench.json), FINUFFT (peers.json)."""
    rows = {(r["workload"], r["mode"]): r for r in load(f"{BENCH}/bench.json")["benchmarks"] if "mode" in r}
    direct = rows[(workload, "exact32")]["time_per_realization_ms"]
    nufft = rows[(workload, "nufft32-1e-06")]["time_per_realization_ms"]
    peer = next(r for r in load(f"{BENCH}/peers.json")["nufft_vs_finufft"]
                if r["workload"] == workload and r["mode"] == "nufft32-1e-06")
    return (f"| {label} | {direct:.2f} | {nufft:.2f} | {direct / nufft:.2f}× | {peer['finufft_ms']:.2f} | "
            f"{peer['ours_over_finufft']:.2f} |")


def alternating(workload, arithmetic, row=False):
    """The median ratio of our NUFFT at 1e-6 to FINUFFT timed in alternation (peers.json), or its docs/nufft.md row's
    rounds and median."""
    a = next(r for r in load(f"{BENCH}/peers.json")["interleaved"]
             if r["workload"] == workload and r["arithmetic"] == arithmetic)
    median = f"{a['median_ratio']:.2f}"
    return f"{', '.join(f'{v:.2f}' for v in a['ratios'])} | {median} |" if row else median


def caps_row(run, label):
    """A row of the README's direct-kernel table: exact32 and fp64 at W1 and W3 from one of the caps runs."""
    rows = {(r["workload"], r["mode"]): r for r in load(f"results/bench/without-avx512/{run}/bench.json")["benchmarks"]
            if "mode" in r}
    ms = [rows[(w, m)]["time_per_realization_ms"] for w in ("W1", "W3") for m in ("exact32", "fp64")]
    return f"| {label} | " + " | ".join(f"{v:.2f}" for v in ms) + " |"


def bench_ms(workload, mode):
    rows = load(f"{BENCH}/bench.json")["benchmarks"]
    return f"{next(r for r in rows if r.get('mode') == mode and r['workload'] == workload)['time_per_realization_ms']:.2f}"


FIG2 = (("random", "random"), ("jitter", "jittered"), ("poisson", "Poisson disk (dart throwing, 0.75 r_max)"),
        ("gjitter_0.1", "Gaussian jitter, σ = 0.1"), ("ujitter", "uniform jitter"), ("grid", "regular grid"))

CLAIMS = [
    *[("docs/nufft.md", "| workload | exact32 direct |", lambda w=w, l=l: nufft_row(w, l))
      for w, l in (("W2", "W2 (N = 1024, M = 100)"), ("W3", "W3 (N = 4096, M = 20)"), ("W4", "W4 (N = 65 536, M = 4)"))],
    *[("docs/nufft.md", "| workload | ours | command |", lambda w=w, a=a: alternating(w, a, row=True))
      for w, a in (("W3", "fp64"), ("W3", "fp32"), ("W4", "fp32"), ("W4", "fp64"))],
    *[("README.md", "For many points, the NUFFT", lambda w=w, a=a: alternating(w, a))
      for w, a in (("W4", "fp32"), ("W3", "fp64"))],
    ("README.md", "| direct kernel |", lambda: caps_row("native", "with AVX-512")),
    ("README.md", "| direct kernel |", lambda: caps_row("caps-avx", "without AVX-512")),
    *[("README.md", "For many points, the NUFFT", lambda w=w, m=m: bench_ms(w, m))
      for w, m in (("W4", "nufft32-1e-06"), ("W4", "exact32"))],
    *[("docs/performance.md", "| strategy | ms per realization", lambda s=s, l=l: fig2_row(s, l)) for s, l in FIG2],
    *[("docs/render.md", "- **Soft shadows (Fig 8", lambda k=k, n=n: short(mse("fig8", k, n)))
      for k, n in (("sobol.owen", 16), ("jitter", 16), ("gjitter:0.25", 16), ("gjitter:0.5", 16), ("ujitter", 16),
                   ("random", 16), ("grid", 16), ("grid", 4))],
    ("docs/render.md", "- **Soft shadows (Fig 8", lambda: effect("fig8", "soft-shadows")),
    *[("docs/render.md", "- **Defocus (Fig 7)", lambda k=k: short(mse("fig7", k, 64)))
      for k in ("grid", "ujitter", "sobol.owen", "gjitter:0.25", "jitter", "gjitter:0.5", "random")],
    ("docs/render.md", "- **Defocus (Fig 7)", lambda: effect("fig7", "defocus")),
    *[("docs/render.md", "- **Motion blur (Fig 9)", lambda k=k: short(mse("fig9", k, 64)))
      for k in ("ujitter", "gjitter:0.5", "random")],
    ("docs/render.md", "- **Motion blur (Fig 9)", lambda: short(mse("fig9", "grid", 4))),
    ("docs/render.md", "- **Motion blur (Fig 9)", lambda: effect("fig9", "motion-blur")),
    ("docs/integration.md", "The plots (`experiments/plot_integrate.py`)",
     lambda: seconds("results/integration/fig6.json")),
    ("docs/integration.md", "The plots (`experiments/plot_integrate.py`)",
     lambda: seconds("results/integration/fig5.json")),
    ("docs/hypotheses.md", "Both write into", lambda: seconds("results/integration/fig6-hypotheses.json")),
]


def main():
    failures = []
    for doc, marker, number in CLAIMS:
        text = paragraph(doc, marker)
        if text is None:
            failures.append(f"{doc}: no paragraph starting with '{marker}'")
            continue
        want = number()
        if want not in text:
            failures.append(f"{doc}: the paragraph '{marker}…' does not say {want!r} (the committed results do)")
    for f in failures:
        print(f"check_numbers.py: {f}", file=sys.stderr)
    print(f"check_numbers.py: {len(CLAIMS) - len(failures)} of {len(CLAIMS)} quoted numbers match the results")
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
