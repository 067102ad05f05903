#!/usr/bin/python3
"""Gallery of a stochspec run: per strategy, one realization's points and its three spectra side by side.

Usage: plot_gallery.py OUT.png RUN_DIR [--title T]

Columns: the points; the periodogram over the whole grid and, beside it, its centre (|w_x|, |w_y| < K/8) at one
image pixel or more per frequency, where blue-noise rings and jitter's low-frequency hole live; |<S>|; N V(S).
Each spectrum column has its colour bar (log10) at the bottom.

RUN_DIR holds, per run, <stem>.points.txt (UTK text, realization 0) and <stem>.spectra.npy (float32, shape
(3, K, K): periodogram, amplitude |<S>|, variance N·V(S); pixel (x, y) <-> w = (x - K/2, y - K/2)), written by
`stochspec run` for experiments with `gallery = true`, and experiment.json for the order and labels.
"""
import argparse
import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
import plot_radial  # noqa: E402  (its atomic save_figure; lives beside this script)

# log10 colour ranges: white noise is 1 (0 in log10) for the periodogram and the variance; the expected
# spectrum's amplitude of M realizations of noise sits near 1/sqrt(N M), aliases of a lattice at 1.
# Per spectrum column: title, index into spectra.npy, log10 range, fraction of the grid shown around DC.
PANELS = (
    ("periodogram  N<|S|^2>", 0, -2.0, 1.0, 1.0),
    ("periodogram, centre ×4", 0, -2.0, 1.0, 0.25),
    ("amplitude  |<S>|", 1, -3.0, 0.0, 1.0),
    ("variance  N V(S)", 2, -2.0, 1.0, 1.0),
)


def fail(message):
    print(f"plot_gallery.py: {message}", file=sys.stderr)
    sys.exit(1)


def read_points(path):
    xs, ys = [], []
    with open(path, encoding="utf-8") as f:
        for line in f:
            line = line.strip()
            if not line or line.startswith("#"):
                if xs:
                    break  # realization 0 only
                continue
            x, y = line.split()[:2]
            xs.append(float(x))
            ys.append(float(y))
    return np.array(xs), np.array(ys)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out", type=Path)
    parser.add_argument("run_dir", type=Path)
    parser.add_argument("--title")
    args = parser.parse_args()

    manifest = args.run_dir / "experiment.json"
    if not manifest.is_file():
        fail(f"{manifest}: missing (run the experiment first)")
    experiment = json.loads(manifest.read_text())
    runs = [(r["manifest"][: -len(".json")], r["label"]) for r in experiment["runs"]]
    runs = [(stem, label) for stem, label in runs if (args.run_dir / f"{stem}.spectra.npy").is_file()]
    if not runs:
        fail(f"{args.run_dir}: no <stem>.spectra.npy files (is gallery = true in the experiment?)")

    columns = 1 + len(PANELS)
    fig, axes = plt.subplots(len(runs), columns, figsize=(2.45 * columns, 2.45 * len(runs) + 1.4), squeeze=False)
    images = [None] * len(PANELS)
    for row, (stem, label) in enumerate(runs):
        xs, ys = read_points(args.run_dir / f"{stem}.points.txt")
        spectra = np.load(args.run_dir / f"{stem}.spectra.npy")
        ax = axes[row][0]
        ax.scatter(xs, ys, s=2, c="k", linewidths=0)
        ax.set_xlim(0, 1)
        ax.set_ylim(0, 1)
        ax.set_aspect("equal")
        ax.set_ylabel(label, fontsize=8)
        for col, (title, channel, lo, hi, fraction) in enumerate(PANELS):
            ax = axes[row][col + 1]
            k = spectra.shape[-1]
            half = max(1, int(round(k * fraction / 2)))  # pixel K/2 is DC
            crop = spectra[channel][k // 2 - half : k // 2 + half, k // 2 - half : k // 2 + half]
            image = np.log10(np.maximum(crop, 10.0**lo))
            images[col] = ax.imshow(image, origin="lower", cmap="magma", vmin=lo, vmax=hi,
                                    extent=(-half, half, -half, half), interpolation="nearest")
            if row == 0:
                ax.set_title(f"{title}\n|ωx|, |ωy| ≤ {half}", fontsize=8)
        for ax in axes[row]:
            ax.set_xticks([])
            ax.set_yticks([])
        if row == 0:
            axes[row][0].set_title(f"points (realization 0)\nN = {len(xs)}", fontsize=8)
    device = experiment.get("device", {})
    footer = f"device: {device.get('name', '?')} ({device.get('driver_info', '')})\ncommand: {experiment.get('command', '')}"
    if args.title:
        fig.suptitle(args.title, fontsize=10)
    fig.text(0.01, 0.003, footer, fontsize=6, family="monospace", va="bottom")
    fig.tight_layout(rect=(0, 0.04, 1, 0.985))
    for col, (title, _, lo, hi, _) in enumerate(PANELS):
        bar = fig.colorbar(images[col], ax=list(axes[:, col + 1]), orientation="horizontal", fraction=0.012,
                           pad=0.01, aspect=30, ticks=np.arange(lo, hi + 0.5))
        bar.ax.tick_params(labelsize=7)
        bar.set_label("log10 " + title.split("  ")[-1].split(",")[0], fontsize=7)

    plot_radial.save_figure(fig, args.out, 80, fail)


if __name__ == "__main__":
    main()
