#!/usr/bin/python3
"""Figures 5 and 10 of Subr & Kautz 2013 from the CSVs `stochspec integrate` writes.

Usage: plot_integrate.py fig5|fig10 OUT.png CSV [--title T]

fig5   reads the estimates CSV (strategy,testcase,n,rel_error,rel_error_se,rel_variance,rel_variance_log_se,…)
       and draws six panels: (a–c) relative variance against |relative error| per strategy at N = 256 (or the
       largest N below it), (d–f) relative variance against N per strategy, one column per test case; error bars
       are one standard error (the variance's from the standard error of its logarithm). Where convergence.csv
       from the same command sits beside the CSV (Figure 6), (d–f) also draw each fitted line N^slope and give the
       slope ± its standard error and the paper's in the legend.
fig10  reads fig10.csv (strategy,beta,sigma,bias,bias_se,variance) and draws bias and variance of ugjitter over
       (β, σ) as surfaces, with the reference strategy (Poisson disk) as a gray plane.
"""

import argparse
import math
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


def command_of(path):
    """The '# command: …' line of a stochspec CSV, or None."""
    for line in open(path, encoding="utf-8"):
        if line.startswith("# command:"):
            return line[len("# command:") :].strip()
        if not line.startswith("#"):
            return None
    return None


def read_fits(csv):
    """{(strategy, testcase): (slope, slope_se, paper_slope)} from convergence.csv beside `csv`, if the same
    command wrote both; else {}."""
    path = Path(csv).with_name("convergence.csv")
    if not path.is_file() or command_of(path) != command_of(csv):
        return {}
    return {(r["strategy"], r["testcase"]): (float(r["slope"]), float(r["slope_se"]), r["paper_slope"])
            for r in read_rows(path)}


# Twenty strategies stay apart: ten colours, each with two marker shapes.
COLORS = plt.cm.tab10(np.arange(10))
MARKERS = "os^vDP<>Xh"


def fig5(rows, out, title, fits):
    cases = list(dict.fromkeys(r["testcase"] for r in rows))
    strategies = list(dict.fromkeys(r["strategy"] for r in rows))
    fig, axes = plt.subplots(2, len(cases), figsize=(5.5 * len(cases), 10), squeeze=False)
    for c, case in enumerate(cases):
        for s, key in enumerate(strategies):
            sel = [r for r in rows if r["testcase"] == case and r["strategy"] == key]
            n = np.array([float(r["n"]) for r in sel])
            var = np.array([float(r["rel_variance"]) for r in sel])
            err = np.array([abs(float(r["rel_error"])) for r in sel])
            err_se = np.array([float(r["rel_error_se"]) for r in sel])
            log_se = np.array([float(r["rel_variance_log_se"]) for r in sel])
            var_bars = np.array([var - var * np.exp(-log_se), var * np.exp(log_se) - var])
            at = np.argmin(np.where(n <= PANEL_N, PANEL_N - n, np.inf))
            style = dict(color=COLORS[s % 10], marker=MARKERS[(s // 10 + s) % len(MARKERS)], capsize=2, lw=1)
            axes[0][c].errorbar([err[at]], [var[at]], xerr=[[min(err_se[at], err[at] * 0.999)], [err_se[at]]],
                                yerr=var_bars[:, at : at + 1], ls="none", markersize=7, label=key, **style)
            label = key
            fit = fits.get((key, case))
            if fit:
                slope, se, paper = fit
                label = f"{key}: {slope:.2f} ± {se:.2f}" + (f" (paper {float(paper):.2f})" if paper else "")
                ends = np.array([n.min(), n.max()])
                # The fit is of log variance on log N: its line through the points' geometric centre.
                centre = math.exp(np.mean(np.log(var)) - slope * np.mean(np.log(n)))
                axes[1][c].plot(ends, centre * ends**slope, color=style["color"], lw=0.8, ls="--")
            axes[1][c].errorbar(n, var, yerr=var_bars, markersize=4, label=label, **style)
            axes[1][c].set_xscale("log")
            axes[1][c].set_yscale("log")
        axes[0][c].set_xscale("log")
        axes[0][c].set_yscale("log")
        axes[0][c].set_title(f"Test case {case}: N = {PANEL_N}")
        axes[0][c].set_xlabel("|relative error|")
        axes[0][c].set_ylabel("relative variance")
        axes[1][c].set_title(f"Test case {case}: variance against N" + (", fitted slopes (dashed)" if fits else ""))
        axes[1][c].set_xlabel("N")
        axes[1][c].set_ylabel("relative variance")
    for c in range(len(cases)) if fits else [len(cases) - 1]:
        axes[1][c].legend(fontsize=6 if fits else 7, loc="lower left")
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
    if a.kind == "fig5":
        fig5(rows, a.out, a.title, read_fits(a.csv))
    else:
        fig10(rows, a.out, a.title)


if __name__ == "__main__":
    main()
