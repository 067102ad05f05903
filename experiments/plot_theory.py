#!/usr/bin/python3
"""Figures 4 and 11 of Subr & Kautz 2013 from the CSVs `stochspec theory` writes.

Usage: plot_theory.py fig4|fig11 OUT.png RUN_DIR [--title T]

fig4  reads RUN_DIR/fig4.csv and draws two rows of heat maps over (|ω|, σ): (a) the ratio |<S'>| : |<S>| and
      (b) the variance N·V, each exact, by the paper's second-order form and measured on the device.
fig11 reads RUN_DIR/fig11.csv and draws box jitter over Gaussian jitter for each σ: the amplitude ratio
      (eq 10 / eq 8) and the variance ratio (eq 11 / eq 9), exact solid and second order dashed.
"""

import argparse
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # headless: CI and the GPU machines have no display
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
import plot_radial  # noqa: E402  (its CSV reader; lives beside this script)

HEAT_MAX = 2.0  # both quantities are ≤ 1 exactly; the paper's forms run past it (its "yellow" region)


def fail(message):
    sys.exit(f"plot_theory.py: {message}")


def read_csv(path, required):
    """Returns ({comment key: value}, {column: array}) for one CSV of '# key: value' lines and a header."""
    return plot_radial.read_csv(path, required, fail)


def edges(centres):
    """Cell edges around sorted centres (midpoints, the ends mirrored)."""
    c = np.asarray(centres, dtype=float)
    if len(c) == 1:
        return np.array([c[0] - 0.5, c[0] + 0.5])
    mid = 0.5 * (c[1:] + c[:-1])
    return np.concatenate([[2 * c[0] - mid[0]], mid, [2 * c[-1] - mid[-1]]])


def plot_fig4(run_dir):
    meta, col = read_csv(
        run_dir / "fig4.csv",
        ("sigma", "radius", "aliases", "ratio_exact", "ratio_paper", "ratio_measured", "ratio_exact_aliases",
         "ratio_stderr", "variance_exact", "variance_paper", "variance_measured", "variance_stderr"),
    )
    sigmas, radii = np.unique(col["sigma"]), np.unique(col["radius"])
    if len(sigmas) * len(radii) != len(col["sigma"]):
        fail(f"{run_dir / 'fig4.csv'}: rows do not form a σ × radius grid")
    order = np.lexsort((col["radius"], col["sigma"]))  # σ-major, as written

    def grid(name):
        return col[name][order].reshape(len(sigmas), len(radii))

    eq_ratio, _, eq_var = meta.get("paper_equations", "8,9").partition(",")
    # How far measurement is from the exact form, in its own standard errors (fig4.csv derives them from M);
    # σ = 0 has none (everything is exact there).
    def max_z(measured, exact, stderr):
        keep = col[stderr] > 0
        return np.max(np.abs(col[measured] - col[exact])[keep] / col[stderr][keep], initial=0)

    z_ratio = max_z("ratio_measured", "ratio_exact_aliases", "ratio_stderr")
    z_var = max_z("variance_measured", "variance_exact", "variance_stderr")
    # Only some rings hold aliases: the measured ratio fills the |ω| axis to the nearest alias ring.
    alias_rings = np.flatnonzero(grid("aliases")[0] > 0)

    fig, axes = plt.subplots(2, 3, figsize=(16, 8.6), sharex=True, sharey=True)
    panels = (
        ("ratio_exact", "(a) |⟨S'⟩| : |⟨S⟩|, exact  |φ(ω)|"),
        ("ratio_paper", f"(a) eq {eq_ratio}, second order"),
        ("ratio_measured", f"(a) measured on the aliases ▾, nearest shown (max |z| = {z_ratio:.1f})"),
        ("variance_exact", "(b) N·V, exact  1 − |φ(ω)|²"),
        ("variance_paper", f"(b) eq {eq_var}, second order"),
        ("variance_measured", f"(b) measured, ring means (max |z| = {z_var:.1f})"),
    )
    cmap = plt.get_cmap("viridis").copy()
    cmap.set_bad("0.85")  # rings without an alias: nothing to measure
    for ax, (name, title) in zip(axes.flat, panels):
        x, values = edges(radii), grid(name)
        if name == "ratio_measured" and len(alias_rings):
            x = np.clip(edges(radii[alias_rings]), radii[0] - 0.5, radii[-1] + 0.5)
            values = values[:, alias_rings]
            ax.plot(radii[alias_rings], np.full(len(alias_rings), edges(sigmas)[-1]), "v", color="k", ms=4, clip_on=False)
        mesh = ax.pcolormesh(x, edges(sigmas), np.ma.masked_invalid(values), cmap=cmap, vmin=0, vmax=HEAT_MAX,
                             shading="flat")
        ax.set_title(title, fontsize=10)
    for ax in axes[1]:
        ax.set_xlabel("radial frequency |ω|")
    for ax in axes[:, 0]:
        ax.set_ylabel("σ (fraction of the grid spacing)")
    fig.subplots_adjust(left=0.06, right=0.9, bottom=0.12, top=0.9, wspace=0.08, hspace=0.15)
    fig.colorbar(mesh, ax=axes, extend="max", fraction=0.025, pad=0.02)
    return fig, meta


