"""Shared fixtures: the stochspec binary of the same build (STOCHSPEC_BINARY, set by the ctest that runs pytest),
and readers for what it writes."""

import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def binary():
    path = os.environ.get("STOCHSPEC_BINARY", str(REPO / "build" / "stochspec"))
    assert os.access(path, os.X_OK), f"no stochspec binary at {path} (set STOCHSPEC_BINARY)"
    return path


@pytest.fixture
def cli(binary):
    """Runs the binary; returns the CompletedProcess (stdout and stderr as text)."""

    def run(*args, check=True):
        p = subprocess.run([binary, *map(str, args)], capture_output=True, text=True, timeout=120)
        if check:
            assert p.returncode == 0, p.stderr
        return p

    return run


def read_utk_bin(path):
    """UTK .bin as `stochspec points -o X.bin` writes it (f64): shape (m, n, 2)."""
    raw = Path(path).read_bytes()
    magic, dtype = np.frombuffer(raw[:5], dtype="<u4", count=1)[0], raw[4]
    m, n, d = np.frombuffer(raw[8:20], dtype="<u4")
    assert magic == 0x214B5455 and dtype == 5 and d == 2
    return np.frombuffer(raw[20:], dtype="<f8").reshape(m, n, 2)
