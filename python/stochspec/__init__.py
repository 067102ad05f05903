"""stochspec from Python: the suite's device pipelines one import away (docs/python.md).

Every function calls the code the ``stochspec`` binary runs, with its validation and its numbers: ``points`` is
``stochspec points``, ``spectrum`` of a key is ``stochspec spectrum`` and of an array ``stochspec analyze``, and
``load`` reads what they write. Errors: ``ValueError`` for a bad value, ``OSError`` for a file, ``DeviceError``
for Vulkan, ``KeyboardInterrupt`` when Ctrl-C arrives between two batches of realizations.
"""

from __future__ import annotations

import csv
import json
import os
import warnings
from dataclasses import dataclass, field

import numpy as np

from . import _stochspec
from ._stochspec import DeviceError

__all__ = ["DeviceError", "Spectrum", "Integration", "devices", "points", "spectrum", "integrate", "render", "load",
           "pcf", "discrepancy", "min_distance", "discrepancy_kinds", "integrands", "effects", "precisions",
           "__version__"]

__version__ = _stochspec.version
precisions = tuple(_stochspec.precisions)
DEFAULT_PRECISION = "exact32-acc64"
integrands = tuple(_stochspec.integrands)
effects = tuple(_stochspec.effects)


@dataclass
class Spectrum:
    """The paper's statistics on the K x K grid; pixel [y, x] holds w = (x - K/2, y - K/2).

    mean (complex128) = <S>, amplitude = |<S>|, periodogram = N <|S|^2>, variance = N (V(Re S) + V(Im S)),
    unbiased (NaN for M = 1). radial: the radial CSV's columns (radius, count, periodogram, amplitude, variance,
    anisotropy_db and, for sampler keys with a closed form, the theory columns). A field a loaded file does not
    hold is None.
    """

    k: int
    n: int
    realizations: int
    mean: np.ndarray | None = None
    amplitude: np.ndarray | None = None
    periodogram: np.ndarray | None = None
    variance: np.ndarray | None = None
    radial: dict = field(default_factory=dict)
    manifest: dict = field(default_factory=dict)
    rings: str = "centred"

    @property
    def check_passed(self) -> bool | None:
        """Whether the device result agreed with the CPU twin (None when the manifest has no check)."""
        return self.manifest.get("check", {}).get("passed")


def _spectrum(d: dict) -> Spectrum:
    manifest = d.pop("manifest", None)
    s = Spectrum(**d)
    if manifest is not None:
        s.manifest = json.loads(manifest)
    return s


def _checked(s: Spectrum) -> Spectrum:
    if s.check_passed is False:
        warnings.warn("stochspec: the device result disagreed with its CPU twin: " +
                      "; ".join(s.manifest["check"]["failures"]), RuntimeWarning, stacklevel=3)
    return s


def devices() -> list[dict]:
    """The Vulkan devices the loader sees, as ``stochspec devices`` lists them."""
    return _stochspec.devices()


def points(key: str, n: int, m: int = 1, seed: int = 1, *, device: str = "") -> np.ndarray:
    """Realizations 0..m-1 of sampler ``key`` as the device generates them: shape (m, n, 2), float64, exactly the
    fixed-point coordinates u / 2^32 that ``spectrum(key, ...)`` analyzes (``stochspec points``)."""
    return _stochspec.points(key, _int(n, "n"), _int(m, "m"), _int(seed, "seed"), device)


def spectrum(points_or_key, *, n: int | None = None, m: int | None = None, k: int = 512,
             precision: str = DEFAULT_PRECISION, seed: int = 1, rings: str = "centred", batch: int = 0,
             wrap: bool = False, device: str = "") -> Spectrum:
    """The spectrum of a sampler key (``stochspec spectrum``: n defaults to 256, m to 20) or of points shaped
    (n, 2) or (m, n, 2) with coordinates in [0, 1) (``stochspec analyze``; ``wrap=True`` takes them modulo 1).
    The arrays are the float64 statistics the CLI computes before it stores them as float32 EXR."""
    k = _int(k, "k")
    batch = _int(batch, "batch")
    if isinstance(points_or_key, str):
        if wrap:
            raise ValueError("wrap: only for points given as an array")
        d = _stochspec.spectrum_of_sampler(points_or_key, 256 if n is None else _int(n, "n"),
                                           20 if m is None else _int(m, "m"), k, precision, _int(seed, "seed"),
                                           rings, batch, device)
        return _checked(_spectrum(d))
    array = np.asarray(points_or_key)
    if array.dtype.kind not in "fiu":
        raise TypeError(f"points: expected real numbers, got dtype {array.dtype}")
    shape = array.shape
    if array.ndim in (2, 3):
        given_n, given_m = (shape[0], 1) if array.ndim == 2 else (shape[1], shape[0])
        if n is not None and n != given_n:
            raise ValueError(f"n = {n} but the points hold n = {given_n} per realization")
        if m is not None and m != given_m:
            raise ValueError(f"m = {m} but the points hold m = {given_m} realizations")
    d = _stochspec.spectrum_of_points(array, k, precision, rings, batch, bool(wrap), device)
    return _checked(_spectrum(d))


