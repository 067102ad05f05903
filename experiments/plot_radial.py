#!/usr/bin/python3
"""Radial spectra of one run, drawn like Figure 2 of Subr & Kautz 2013.

Usage: plot_radial.py OUT.png RUN_DIR [--title T]

Reads every RUN_DIR/*.radial.csv written by stochspec ('# key: value' comment lines, then
radius,count,periodogram,amplitude,variance,anisotropy_db) and draws three panels against radial frequency:
(a) the periodogram N<|S|^2>, (b) the amplitude of the expected spectrum |<S>|, (c) the variance N V(S).
Where a CSV also has theory_amplitude and theory_variance (the exact closed forms of jittered grids), they are
drawn dashed in the run's colour over panels (b) and (c). Panel (b) also shows the noise floor of M realizations:
for white noise the estimate of <S> at a frequency is complex Gaussian with variance 1/(N M), so its magnitude
averages sqrt(pi / (4 N M)) (a Rayleigh mean); no |<S>| below that line is resolved by the run.
"""

import argparse
import json
import math
import os
import re
import signal
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # headless: CI and the GPU machines have no display
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

COLUMNS = ("radius", "count", "periodogram", "amplitude", "variance", "anisotropy_db")
THEORY = ("theory_amplitude", "theory_variance")  # optional
AMPLITUDE_FLOOR = 1e-4  # grid aliases sit at 1 and everything else near 0: a log axis needs a floor


def fail(message):
    sys.exit(f"plot_radial.py: {message}")


def read_csv(path, required, fail=fail):
    """Returns ({comment key: value}, {column: array}) for one CSV of '# key: value' lines and a header.

    Every column in `required` must be present; `fail` reports a problem (its message names the file and line).
    """
    meta, header, rows = {}, None, []
    try:
        lines = Path(path).read_text(encoding="utf-8").splitlines()
    except OSError as e:
        fail(f"{path}: {e.strerror}")
    for lineno, line in enumerate(lines, 1):
        line = line.strip()
        if not line:
            continue
        if line.startswith("#"):
            key, sep, value = line[1:].strip().partition(":")
            if sep:
                meta.setdefault(key.strip(), value.strip())
        elif header is None:
            header = line.split(",")
            missing = [c for c in required if c not in header]
            if missing:
                fail(f"{path}:{lineno}: missing column(s) {', '.join(missing)}")
        else:
            fields = line.split(",")
            if len(fields) != len(header):
                fail(f"{path}:{lineno}: expected {len(header)} fields, got {len(fields)}")
            try:
                rows.append([float(x) for x in fields])
            except ValueError as e:
                fail(f"{path}:{lineno}: {e}")
    if header is None or not rows:
        fail(f"{path}: no data rows")
    data = np.array(rows)
    return meta, {name: data[:, header.index(name)] for name in header}


def read_radial(path):
    """Returns ({comment key: value}, {column: array}) for one radial CSV: COLUMNS and whichever of THEORY it has."""
    meta, columns = read_csv(path, COLUMNS)
    return meta, {name: columns[name] for name in COLUMNS + THEORY if name in columns}


def run_size(meta):
    """(N, M) from a radial CSV's '# sampler: KEY  n: N  realizations: M ...' line, or None."""
    n = re.search(r"\bn: (\d+)", meta.get("sampler", ""))
    m = re.search(r"\brealizations: (\d+)", meta.get("sampler", ""))
    return (int(n.group(1)), int(m.group(1))) if n and m else None


def save_figure(fig, out, dpi, fail=fail):
    """Writes `fig` to `out` (format from its suffix, PNG by default), atomically like every stochspec output: a
    temp name beside the target, then rename. The temp name goes however the script ends, interrupted included."""
    out = Path(out)
    tmp = out.with_name(f"{out.name}.tmp-{os.getpid()}")
    fmt = out.suffix[1:].lower() or "png"
    for sig in (signal.SIGTERM, signal.SIGHUP):  # exit through `finally` rather than on the spot (SIGINT already does)
        if signal.getsignal(sig) is not signal.SIG_IGN:
            signal.signal(sig, lambda number, frame: sys.exit(128 + number))
    try:
        fig.savefig(tmp, format=fmt, dpi=dpi)
        os.replace(tmp, out)
    except (OSError, ValueError) as e:
        fail(f"cannot write {out}: {e}")
    finally:
        tmp.unlink(missing_ok=True)


