#!/usr/bin/python3
"""Figures 5 and 10 of Subr & Kautz 2013 from the CSVs `stochspec integrate` writes.

Usage: plot_integrate.py fig5|fig10 OUT.png CSV [--title T]

fig5   reads the estimates CSV (strategy,testcase,n,rel_error,…,rel_variance) and draws six panels: (a–c) relative
       variance against |relative error| per strategy at N = 256 (or the largest N below it), (d–f) relative
       variance against N per strategy, one column per test case.
fig10  reads fig10.csv (strategy,beta,sigma,bias,bias_se,variance) and draws bias and variance of ugjitter over
       (β, σ) as surfaces, with the reference strategy (Poisson disk) as a gray plane.
"""

import argparse
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # headless: CI and the GPU machines have no display
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
import plot_radial  # noqa: E402  (its atomic save_figure; lives beside this script)

PANEL_N = 256


def fail(message):
    sys.exit(f"plot_integrate.py: {message}")


def read_rows(path):
    header, rows = None, []
    try:
        lines = open(path, encoding="utf-8").read().splitlines()
    except OSError as e:
        fail(f"{path}: {e.strerror}")
    for line in lines:
        if not line.strip() or line.startswith("#"):
            continue
        if header is None:
            header = line.split(",")
        else:
            rows.append(dict(zip(header, line.split(","))))
    if not rows:
        fail(f"{path}: no data rows")
    return rows


def fig5(rows, out, title):
    cases = list(dict.fromkeys(r["testcase"] for r in rows))
    strategies = list(dict.fromkeys(r["strategy"] for r in rows))
    colors = plt.cm.tab20(np.linspace(0, 1, len(strategies)))
    fig, axes = plt.subplots(2, len(cases), figsize=(5 * len(cases), 9), squeeze=False)
    for c, case in enumerate(cases):
        for s, key in enumerate(strategies):
            sel = [r for r in rows if r["testcase"] == case and r["strategy"] == key]
            n = np.array([float(r["n"]) for r in sel])
            var = np.array([float(r["rel_variance"]) for r in sel])
            err = np.array([abs(float(r["rel_error"])) for r in sel])
            at = np.argmin(np.where(n <= PANEL_N, PANEL_N - n, np.inf))
            marker = "^" if key.startswith("gjitter") else "o"
            axes[0][c].loglog([err[at]], [var[at]], marker, color=colors[s], label=key, markersize=7)
            axes[1][c].loglog(n, var, "-" + marker, color=colors[s], label=key, markersize=4)
        axes[0][c].set_title(f"Test case {case}: N = {PANEL_N}")
        axes[0][c].set_xlabel("|relative error|")
        axes[0][c].set_ylabel("relative variance")
        axes[1][c].set_title(f"Test case {case}: variance against N")
        axes[1][c].set_xlabel("N")
        axes[1][c].set_ylabel("relative variance")
    axes[1][-1].legend(fontsize=7, loc="lower left")
    axes[0][-1].legend(fontsize=7, loc="best")
    fig.suptitle(title)
    fig.tight_layout()
    plot_radial.save_figure(fig, out, 110, fail)


def fig10(rows, out, title):
    grid = [r for r in rows if r["beta"] != ""]
    ref = [r for r in rows if r["beta"] == ""]
    betas = sorted({float(r["beta"]) for r in grid})
    sigmas = sorted({float(r["sigma"]) for r in grid})
    fig = plt.figure(figsize=(12, 5.5))
    for i, (column, label) in enumerate([("variance", "variance"), ("bias", "|bias|")]):
        z = np.zeros((len(betas), len(sigmas)))
        for r in grid:
            z[betas.index(float(r["beta"])), sigmas.index(float(r["sigma"]))] = float(r[column])
        s, b = np.meshgrid(np.array(sigmas) ** 2, betas)
        ax = fig.add_subplot(1, 2, i + 1, projection="3d")
        ax.plot_surface(s, b, z, cmap="viridis", alpha=0.9)
        if ref:
            ax.plot_surface(s, b, np.full_like(z, float(ref[0][column])), color="gray", alpha=0.35)
        ax.set_xlabel("σ² (fraction of spacing)²")
        ax.set_ylabel("β")
        ax.set_zlabel(label)
        ax.set_title(label + (f" (gray: {ref[0]['strategy']})" if ref else ""))
    fig.suptitle(title)
    fig.tight_layout()
    plot_radial.save_figure(fig, out, 110, fail)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("kind", choices=["fig5", "fig10"])
    parser.add_argument("out")
    parser.add_argument("csv")
    parser.add_argument("--title", default="")
    a = parser.parse_args()
    rows = read_rows(a.csv)
    (fig5 if a.kind == "fig5" else fig10)(rows, a.out, a.title)


if __name__ == "__main__":
    main()
