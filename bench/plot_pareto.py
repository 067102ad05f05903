#!/usr/bin/python3
"""Pareto plot of a `stochspec bench` run: max error of the mean spectrum against time per realization.

Usage: plot_pareto.py OUT.png BENCH.json
"""
import json
import os
import signal
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    out, path = sys.argv[1], sys.argv[2]
    bench = json.load(open(path, encoding="utf-8"))
    rows = [r for r in bench["benchmarks"] if r.get("status") == "ok"]
    if not rows:
        sys.exit(f"plot_pareto.py: {path}: no benchmark rows")
    fig, ax = plt.subplots(figsize=(6.4, 4.6))
    markers = {"W1": "o", "W2": "s", "W3": "^"}
    modes = sorted({r["mode"] for r in rows}, key=[r["mode"] for r in rows].index)
    colours = dict(zip(modes, plt.rcParams["axes.prop_cycle"].by_key()["color"]))
    for r in rows:
        ax.loglog(r["time_per_realization_ms"], max(r["max_error"], 1e-17), markers.get(r["workload"], "x"),
                  color=colours[r["mode"]], ms=8)
        ax.annotate(f'{r["mode"]} {r["workload"]}', (r["time_per_realization_ms"], max(r["max_error"], 1e-17)),
                    fontsize=7, xytext=(4, 3), textcoords="offset points")
    ax.axhline(1e-6, color="grey", lw=0.8, ls="--")
    ax.text(ax.get_xlim()[0], 1.2e-6, " 1e-6", fontsize=7, color="grey")
    ax.set_xlabel("GPU time per realization (ms, timestamps)")
    ax.set_ylabel("max |<S> - fp64 reference|")
    c = bench["context"]
    ax.set_title(f'what accuracy costs: {c["device"]["name"]}', fontsize=9)
    fig.text(0.01, 0.01, f'command: {c["command"]}  ({c["date"]})', fontsize=6, family="monospace")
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
