"""The example script (examples/python/plot_team.py) runs from a fresh install: it plans every
robot, prints the plans and the best pass, and draws the picture when matplotlib is there."""

import importlib.util
import pathlib
import subprocess
import sys

SCRIPT = pathlib.Path(__file__).resolve().parents[3] / "examples" / "python" / "plot_team.py"


def test_the_example_plans_every_robot(tmp_path):
    out = tmp_path / "team.png"
    done = subprocess.run([sys.executable, str(SCRIPT), str(out)], capture_output=True, text=True, check=False)
    assert done.returncode == 0, done.stderr
    lines = done.stdout.splitlines()
    for i in range(6):
        assert any(line.startswith(f"robot {i}: ") for line in lines), done.stdout
    assert any(line.startswith("best pass: to robot ") for line in lines), done.stdout
    if importlib.util.find_spec("matplotlib") is None:
        assert "no picture: matplotlib is not installed" in done.stdout
    else:
        assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
