"""Bad input is refused before any device work, with the CLI's message and a Python exception of the right kind."""

import _thread
import signal
import subprocess
import sys
import threading
import time

import numpy as np
import pytest

import stochspec


def cli_message(cli, *args):
    p = cli(*args, check=False)
    assert p.returncode == 2, p.stderr
    line = p.stderr.strip().splitlines()[-1]
    assert line.startswith("stochspec: ")
    return line[len("stochspec: "):]


def test_bad_values_raise_value_error_with_the_cli_message(cli):
    with pytest.raises(ValueError) as e:
        stochspec.spectrum("nosuchsampler", n=16, m=2, k=32)
    assert str(e.value) == cli_message(cli, "spectrum", "-s", "nosuchsampler", "-n", 16, "-m", 2, "-r", 32)
    with pytest.raises(ValueError) as e:
        stochspec.spectrum("jitter", n=16, m=2, k=33)
    assert str(e.value) == cli_message(cli, "spectrum", "-s", "jitter", "-n", 16, "-m", 2, "-r", 33)
    with pytest.raises(ValueError) as e:
        stochspec.points("jitter", 15)
    assert str(e.value) == cli_message(cli, "points", "-s", "jitter", "-n", 15, "-o", "/tmp/never.txt")
    with pytest.raises(ValueError, match="unknown precision mode 'fp16'"):
        stochspec.spectrum("random", n=4, m=2, k=8, precision="fp16")
    with pytest.raises(ValueError, match="the frequency grid K"):
        stochspec.spectrum("random", n=4, m=2, k=16384)
    with pytest.raises(ValueError, match="seed"):
        stochspec.points("random", 4, seed=2**32)
    with pytest.raises(ValueError, match="rings"):
        stochspec.spectrum("random", n=4, m=2, k=8, rings="square")


def test_bad_arrays():
    good = np.full((2, 8, 2), 0.5)
    for bad, where in [(1.0, "[1, 3, 0] = 1:"), (-1e-300, "[1, 3, 0] = -1e-300:"), (np.nan, "NaN"), (np.inf, "infinite")]:
        p = good.copy()
        p[1, 3, 0] = bad
        with pytest.raises(ValueError, match=where.replace("[", r"\[").replace("]", r"\]")):
            stochspec.spectrum(p, k=16)
    with pytest.raises(ValueError, match=r"shape \(n, 2\) or \(m, n, 2\)"):
        stochspec.spectrum(np.zeros((8, 3)), k=16)
    with pytest.raises(ValueError, match="shape"):
        stochspec.spectrum(np.zeros(8), k=16)
    with pytest.raises(ValueError, match="n = 9"):
        stochspec.spectrum(good, n=9, k=16)
    with pytest.raises(ValueError, match=r"n must be in \[1, 2\^24\] \(got 0\)"):
        stochspec.spectrum(np.zeros((0, 2)), k=16)
    with pytest.raises(TypeError):
        stochspec.spectrum(good.astype(np.complex128), k=16)
    with pytest.raises(TypeError):
        stochspec.spectrum(good, k=16.0)
    with pytest.raises(ValueError, match="wrap"):
        stochspec.spectrum("random", wrap=True)


def test_files_raise_os_error(tmp_path):
    with pytest.raises(FileNotFoundError):
        stochspec.load(tmp_path / "missing.exr")
    (tmp_path / "junk.exr").write_bytes(b"not an exr")
    with pytest.raises(OSError):
        stochspec.load(tmp_path / "junk.exr")
    (tmp_path / "junk.state").write_bytes(b"STOCHSPEC-STATE\n" + b"\0" * 8)
    with pytest.raises(OSError, match="junk.state"):
        stochspec.load(tmp_path / "junk.state")
    with pytest.raises(ValueError):
        stochspec.load(tmp_path / "points.txt")


def test_device_errors():
    with pytest.raises(stochspec.DeviceError):
        stochspec.points("random", 4, device="no such device")
    assert issubclass(stochspec.DeviceError, RuntimeError)
    with pytest.raises(ValueError, match="one device per call"):
        stochspec.points("random", 4, device="all")


def test_ctrl_c_interrupts_between_batches():
    # A run far too long to finish (M = 10^6, one realization per batch); "Ctrl-C" after 0.5 s.
    timer = threading.Timer(0.5, _thread.interrupt_main)
    start = time.monotonic()
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        stochspec.spectrum("random", n=16, m=10**6, k=16, batch=1)
    assert time.monotonic() - start < 10
    # The device was released: the next call runs.
    assert stochspec.spectrum("random", n=16, m=2, k=16).check_passed


def test_the_gil_is_released_during_device_work():
    # One batch of 64 realizations at K = 128: a single call into the device, long enough to count during.
    done = threading.Event()
    result = {}

    def run():
        result["s"] = stochspec.spectrum("random", n=64, m=64, k=128, batch=64)
        done.set()

    thread = threading.Thread(target=run)
    start = time.monotonic()
    thread.start()
    ticks = 0
    while not done.is_set():
        ticks += 1
        time.sleep(0.002)
    thread.join()
    elapsed = time.monotonic() - start
    assert result["s"].check_passed
    assert elapsed > 0.1 and ticks > 0.25 * elapsed / 0.002, (ticks, elapsed)


def test_sigint_ends_a_run_with_keyboard_interrupt(tmp_path):
    # A real SIGINT from outside, as Ctrl-C in a terminal sends it.
    script = tmp_path / "long.py"
    script.write_text("import stochspec, sys\n"
                      "print('go', flush=True)\n"
                      "stochspec.spectrum('random', n=16, m=10**6, k=16, batch=1)\n")
    p = subprocess.Popen([sys.executable, str(script)], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    assert p.stdout.readline() == "go\n"
    time.sleep(0.5)
    p.send_signal(signal.SIGINT)
    _, err = p.communicate(timeout=30)
    assert p.returncode != 0 and err.rstrip().endswith("KeyboardInterrupt"), err


def test_ctrl_c_interrupts_the_measures_between_submissions():
    # 1000 realizations of 2048 points, one submission each: minutes of pairs on lavapipe; "Ctrl-C" after 0.5 s.
    pts = np.random.default_rng(3).random((1000, 2048, 2))
    timer = threading.Timer(0.5, _thread.interrupt_main)
    start = time.monotonic()
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        stochspec.min_distance(pts)
    assert time.monotonic() - start < 10
    assert stochspec.min_distance(pts[0, :16]).shape == (1,)


def test_an_integrate_shard_is_not_a_spectrum_state(tmp_path, cli):
    cli("integrate", "-s", "random", "--integrand", "I", "-n", 16, "-m", 4, "--instances", 2, "--shard", "0/2",
        "--no-plot", "--out", tmp_path)
    shard = next(tmp_path.glob("*.state"))
    with pytest.raises(OSError, match="integrate shard"):
        stochspec.load(shard)


def test_ctrl_c_interrupts_an_integration_between_submissions():
    # 10^5 realizations of 16 384 points (2^20 points a submission): far too long; "Ctrl-C" after 0.5 s.
    timer = threading.Timer(0.5, _thread.interrupt_main)
    start = time.monotonic()
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        stochspec.integrate("random", "I", n=16384, m=100000, instances=1)
    assert time.monotonic() - start < 10
    assert stochspec.integrate("random", "I", n=16, m=4, instances=1).estimates.shape == (1, 4)