@dataclass
class Integration:
    """Secondary estimates of ``instances`` random instances of an integrand (``stochspec integrate``).

    estimates[i, r] is (1/N) sum_j f_i(x_j) on realization i*m + r of the sampler; references[i] the analytic
    integral of instance i. summary holds the CLI's CSV columns for this (key, integrand, n): rel_error,
    rel_error_se, rel_variance, rel_variance_log_se, mean_error, mean_error_se (docs/integration.md).
    """

    key: str
    integrand: str
    n: int
    seed: int
    estimates: np.ndarray
    references: np.ndarray
    summary: dict
    manifest: dict = field(default_factory=dict)

    @property
    def mean(self) -> np.ndarray:
        """Per instance: the mean of its m estimates."""
        return self.estimates.mean(axis=1)

    @property
    def bias(self) -> np.ndarray:
        """Per instance: mean estimate minus the analytic integral."""
        return self.mean - self.references

    @property
    def variance(self) -> np.ndarray:
        """Per instance: the unbiased variance of its m estimates."""
        return self.estimates.var(axis=1, ddof=1)


def integrate(key: str, integrand: str = "I", n: int = 256, m: int = 50, *, instances: int = 10, seed: int = 1,
              twin: bool = False, device: str = "") -> Integration:
    """``stochspec integrate -s KEY --integrand I -n N -m M --instances C --seed S``: the secondary estimates of
    sampler ``key`` on ``instances`` instances of ``integrand`` (one of ``integrands``), m realizations each,
    validated as the CLI validates them. ``twin=True`` evaluates the same points (from the device's sampler) on
    the CPU twin in fp64 instead."""
    d = _stochspec.integrate(key, integrand, _int(n, "n"), _int(m, "m"), _int(instances, "instances"),
                             _int(seed, "seed"), bool(twin), device)
    d["manifest"] = json.loads(d["manifest"])
    return Integration(**d)


def render(scene: str | os.PathLike, key: str = "jitter", spp: int = 16, *, seed: int = 1,
           domains: dict | None = None, effects: dict | None = None, device: str = "") -> np.ndarray:
    """``stochspec render SCENE -s KEY --spp S --seed X --no-reference``: the image of a scene file
    (experiments/scenes/*.toml) as float32 (height, width, 3), the values the CLI writes to its EXR. ``domains``
    maps a domain (pixel, lens, light, time) to its sampler key (``--domain``), ``effects`` an effect name to
    True or False (``--effect NAME=on|off``). A RuntimeWarning says when the image disagreed with the CPU twin
    (the CLI then exits with 6)."""
    scene = os.fspath(scene)
    if not os.path.exists(scene):
        raise FileNotFoundError(2, "No such file or directory", scene)
    domains = {} if domains is None else dict(domains)
    effects = {} if effects is None else dict(effects)
    for name, on in effects.items():
        if not isinstance(on, bool):
            raise TypeError(f"effects[{name!r}]: expected True or False, got {on!r}")
    d = _stochspec.render(scene, key, _int(spp, "spp"), _int(seed, "seed"), domains, effects, device)
    check = d["check"]
    if not check["passed"]:
        warnings.warn(f"stochspec: the render disagreed with its CPU twin ({check['mismatches']} of "
                      f"{check['pixels']} pixels, {check['edge_flips']} edge flips)", RuntimeWarning, stacklevel=2)
    return d["image"]


