"""The spatial measures from Python: the numbers `stochspec measure` writes (%.17g, so exactly), closed forms for
sets small enough to work out by hand, and the CLI's validation."""

import math

import numpy as np
import pytest

import stochspec


@pytest.mark.parametrize("key,n,m", [("jitter", 64, 3), ("random", 50, 2), ("poisson", 40, 2)])
def test_measures_match_the_cli(cli, tmp_path, key, n, m):
    cli("measure", "-s", key, "-n", n, "-m", m, "--seed", 5, "--bins", 16, "--out", tmp_path, "--stem", "x")
    pts = stochspec.points(key, n, m, seed=5)
    r, g = stochspec.pcf(pts, bins=16)
    written = stochspec.load(tmp_path / "x.pcf.csv")
    np.testing.assert_array_equal(r, written["r"])
    np.testing.assert_array_equal(g, written["g"])
    # Counts of pairs at d < 1/2, summed over realizations: integers, at most every pair.
    assert written["pairs"].dtype == np.int64 and 0 < written["pairs"].sum() <= m * n * (n - 1) // 2
    written = stochspec.load(tmp_path / "x.discrepancy.csv")
    np.testing.assert_array_equal(written["realization"], np.arange(m))
    for kind in stochspec.discrepancy_kinds:
        np.testing.assert_array_equal(stochspec.discrepancy(pts, kind), written[kind], err_msg=kind)
    written = stochspec.load(tmp_path / "x.measures.json")
    assert written["manifest"]["config"]["n"] == n
    np.testing.assert_array_equal(stochspec.min_distance(pts), written["mindist_csv"]["min_distance"])


def test_closed_forms_of_small_sets():
    # One point at the centre: Warnock's formula gives D² = 1/9 - 2 (3/8)² + 1/4 = 23/288.
    centre = np.array([[0.5, 0.5]])
    assert stochspec.discrepancy(centre, "l2star") == pytest.approx([math.sqrt(23 / 288)], rel=1e-15)
    # A 4 x 4 grid of cell centres: every nearest neighbour, across the wrap too, is 1/4 away.
    grid = np.array([[(i + 0.5) / 4, (j + 0.5) / 4] for j in range(4) for i in range(4)])
    assert stochspec.min_distance(grid).tolist() == [0.25]
    # Its pairs at distance 1/4 fall in the bin [0.25, 0.3125) of 8 bins, none closer.
    r, g = stochspec.pcf(grid, bins=8)
    assert r.shape == g.shape == (8,) and np.all(g[:4] == 0) and g[4] > 0


def test_shapes_and_bad_input():
    pts = stochspec.points("random", 32, 4, seed=2)
    assert stochspec.discrepancy(pts, "centered").shape == (4,)
    assert stochspec.min_distance(pts[0]).shape == (1,)  # (n, 2) is one realization
    with pytest.raises(ValueError, match="unknown discrepancy"):
        stochspec.discrepancy(pts, "l3")
    with pytest.raises(ValueError, match="bins"):
        stochspec.pcf(pts, bins=0)
    with pytest.raises(ValueError):
        stochspec.min_distance(np.array([[0.5, 0.5]]))  # one point has no pairs
    with pytest.raises(ValueError, match="outside"):
        stochspec.pcf(np.array([[0.5, 1.5], [0.1, 0.2]]))