def main():
    parser = argparse.ArgumentParser(description="Plot the radial spectra of a stochspec run.")
    parser.add_argument("out", type=Path, help="output image (PNG, or any format matplotlib knows)")
    parser.add_argument("run_dir", type=Path, help="folder holding *.radial.csv")
    parser.add_argument("--title", help="figure title")
    args = parser.parse_args()

    if not args.run_dir.is_dir():
        fail(f"{args.run_dir}: not a folder")
    paths = sorted(args.run_dir.glob("*.radial.csv"))
    # Keep the experiment's order (experiment.json lists its runs) so colours follow the TOML file.
    order = args.run_dir / "experiment.json"
    if order.is_file():
        stems = [r["manifest"][: -len(".json")] for r in json.loads(order.read_text()).get("runs", [])]
        rank = {stem: i for i, stem in enumerate(stems)}
        paths.sort(key=lambda p: rank.get(p.name[: -len(".radial.csv")], len(rank)))
    if not paths:
        fail(f"{args.run_dir}: no *.radial.csv files")

    fig, axes = plt.subplots(1, 3, figsize=(15, 4.6))
    devices, commands = [], []
    with_theory = False
    sizes = set()
    for path in paths:
        meta, col = read_radial(path)
        if run_size(meta):
            sizes.add(run_size(meta))
        label = meta.get("label") or path.name[: -len(".radial.csv")]
        for seen, key in ((devices, "device"), (commands, "command")):
            if meta.get(key) and meta[key] not in seen:
                seen.append(meta[key])
        keep = col["radius"] > 0  # DC is 1 (amplitude) and N (periodogram) by definition: skip it
        r = col["radius"][keep]
        # Lattices (grid, uniform jitter) are spikes at the aliases: draw them thin and behind the rest.
        lattice = meta.get("sampler", "").split()[0:1] in (["grid"], ["ujitter"])
        style = dict(lw=0.7, ls="--", zorder=1) if lattice else dict(lw=1.1, zorder=2)
        axes[0].plot(r, col["periodogram"][keep], label=label, **style)
        (line,) = axes[1].plot(r, np.maximum(col["amplitude"][keep], AMPLITUDE_FLOOR), label=label, **style)
        axes[2].plot(r, col["variance"][keep], label=label, **style)
        if all(name in col for name in THEORY):
            theory = dict(color=line.get_color(), lw=0.9, ls=(0, (4, 2)), zorder=3)
            axes[1].plot(r, np.maximum(col["theory_amplitude"][keep], AMPLITUDE_FLOOR), **theory)
            axes[2].plot(r, col["theory_variance"][keep], **theory)
            with_theory = True

    panels = (
        ("(a) periodogram  N⟨|S|²⟩", "linear"),
        ("(b) amplitude of the expected spectrum  |⟨S⟩|", "log"),
        ("(c) variance of the spectrum  N·V(S)", "linear"),
    )
    for ax, (title, scale) in zip(axes, panels):
        ax.set_title(title, fontsize=10)
        ax.set_xlabel("radial frequency |ω|")
        ax.set_xlim(left=0)
        ax.grid(alpha=0.3)
        ax.set_yscale(scale)
        if scale == "log":
            ax.set_ylim(AMPLITUDE_FLOOR * 0.8, 2)
        else:
            ax.set_ylim(0, 2.5)  # white noise is 1; peaks above 2.5 (grid aliases reach N) are clipped
    for n, m in sorted(sizes):
        floor = math.sqrt(math.pi / (4 * n * m))
        label = f"noise floor √(π/4NM), N={n}, M={m}" if len(sizes) > 1 else f"noise floor of M = {m}: √(π/4NM)"
        axes[1].axhline(floor, color="black", lw=1.4, ls=":", zorder=4, label=label)
    if sizes:
        axes[1].legend(handles=[h for h in axes[1].get_lines() if h.get_label().startswith("noise floor")],
                       fontsize=8, loc="lower right")
    axes[0].legend(fontsize=8, loc="best")
    if with_theory:
        (proxy,) = axes[2].plot([], [], color="0.3", lw=0.9, ls=(0, (4, 2)), label="exact theory (dashed)")
        axes[2].legend(handles=[proxy], fontsize=8, loc="lower right")
    if args.title:
        fig.suptitle(args.title)

    footer = [f"device: {', '.join(devices)}"] if devices else []
    footer += [f"command: {c}" for c in commands]
    fig.text(0.01, 0.01, "\n".join(footer), fontsize=7, family="monospace", va="bottom", wrap=True)
    fig.tight_layout(rect=(0, 0.025 * len(footer) + 0.01, 1, 1))

    save_figure(fig, args.out, 150)


if __name__ == "__main__":
    main()
