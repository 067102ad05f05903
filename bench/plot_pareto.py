#!/usr/bin/python3
"""Pareto plot of a `stochspec bench` run: max error of the mean spectrum against device time per realization.

Usage: plot_pareto.py OUT.png BENCH.json

Colour: the mode (direct sums: naive32, exact32, exact32-acc64, fp64, filled markers; NUFFT rows, method "nufft":
one colour per precision, hollow markers, labelled with their tolerance). Marker: the workload (W1-W4, each its own
N, so each has its own front). The Pareto front of each workload, the rows that no faster row beats in error, is
the line through them. The time is the device's (timestamps); on lavapipe the device is the CPU itself.
"""
import json
import os
import signal
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402

ERROR_FLOOR = 1e-17  # an exact row (error 0) drawn on the log axis
MARKERS = {"W1": "o", "W2": "s", "W3": "^", "W4": "D"}
DIRECT_COLOURS = {"naive32": "#d62728", "exact32": "#1f77b4", "exact32-acc64": "#2ca02c", "fp64": "#9467bd"}
NUFFT_COLOURS = {"nufft32": "#ff7f0e", "nufft64": "#8c564b"}


def is_nufft(row):
    return row.get("method", "direct") == "nufft"


def colour(row):
    if is_nufft(row):
        return NUFFT_COLOURS.get(row["mode"].split("-")[0], "#7f7f7f")
    return DIRECT_COLOURS.get(row["mode"], "#7f7f7f")


def error(row):
    return max(row["max_error"], ERROR_FLOOR)


def pareto_front(rows):
    """The rows no faster (or as fast) row beats in error, by increasing time."""
    front = []
    for r in sorted(rows, key=lambda r: (r["time_per_realization_ms"], error(r))):
        if not front or error(r) < error(front[-1]):
            front.append(r)
    return front


def device_label(device):
    name = device.get("name", "?")
    if device.get("type") == "cpu":
        return f"{name}, a CPU device (lavapipe runs on the host's cores)"
    return name


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    out, path = sys.argv[1], sys.argv[2]
    with open(path, encoding="utf-8") as f:
        bench = json.load(f)
    rows = [r for r in bench["benchmarks"] if r.get("status") == "ok"]
    if not rows:
        sys.exit(f"plot_pareto.py: {path}: no benchmark rows")
    workloads = sorted({r["workload"] for r in rows})
    fig, ax = plt.subplots(figsize=(8.4, 6.0))
    for w in workloads:
        these = [r for r in rows if r["workload"] == w]
        front = pareto_front(these)
        ax.plot([r["time_per_realization_ms"] for r in front], [error(r) for r in front], color="0.55", lw=1.0,
                ls="-", zorder=1, drawstyle="steps-post")
        n = these[0]["n"]
        last = front[-1]
        ax.annotate(f"{w}: N = {n}", (last["time_per_realization_ms"], error(last)), fontsize=8, color="0.3",
                    xytext=(6, -3), textcoords="offset points")
        for r in these:
            nufft = is_nufft(r)
            ax.loglog(r["time_per_realization_ms"], error(r), MARKERS.get(w, "x"), ms=8, zorder=2,
                      color=colour(r), markerfacecolor="none" if nufft else colour(r), markeredgewidth=1.6)
            if nufft:
                ax.annotate(f'ε={r["tolerance"]:.0e}', (r["time_per_realization_ms"], error(r)), fontsize=7,
                            xytext=(5, 3), textcoords="offset points", color=colour(r))
    ax.axhline(1e-6, color="grey", lw=0.8, ls="--", zorder=0)
    ax.text(ax.get_xlim()[0], 1.3e-6, " 1e-6", fontsize=8, color="grey")
    if any(r["max_error"] < ERROR_FLOOR for r in rows):
        ax.text(ax.get_xlim()[0], ERROR_FLOOR * 1.3, f" exact (drawn at {ERROR_FLOOR:g})", fontsize=7, color="grey")

    c = bench["context"]
    ax.set_xlabel(f"device time (ms per realization, GPU timestamps)\ndevice: {device_label(c['device'])}",
                  fontsize=9)
    ax.set_ylabel("max |<S> − fp64 reference| over the checked frequencies", fontsize=9)
    ax.set_title("what accuracy costs: direct sums and NUFFT, Pareto front per workload", fontsize=10)
    ax.grid(True, which="major", lw=0.3, alpha=0.5)

    modes = sorted({r["mode"] for r in rows}, key=[r["mode"] for r in rows].index)
    handles = []
    for family, nufft in (("direct", False), ("NUFFT", True)):
        seen = []
        for m in modes:
            r = next(r for r in rows if r["mode"] == m)
            if is_nufft(r) != nufft:
                continue
            key = m.split("-")[0] if nufft else m
            if key in seen:
                continue
            seen.append(key)
            handles.append(Line2D([], [], ls="none", marker="o", ms=7, color=colour(r), markeredgewidth=1.6,
                                  markerfacecolor="none" if nufft else colour(r), label=f"{family}: {key}"))
    for w in workloads:
        handles.append(Line2D([], [], ls="none", marker=MARKERS.get(w, "x"), ms=7, color="0.3", label=w))
    handles.append(Line2D([], [], color="0.55", lw=1.0, label="Pareto front"))
    ax.legend(handles=handles, fontsize=8, loc="center left", bbox_to_anchor=(1.01, 0.5), frameon=False)
    fig.text(0.01, 0.01, f'command: {c["command"]}  ({c["date"]})', fontsize=7, family="monospace")
    fig.tight_layout(rect=(0, 0.03, 1, 1))
    tmp = f"{out}.tmp-{os.getpid()}"
    for sig in (signal.SIGTERM, signal.SIGHUP):  # exit through `finally` rather than on the spot (SIGINT already does)
        if signal.getsignal(sig) is not signal.SIG_IGN:
            signal.signal(sig, lambda number, frame: sys.exit(128 + number))
    try:
        fig.savefig(tmp, format="png", dpi=120)
        os.replace(tmp, out)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)


if __name__ == "__main__":
    main()
