"""The module computes what the CLI computes, bit for bit: the radial CSV (%.9g) and the run's fp64 state
(--keep-state) against the module's float64 arrays, the EXR against float32 of them, the points exactly."""

import warnings

import numpy as np
import pytest

import stochspec
from conftest import read_utk_bin  # noqa: E402

# Strategies of every kind (grid-based, random, Gaussian jitter with theory columns, scrambled sequence, host-side
# Poisson) across the four precision modes.
CASES = [
    ("jitter", 16, 4, 64, "exact32-acc64"),
    ("random", 20, 3, 64, "fp64"),
    ("gjitter:0.1", 16, 3, 64, "naive32"),
    ("sobol.owen", 32, 2, 64, "exact32"),
    ("poisson", 16, 2, 32, "exact32-acc64"),
]


def stem_of(key):
    return "".join(c if c.isalnum() or c in ".-" else "_" for c in key)


def assert_radial_written(ours, theirs):
    """The CSV holds each float64 printed with %.9g (io/spectrum_files.h): the module's, printed so, exactly."""
    assert list(ours) == list(theirs)
    for name in theirs:
        assert ours[name].dtype == theirs[name].dtype, name
        printed = ours[name] if ours[name].dtype == np.int64 else np.array([float("%.9g" % v) for v in ours[name]])
        np.testing.assert_array_equal(printed, theirs[name], err_msg=name, strict=True)


def assert_radial_equal(ours, theirs):
    assert set(theirs) <= set(ours)
    for name in theirs:
        np.testing.assert_array_equal(ours[name], theirs[name], err_msg=name, strict=True)


def assert_grids(spectrum, other, cast=lambda a: a):
    for name in ("mean", "amplitude", "periodogram", "variance"):
        np.testing.assert_array_equal(cast(getattr(spectrum, name)), getattr(other, name), err_msg=name)


@pytest.mark.parametrize("key,n,m,k,precision", CASES)
def test_spectrum_matches_the_cli(cli, tmp_path, key, n, m, k, precision):
    run = cli("spectrum", "-s", key, "-n", n, "-m", m, "-r", k, "--precision", precision, "--seed", 3, "--out",
              tmp_path, "--keep-state", "--checkpoint-seconds", 0, check=False)
    # naive32 rounds the phase in fp32 and can fail the in-run check (exit 6, outputs written): the module then
    # warns, and its numbers still agree.
    assert run.returncode in (0, 6), run.stderr
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        ours = stochspec.spectrum(key, n=n, m=m, k=k, precision=precision, seed=3)
    assert ours.check_passed == (run.returncode == 0) and len(caught) == (run.returncode != 0)
    stem = tmp_path / stem_of(key)

    written = stochspec.load(f"{stem}.radial.csv")
    assert_radial_written(ours.radial, written.radial)
    # The EXR stores float32: the module's float64, rounded once.
    def f32(a):
        return a.astype(np.complex64).astype(np.complex128) if np.iscomplexobj(a) else a.astype(np.float32).astype(np.float64)
    assert_grids(ours, written, f32)
    # The fp64 state the run accumulated: the module's arrays exactly.
    state = stochspec.load(f"{stem}.state")
    assert_grids(ours, state)
    assert_radial_equal(ours.radial, state.radial)
    assert ours.manifest["sampler"] == written.manifest["sampler"]
    for field in ("k", "realizations", "precision", "rings", "batch"):
        assert ours.manifest["config"][field] == written.manifest["config"][field]
    assert written.manifest["check"]["passed"] == ours.check_passed
    if precision != "naive32":
        assert ours.check_passed


@pytest.mark.parametrize("key,n,m", [("jitter", 16, 3), ("sobol.owen", 20, 2), ("poisson", 12, 2)])
def test_points_match_the_cli(cli, tmp_path, key, n, m):
    cli("points", "-s", key, "-n", n, "-m", m, "--seed", 7, "-o", tmp_path / "p.bin")
    theirs = read_utk_bin(tmp_path / "p.bin")
    ours = stochspec.points(key, n, m, seed=7)
    assert ours.shape == (m, n, 2) and ours.dtype == np.float64 and ours.flags.c_contiguous
    np.testing.assert_array_equal(ours, theirs, strict=True)


def test_points_spectrum_is_the_sampler_spectrum():
    by_key = stochspec.spectrum("gjitter:0.1", n=16, m=3, k=32, seed=5)
    by_points = stochspec.spectrum(stochspec.points("gjitter:0.1", 16, 3, seed=5), k=32)
    assert_grids(by_key, by_points)


def test_array_matches_analyze(cli, tmp_path):
    rng = np.random.default_rng(1)
    pts = rng.random((3, 25, 2))
    with open(tmp_path / "mine.txt", "w") as f:
        for r in pts:
            f.write("#\n")
            for x, y in r:
                f.write(f"{x:.17g} {y:.17g}\n")
    cli("analyze", tmp_path / "mine.txt", "-r", 64, "--out", tmp_path)
    ours = stochspec.spectrum(pts, k=64)
    written = stochspec.load(tmp_path / "mine.exr")
    assert_radial_written(ours.radial, written.radial)
    assert_grids(ours, written, lambda a: a.astype(np.complex64 if np.iscomplexobj(a) else np.float32).astype(a.dtype))
    assert written.manifest["input"]["realizations"] == 3 and ours.manifest["input"]["n"] == 25
