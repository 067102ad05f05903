#!/usr/bin/python3
"""Pair correlation functions of one run (docs/measures.md).

Usage: plot_pcf.py OUT.png RUN_DIR [--title T]

Reads every RUN_DIR/*.pcf.csv written by stochspec (`measure`, `analyze --measures`, or a `run` file with
measures = ["pcf", ...]): '# key: value' comment lines, then r,r_low,r_high,pairs,g,g_sd; draws g(r), the mean
over realizations, with a band of one standard deviation over realizations, against r on the unit torus.
g = 1 is uniform random points.
"""

import argparse
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # headless
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
import plot_radial  # noqa: E402  (its CSV reader and atomic save_figure; lives beside this script)

COLUMNS = ("r", "r_low", "r_high", "pairs", "g", "g_sd")


def fail(message):
    sys.exit(f"plot_pcf.py: {message}")


def main():
    parser = argparse.ArgumentParser(description="Plot the pair correlation functions of a stochspec run.")
    parser.add_argument("out", type=Path, help="output image (PNG, or any format matplotlib knows)")
    parser.add_argument("run_dir", type=Path, help="folder holding *.pcf.csv")
    parser.add_argument("--title", help="figure title")
    args = parser.parse_args()
    if not args.run_dir.is_dir():
        fail(f"{args.run_dir}: not a folder")
    paths = sorted(args.run_dir.glob("*.pcf.csv"))
    if not paths:
        fail(f"{args.run_dir}: no *.pcf.csv files")
    fig, ax = plt.subplots(figsize=(7, 4.6))
    devices, top = [], 1.5
    for path in paths:
        meta, col = plot_radial.read_csv(path, COLUMNS, fail=fail)
        label = meta.get("label") or path.name[: -len(".pcf.csv")]
        if meta.get("device") and meta["device"] not in devices:
            devices.append(meta["device"])
        (line,) = ax.plot(col["r"], col["g"], lw=1.1, label=label)
        top = max(top, 1.05 * float((col["g"] + col["g_sd"]).max()))
        ax.fill_between(col["r"], col["g"] - col["g_sd"], col["g"] + col["g_sd"], color=line.get_color(), alpha=0.15)
    ax.axhline(1.0, color="0.4", lw=0.8, ls=":")
    ax.set_xlabel("toroidal distance r")
    ax.set_ylabel("pair correlation g(r)")
    ax.set_xlim(0, 0.5)
    ax.set_ylim(0, top)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="best")
    if args.title:
        ax.set_title(args.title)
    if devices:
        fig.text(0.01, 0.01, "; ".join(devices), fontsize=6, color="0.4")
    fig.tight_layout()
    plot_radial.save_figure(fig, args.out, 130, fail=fail)


if __name__ == "__main__":
    main()
