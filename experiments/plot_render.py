#!/usr/bin/python3
"""Figures 7-9 of Subr & Kautz 2013 from the summary.json a `stochspec render` sheet writes.

Usage: plot_render.py SUMMARY_JSON

Writes beside SUMMARY_JSON:
  sheet.png       the renders (renders/*.npy, linear RGB float32 H×W×3) in a grid, rows = spp, columns =
                  strategies, each clamped to [0, 1], sRGB-encoded and labelled with strategy, spp and MSE.
  error.png       the same grid of per-pixel errors |render - reference| (mean over R, G, B, linear) on one log
                  colour scale (three decades below the sheet's largest errors) with its colour bar, where the
                  summary names the reference's image.
  error_time.png  MSE against render time (log-log), one line per strategy, one marker per spp.
"""

import json
import math
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # headless: CI and the GPU machines have no display
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
import plot_radial  # noqa: E402  (its atomic save_figure; lives beside this script)

MARKERS = ["o", "s", "^", "D", "v", "P", "X"]


def fail(message):
    sys.exit(f"plot_render.py: {message}")


def srgb(linear):
    x = np.clip(linear, 0.0, 1.0)
    return np.where(x <= 0.0031308, 12.92 * x, 1.055 * np.power(x, 1 / 2.4) - 0.055)


def save(fig, out, dpi):
    plot_radial.save_figure(fig, out, dpi, fail)
    plt.close(fig)


def footer(summary):
    device = summary.get("device", {})
    ref = summary.get("reference", {})
    return (f"device: {device.get('name', '?')} ({device.get('driver_info', '')}); reference "
            f"{ref.get('strategy', '?')} at {ref.get('spp', '?')} spp\ncommand: {summary.get('command', '')}")


def load_image(path):
    try:
        img = np.load(path)
    except (OSError, ValueError) as e:
        fail(f"{path}: {e}")
    if img.ndim != 3 or img.shape[2] != 3:
        fail(f"{path}: expected H×W×3, got {img.shape}")
    return img.astype(np.float64)


# The error maps span three decades below the sheet's largest errors (its 99.5th percentile, rounded up to a
# decade): scenes with bright lights have errors far above 1 in linear radiance.
ERROR_DECADES = 3


def error_range(rows, base, reference):
    top = max(np.percentile(np.abs(load_image(base / r["image"]) - reference).mean(axis=2), 99.5) for r in rows)
    hi = math.ceil(math.log10(max(top, 1e-12)))
    return hi - ERROR_DECADES, hi


def sheet(summary, rows, base, out, reference=None):
    if reference is not None:
        error_lo, error_hi = error_range(rows, base, reference)
    strategies = list(dict.fromkeys(r["strategy"] for r in rows))
    spps = sorted({int(r["spp"]) for r in rows})
    cell = {(r["strategy"], int(r["spp"])): r for r in rows}
    fig, axes = plt.subplots(len(spps), len(strategies), figsize=(1.9 * len(strategies), 2.05 * len(spps) + 0.6),
                             squeeze=False)
    for i, spp in enumerate(spps):
        for j, key in enumerate(strategies):
            ax = axes[i][j]
            ax.set_xticks([])
            ax.set_yticks([])
            r = cell.get((key, spp))
            if r is None:
                ax.set_axis_off()
                continue
            img = load_image(base / r["image"])
            if reference is None:
                ax.imshow(srgb(img), interpolation="nearest")
            else:
                if img.shape != reference.shape:
                    fail(f"{base / r['image']}: {img.shape} differs from the reference's {reference.shape}")
                error = np.abs(img - reference).mean(axis=2)
                mesh = ax.imshow(np.log10(np.maximum(error, 10.0**error_lo)), cmap="magma", vmin=error_lo,
                                 vmax=error_hi, interpolation="nearest")
            mse = r.get("mse")
            mse_text = f"MSE {mse:.2e}" if mse is not None and mse >= 0 else "MSE -"
            ax.set_title(f"{key}, {spp} spp\n{mse_text}", fontsize=7)
    title = summary.get("title", summary.get("sheet", ""))
    fig.suptitle(title if reference is None else f"{title}: per-pixel error against the reference", fontsize=10)
    fig.text(0.01, 0.003, footer(summary), fontsize=5, family="monospace", va="bottom")
    fig.tight_layout(rect=(0, 0.035, 0.93 if reference is not None else 1, 0.985))
    if reference is not None:
        bar = fig.colorbar(mesh, cax=fig.add_axes((0.945, 0.1, 0.012, 0.8)), extend="both",
                           ticks=np.arange(error_lo, error_hi + 0.5))
        bar.set_label("log10 |render − reference| (linear RGB, mean of channels)", fontsize=7)
        bar.ax.tick_params(labelsize=7)
    save(fig, out, 110)


def error_time(summary, rows, out):
    strategies = list(dict.fromkeys(r["strategy"] for r in rows))
    spps = sorted({int(r["spp"]) for r in rows})
    colors = plt.cm.tab10(np.linspace(0, 1, 10))
    fig, ax = plt.subplots(figsize=(7, 5))
    for s, key in enumerate(strategies):
        sel = sorted((r for r in rows if r["strategy"] == key and r.get("mse") is not None and r["mse"] > 0),
                     key=lambda r: int(r["spp"]))
        if not sel:
            continue
        ms = [float(r["render_ms"]) for r in sel]
        mse = [float(r["mse"]) for r in sel]
        color = colors[s % 10]
        ax.loglog(ms, mse, "-", color=color, label=key, linewidth=1.2)
        for r, x, y in zip(sel, ms, mse):
            ax.loglog([x], [y], MARKERS[spps.index(int(r["spp"])) % len(MARKERS)], color=color, markersize=6)
    for k, spp in enumerate(spps):  # marker legend entries, in gray
        ax.plot([], [], MARKERS[k % len(MARKERS)], color="gray", label=f"{spp} spp")
    device = summary.get("device", {}).get("name", "?")
    ax.set_title(f"{summary.get('title', summary.get('sheet', ''))}\nMSE against render time on {device}",
                 fontsize=9)
    ax.set_xlabel("render time (ms, device timestamps)")
    ax.set_ylabel("MSE against the reference")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7, loc="best")
    fig.text(0.01, 0.003, footer(summary), fontsize=5, family="monospace", va="bottom")
    fig.tight_layout(rect=(0, 0.04, 1, 1))
    save(fig, out, 100)


def main():
    if len(sys.argv) != 2:
        fail("usage: plot_render.py SUMMARY_JSON")
    path = Path(sys.argv[1])
    try:
        summary = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError) as e:
        fail(f"{path}: {e}")
    rows = summary.get("renders", [])
    if not rows:
        fail(f"{path}: no renders")
    base = path.parent
    sheet(summary, rows, base, base / "sheet.png")
    reference = summary.get("reference", {}).get("image")
    if reference:
        sheet(summary, rows, base, base / "error.png", load_image(base / reference))
    error_time(summary, rows, base / "error_time.png")


if __name__ == "__main__":
    main()
