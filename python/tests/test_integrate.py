"""stochspec.integrate: the summary `stochspec integrate` writes (%.17g, so exactly) for the same settings, the CPU
twin on the device's points, and the CLI's validation with its messages."""

import numpy as np
import pytest

import stochspec
from test_errors import cli_message

COLUMNS = ["rel_error", "rel_error_se", "rel_variance", "rel_variance_log_se", "mean_error", "mean_error_se"]


def csv_rows(columns):
    """integrate.csv's columns (stochspec.load) as rows keyed by (strategy, testcase, n)."""
    return {(s, t, int(n)): {c: columns[c][i] for c in COLUMNS}
            for i, (s, t, n) in enumerate(zip(columns["strategy"], columns["testcase"], columns["n"]))}


# Grid-based, random, Gaussian jitter, a scrambled sequence and host-side Poisson; triangles, zone plate, trig.
@pytest.mark.parametrize("integrand,keys", [("I", ["jitter", "random", "sobol.owen"]),
                                            ("zoneplate", ["gjitter:0.25", "poisson"]),
                                            ("trig", ["halton", "jitter"])])
def test_summary_equals_the_cli_and_estimates_the_twin(cli, tmp_path, integrand, keys):
    n, m, instances, seed = 64, 6, 3, 7
    cli("integrate", "-s", ",".join(keys), "--integrand", integrand, "-n", n, "-m", m, "--instances", instances,
        "--seed", seed, "--out", tmp_path)
    outputs = stochspec.load(tmp_path / "integrate.json")
    assert outputs["manifest"]["config"]["strategies"] == keys
    written = csv_rows(outputs["estimates_csv"])
    assert written == csv_rows(stochspec.load(tmp_path / "integrate.csv"))
    for key in keys:
        r = stochspec.integrate(key, integrand, n, m, instances=instances, seed=seed)
        assert r.estimates.shape == (instances, m) and r.estimates.dtype == np.float64
        assert r.summary == written[key, integrand, n], key
        twin = stochspec.integrate(key, integrand, n, m, instances=instances, seed=seed, twin=True)
        # The sums differ only in order and in the device's cos/sin/exp (tests/test_integrate_gpu.cpp).
        np.testing.assert_allclose(r.estimates, twin.estimates, rtol=0, atol=1e-13, err_msg=key)
        np.testing.assert_array_equal(r.references, twin.references)
        assert r.manifest["config"]["integrand"] == integrand and r.manifest["sampler"]["n"] == n


def test_summary_is_of_the_estimates_instance_by_instance():
    # Row i of estimates is instance i (realizations i*m ... i*m + m - 1): the summary's definitions
    # (host/integrate/convergence.h) recomputed from the array.
    r = stochspec.integrate("random", "gauss", 32, 5, instances=4, seed=3)
    mean = r.estimates.mean(axis=1)
    assert r.summary["rel_error"] == pytest.approx(np.mean(mean / r.references - 1), rel=1e-12)
    assert r.summary["rel_variance"] == pytest.approx(np.mean(r.variance / mean**2), rel=1e-12)
    assert r.summary["mean_error"] == pytest.approx(np.mean(r.estimates - r.references[:, None]), abs=1e-15)
    assert len(set(r.references)) == 4  # independent instances


def test_every_integrand_runs():
    assert stochspec.integrands == ("I", "II", "III", "zoneplate", "trig", "gauss")
    for name in stochspec.integrands:
        r = stochspec.integrate("jitter", name, 16, 2, instances=1)
        assert r.integrand == name and np.all(np.isfinite(r.estimates))


def test_bad_values_raise_with_the_cli_message(cli):
    with pytest.raises(ValueError) as e:
        stochspec.integrate("jitter", "I", 15, 4)
    assert str(e.value) == cli_message(cli, "integrate", "-s", "jitter", "-n", 15, "-m", 4)
    with pytest.raises(ValueError) as e:
        stochspec.integrate("jitter", "IV", 16, 4)
    assert str(e.value) == cli_message(cli, "integrate", "-s", "jitter", "--integrand", "IV", "-n", 16)
    with pytest.raises(ValueError) as e:
        stochspec.integrate("nosuchsampler", "I", 16, 4)
    assert str(e.value) == cli_message(cli, "integrate", "-s", "nosuchsampler", "-n", 16)
    with pytest.raises(ValueError, match=r"^m must be in \[2, "):
        stochspec.integrate("random", "I", 16, 1)  # a variance needs two
    with pytest.raises(ValueError, match=r"^instances must be in \[1, "):
        stochspec.integrate("random", "I", 16, 4, instances=0)
    with pytest.raises(ValueError, match="instances × M"):
        stochspec.integrate("random", "I", 16, 2**24, instances=2)
    with pytest.raises(ValueError, match="seed"):
        stochspec.integrate("random", "I", 16, 4, seed=-1)
    with pytest.raises(TypeError):
        stochspec.integrate("random", "I", 16.0, 4)
