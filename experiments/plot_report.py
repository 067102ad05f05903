#!/usr/bin/python3
"""Report of one `stochspec analyze` spectrum: the points, the periodogram image, radial power and anisotropy.

Usage: plot_report.py OUT.png RUN_DIR STEM [--title T]

Reads RUN_DIR/STEM.json (the manifest), STEM.radial.csv (radius,count,periodogram,amplitude,variance,
anisotropy_db), STEM.points.txt (UTK text, realization 0) and STEM.spectra.npy (float32, shape (3, K, K):
periodogram, amplitude, variance; pixel (x, y) <-> w = (x - K/2, y - K/2)), as `analyze` writes them. Panels:
(a) the points; (b) the periodogram N<|S|^2> over the grid, log10, with its colour bar; (c) its radial average;
(d) the anisotropy 10 log10(var/mean^2) of each ring. White noise has a periodogram of 1 everywhere and, averaged
over M realizations, an anisotropy near 10 log10(1/M): both are drawn as references.
"""

import argparse
import json
import math
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # headless: CI and the GPU machines have no display
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
import plot_gallery  # noqa: E402  (its reader of realization 0's points; lives beside this script)
import plot_radial  # noqa: E402  (its CSV reader and atomic save_figure)

LOG_RANGE = (-2.0, 1.0)  # log10 of the periodogram: white noise is 0; blue noise's hole and peaks fit inside


def fail(message):
    sys.exit(f"plot_report.py: {message}")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out", type=Path)
    parser.add_argument("run_dir", type=Path)
    parser.add_argument("stem")
    parser.add_argument("--title")
    args = parser.parse_args()

    base = args.run_dir / args.stem
    for suffix in (".json", ".radial.csv", ".points.txt", ".spectra.npy"):
        if not Path(f"{base}{suffix}").is_file():
            fail(f"{base}{suffix}: missing (run `stochspec analyze` without --no-plot first)")
    manifest = json.loads(Path(f"{base}.json").read_text(encoding="utf-8"))
    _, radial = plot_radial.read_radial(f"{base}.radial.csv")
    xs, ys = plot_gallery.read_points(f"{base}.points.txt")
    periodogram = np.load(f"{base}.spectra.npy")[0]
    n, m = manifest["input"]["n"], manifest["config"]["realizations"]
    k = periodogram.shape[-1]

    fig, axes = plt.subplots(2, 2, figsize=(9.6, 8.4))
    ax = axes[0][0]
    ax.scatter(xs, ys, s=max(0.5, min(12.0, 3000.0 / max(len(xs), 1))), c="k", linewidths=0)
    ax.set_xlim(0, 1)
    ax.set_ylim(0, 1)
    ax.set_aspect("equal")
    ax.set_title(f"(a) points, realization 0 of {m}", fontsize=10)

    ax = axes[0][1]
    lo, hi = LOG_RANGE
    image = ax.imshow(np.log10(np.maximum(periodogram, 10.0**lo)), origin="lower", cmap="magma", vmin=lo, vmax=hi,
                      extent=(-k / 2 - 0.5, k / 2 - 0.5, -k / 2 - 0.5, k / 2 - 0.5), interpolation="nearest")
    ax.set_xlabel("ωx")
    ax.set_ylabel("ωy")
    ax.set_title("(b) periodogram N<|S|²>", fontsize=10)
    bar = fig.colorbar(image, ax=ax, fraction=0.046, pad=0.03, ticks=np.arange(lo, hi + 0.5))
    bar.set_label("log10 N<|S|²>  (white noise: 0)", fontsize=9)

    radius = radial["radius"]
    ax = axes[1][0]
    ax.plot(radius[1:], radial["periodogram"][1:], color="C0", lw=1.2)
    ax.axhline(1.0, color="grey", lw=0.8, ls="--", label="white noise")
    ax.set_yscale("log")
    ax.set_xlim(0, radius[-1])
    ax.set_xlabel("radial frequency |ω|")
    ax.set_ylabel("N<|S|²>, ring mean")
    ax.set_title("(c) radial power", fontsize=10)
    ax.legend(fontsize=8, loc="lower right")
    ax.grid(True, which="both", lw=0.3, alpha=0.5)

    ax = axes[1][1]
    ax.plot(radius[1:], radial["anisotropy_db"][1:], color="C1", lw=1.2)
    reference = 10 * math.log10(1.0 / m)
    ax.axhline(reference, color="grey", lw=0.8, ls="--", label=f"white noise, M = {m}: -10 log10 M")
    ax.set_xlim(0, radius[-1])
    ax.set_ylim(bottom=max(ax.get_ylim()[0], reference - 40))  # an exactly even ring is -inf dB (a lattice's)
    ax.set_xlabel("radial frequency |ω|")
    ax.set_ylabel("anisotropy (dB)")
    ax.set_title("(d) anisotropy 10 log10(var / mean²)", fontsize=10)
    ax.legend(fontsize=8, loc="upper right")
    ax.grid(True, lw=0.3, alpha=0.5)

    device = manifest.get("device", {}).get("name", "merged from shards")
    method = manifest["config"]["method"]["used"]
    fig.suptitle(args.title or f"{args.stem}: N = {n}, M = {m}, K = {k} ({method} on {device})", fontsize=11)
    fig.text(0.01, 0.005, f"command: {manifest.get('command', '')}", fontsize=6, family="monospace", va="bottom")
    fig.tight_layout(rect=(0, 0.02, 1, 0.97))
    plot_radial.save_figure(fig, args.out, 80, fail)


if __name__ == "__main__":
    main()
