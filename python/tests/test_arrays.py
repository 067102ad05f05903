"""numpy in and out: shapes, dtypes, strides, and what the results look like."""

import numpy as np
import pytest

import stochspec

K = 32


@pytest.fixture(scope="module")
def pts():
    return stochspec.points("random", 24, 2, seed=9)


def same(a, b):
    for name in ("mean", "amplitude", "periodogram", "variance"):
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name), err_msg=name)
    for name in a.radial:
        np.testing.assert_array_equal(a.radial[name], b.radial[name], err_msg=name)


def test_result_arrays(pts):
    s = stochspec.spectrum(pts, k=K)
    assert (s.k, s.n, s.realizations) == (K, 24, 2)
    assert s.mean.dtype == np.complex128 and s.mean.shape == (K, K) and s.mean.flags.c_contiguous
    for name in ("amplitude", "periodogram", "variance"):
        a = getattr(s, name)
        assert a.dtype == np.float64 and a.shape == (K, K) and a.flags.c_contiguous, name
    # Pixel [K/2, K/2] is DC: S(0) = 1 for every realization.
    assert s.mean[K // 2, K // 2] == 1 and s.periodogram[K // 2, K // 2] == 24
    np.testing.assert_allclose(s.amplitude, np.abs(s.mean), rtol=1e-15)  # numpy's |z| may round differently
    assert list(s.radial) == ["radius", "count", "periodogram", "amplitude", "variance", "anisotropy_db"]
    assert s.radial["radius"].dtype == np.int64 and s.radial["radius"].tolist() == list(range(K // 2))
    assert s.manifest["device"]["name"] == stochspec.devices()[0]["name"]


def test_one_realization_is_n_by_2(pts):
    one = stochspec.spectrum(pts[0], k=K)
    assert one.realizations == 1 and np.isnan(one.variance).all()
    same(one, stochspec.spectrum(pts[:1], k=K))


def test_strides_and_order_do_not_matter(pts):
    ref = stochspec.spectrum(pts, k=K)
    same(ref, stochspec.spectrum(np.asfortranarray(pts), k=K))
    wide = np.zeros((2, 48, 4))
    wide[:, ::2, 1:3] = pts
    view = wide[:, ::2, 1:3]
    assert not view.flags.c_contiguous
    same(ref, stochspec.spectrum(view, k=K))
    same(ref, stochspec.spectrum(pts.tolist(), k=K))


def test_float32_input_is_its_float64_values():
    p32 = np.random.default_rng(2).random((2, 16, 2), dtype=np.float32)
    same(stochspec.spectrum(p32, k=K), stochspec.spectrum(p32.astype(np.float64), k=K))


def test_wrap_takes_coordinates_modulo_one(pts):
    shifted = pts.copy()
    shifted[0, 0, 0] -= 1.0  # exact for the fixed-point values points() returns
    shifted[1, 3] += 2.0
    same(stochspec.spectrum(pts, k=K), stochspec.spectrum(shifted, k=K, wrap=True))


def test_points_are_fixed_point_exact():
    p = stochspec.points("sobol", 64, 1)
    assert p.shape == (1, 64, 2)
    assert np.array_equal(p * 2.0**32, np.floor(p * 2.0**32)) and ((p >= 0) & (p < 1)).all()
    # Unscrambled Sobol' points: the first four are (0, 0), (1/2, 1/2) and the two of (1/4, 3/4), (3/4, 1/4).
    assert p[0, :2].tolist() == [[0, 0], [0.5, 0.5]]
    assert sorted(p[0, 2:4].tolist()) == [[0.25, 0.75], [0.75, 0.25]]


def test_devices():
    d = stochspec.devices()
    assert d and {"index", "name", "driver", "float64", "usable"} <= set(d[0])
    assert stochspec.precisions == ("naive32", "exact32", "exact32-acc64", "fp64")
