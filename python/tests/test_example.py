"""examples/python_spectrum.py runs and prints what it says (small sizes)."""

import os
import subprocess
import sys

from conftest import REPO


def test_example_runs():
    p = subprocess.run([sys.executable, str(REPO / "examples" / "python_spectrum.py"), "--n", "16", "--m", "3", "--k",
                        "32"], capture_output=True, text=True, timeout=120, env=os.environ)
    assert p.returncode == 0, p.stderr
    lines = p.stdout.splitlines()
    assert lines[0].startswith("device: ")
    assert "grid     check passed" in p.stdout and "ujitter  check passed" in p.stdout
    table = lines[lines.index(next(line for line in lines if line.lstrip().startswith("radius"))) + 1:]
    assert len(table) == 8 and table[0].split()[:3] == ["0", "16.0000", "16.0000"]