def load(path: str | os.PathLike, *, rings: str = "centred") -> Spectrum | np.ndarray | dict:
    """Reads what the suite writes.

    A spectrum's ``<stem>.exr`` (float32 values), ``<stem>.radial.csv`` or ``<stem>.json``, each with whichever
    of the other two lie beside it, or a shard, checkpoint or run state file (``.state``: the fp64 statistics of
    its realizations, radial rings recomputed): a Spectrum. A render's ``<stem>.exr`` (or its ``.json``): its
    image as ``render`` returns it, float32 (height, width, 3). Any other CSV the suite writes (``measure``'s
    ``.pcf.csv``, ``.discrepancy.csv``, ``.mindist.csv``; ``integrate``'s estimates and convergence tables): a
    dict of its columns. Any other manifest (``<stem>.measures.json``, an integration's ``<name>.json``): a dict
    with the manifest under ``manifest`` and the columns of each CSV it lists under the output's name."""
    path = os.fspath(path)
    if path.endswith((".state", ".exr", ".csv", ".json")) and not os.path.exists(path):
        raise FileNotFoundError(2, "No such file or directory", path)
    if path.endswith(".state"):
        return _spectrum(_stochspec.load_state(path, rings))
    if path.endswith(".csv") and not path.endswith(".radial.csv"):
        return _read_csv(path)[0]
    for suffix in (".radial.csv", ".exr", ".json"):
        if path.endswith(suffix):
            stem = path[: -len(suffix)]
            break
    else:
        raise ValueError(f"{path}: not a stochspec output (expected .exr, .csv, .json or .state)")
    manifest = {}
    if os.path.exists(stem + ".json"):
        with open(stem + ".json", encoding="utf-8") as f:
            manifest = json.load(f)
    config = manifest.get("config", {})
    if path.endswith(".json") and "k" not in config and "scene" not in manifest:
        out = {"manifest": manifest}
        folder = os.path.dirname(path)
        for name, output in manifest.get("outputs", {}).items():
            if isinstance(output, str) and output.endswith(".csv"):
                out[name] = _read_csv(os.path.join(folder, output))[0]
        return out
    s = None
    if os.path.exists(stem + ".exr"):
        exr = _stochspec.load_exr(stem + ".exr")
        if isinstance(exr, np.ndarray):  # a render's image
            return exr
        s = _spectrum(exr)
    radial, comments = {}, []
    if os.path.exists(stem + ".radial.csv"):
        radial, comments = _read_csv(stem + ".radial.csv")
    if s is None:
        origin = manifest.get("sampler", manifest.get("input", {}))
        s = Spectrum(k=config.get("k", 0), n=origin.get("n", 0), realizations=config.get("realizations", 0))
    s.radial = radial
    s.manifest = manifest
    written = [("psa" if "(PSA's rings)" in c else "centred") for c in comments if c.startswith("# rings: ")]
    s.rings = config.get("rings", written[0] if written else "centred")
    return s


# Columns of the suite's CSVs that hold integers; text columns (strategy, testcase, verdict, …) stay str.
_INTEGER_COLUMNS = {"radius", "count", "pairs", "realization", "n", "n_min", "n_max", "instances"}


def _read_csv(path: str) -> tuple[dict, list[str]]:
    """A CSV as the suite writes it ('#' comment lines, a header, rows): its columns as arrays (int64 for the
    integer columns, float64 where every value is a number, empty ones NaN, else str) and its comment lines."""
    with open(path, encoding="utf-8") as f:
        lines = [line for line in f]
    comments = [line.rstrip("\n") for line in lines if line.startswith("#")]
    body = [line for line in lines if not line.startswith("#") and line.strip()]
    if not body:
        raise OSError(f"{path}: no header line")
    rows = list(csv.reader(body))
    header, data = rows[0], rows[1:]
    for number, row in enumerate(data):
        if len(row) != len(header):
            raise OSError(f"{path}: row {number + 1} has {len(row)} fields, the header {len(header)}")
    out = {}
    for i, name in enumerate(header):
        values = [r[i] for r in data]
        try:
            if name in _INTEGER_COLUMNS:
                out[name] = np.array([int(v) for v in values], dtype=np.int64)
                continue
        except ValueError as e:
            raise OSError(f"{path}: column {name}: {e}") from None
        try:
            out[name] = np.array([float(v) if v else np.nan for v in values], dtype=np.float64)
        except ValueError:
            out[name] = np.array(values, dtype=str)
    return out, comments


discrepancy_kinds = ("l2star", "centered", "wraparound", "symmetric", "generalized")


def pcf(points, *, bins: int = 100, wrap: bool = False, device: str = "") -> tuple[np.ndarray, np.ndarray]:
    """The pair correlation function g(r) on the unit torus, averaged over realizations: (r, g) with r the centres
    of ``bins`` bins of width 1/(2 bins) over [0, 1/2); g = 1 for uniform random points (``analyze --measures pcf``,
    docs/measures.md). ``points`` as ``points()`` returns them, (m, n, 2) or (n, 2), n >= 2."""
    d = _stochspec.measures_of_points(points, "pcf", _int(bins, "bins"), bool(wrap), device)
    return d["r"], d["g"]


def discrepancy(points, kind: str = "l2star", *, wrap: bool = False, device: str = "") -> np.ndarray:
    """The L2 discrepancy of each realization, shape (m,): the discrepancy itself, not its square. ``kind`` is one
    of ``discrepancy_kinds`` (``analyze --measures discrepancy``, docs/measures.md)."""
    if kind not in discrepancy_kinds:
        raise ValueError(f"kind: unknown discrepancy '{kind}' (known: {', '.join(discrepancy_kinds)})")
    return _stochspec.measures_of_points(points, "discrepancy", 1, bool(wrap), device)[kind]


def min_distance(points, *, wrap: bool = False, device: str = "") -> np.ndarray:
    """The minimum toroidal distance between two points of each realization, shape (m,) (``analyze --measures
    mindist``; the relative radius is this over sqrt(2 / (sqrt(3) n)), docs/measures.md)."""
    return _stochspec.measures_of_points(points, "mindist", 1, bool(wrap), device)["min_distance"]


def _int(value, name: str) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        raise TypeError(f"{name}: expected an integer, got {value!r}")
    value = int(value)
    if not -(2**62) <= value < 2**62:
        raise ValueError(f"{name}: {value} is out of range")
    return value