def plot_fig11(run_dir):
    meta, col = read_csv(
        run_dir / "fig11.csv",
        ("sigma", "omega", "amplitude_ratio_exact", "amplitude_ratio_paper", "variance_ratio_exact",
         "variance_ratio_paper"),
    )
    fig, axes = plt.subplots(1, 2, figsize=(14, 5.2))
    panels = (
        ("amplitude", "|⟨S'⟩| box / Gaussian: eq 10 / eq 8 (dashed), exact (solid)", (1e-2, 1e2)),
        ("variance", "N·V box / Gaussian: eq 11 / eq 9 (dashed), exact (solid)", (1e-2, 2)),
    )
    for i, sigma in enumerate(np.unique(col["sigma"])):
        rows = col["sigma"] == sigma
        colour = f"C{i}"
        for ax, (name, _, _) in zip(axes, panels):
            # The exact amplitude ratio overflows where the Gaussian's factor underflows: leave those out, and
            # clip the rest well outside the axis so that the log transform stays finite.
            exact, paper = (np.ma.masked_invalid(col[f"{name}_ratio_{form}"][rows]).clip(1e-6, 1e6)
                            for form in ("exact", "paper"))
            ax.plot(col["omega"][rows], exact, color=colour, lw=1.3, label=f"σ = {sigma:g}")
            ax.plot(col["omega"][rows], paper, color=colour, lw=1.0, ls="--")
    for ax, (_, title, limits) in zip(axes, panels):
        ax.set_title(title, fontsize=10)
        ax.set_xlabel("frequency |ω| along an axis")
        ax.set_yscale("log")
        ax.set_ylim(*limits)
        ax.set_xlim(left=0)
        ax.axhline(1, color="0.5", lw=0.6)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8, loc="best")
    fig.tight_layout(rect=(0, 0.06, 1, 0.95))
    return fig, meta


def main():
    parser = argparse.ArgumentParser(description="Plot a stochspec theory experiment.")
    parser.add_argument("kind", choices=("fig4", "fig11"))
    parser.add_argument("out", type=Path, help="output image (PNG, or any format matplotlib knows)")
    parser.add_argument("run_dir", type=Path, help="folder holding the experiment's CSV")
    parser.add_argument("--title", help="figure title")
    args = parser.parse_args()
    if not args.run_dir.is_dir():
        fail(f"{args.run_dir}: not a folder")

    fig, meta = (plot_fig4 if args.kind == "fig4" else plot_fig11)(args.run_dir)
    if args.title:
        fig.suptitle(args.title)
    footer = [f"{key}: {meta[key]}" for key in ("device", "command") if meta.get(key)]
    fig.text(0.01, 0.005, "\n".join(footer), fontsize=7, family="monospace", va="bottom")

    plot_radial.save_figure(fig, args.out, 130, fail)


if __name__ == "__main__":
    main()
