"""Every invalid input raises ValueError or TypeError with the CLI's message; none aborts the
interpreter (a panic crossing into Python would)."""

import math
import subprocess
import sys
import textwrap

import numpy as np
import pytest

import sslplan

NAN, INF = math.nan, math.inf
T2 = sslplan.Trajectory2d
OK2 = dict(s0=(0, 0), v0=(0, 0), s1=(1, 1), vmax=2.0, amax=3.0)
SIT = {"field": "division_a", "origin": [0, 0], "ours": [{"id": 1, "pos": [3, 1]}]}


@pytest.mark.parametrize(
    "kw, message",
    [
        (dict(s0=(NAN, 0)), "s0.x must be a finite number, got NaN"),
        (dict(v0=(0, INF)), "v0.y must be a finite number, got inf"),
        (dict(s1=(2e6, 0)), "s1.x must be at most 1e6 in magnitude, got 2000000"),
        (dict(vmax=-1.0), "vmax must be greater than 0"),
        (dict(amax=0.0), "amax must be greater than 0"),
        (dict(amax=NAN), "amax must be greater than 0"),
        (dict(s0=(1, 2, 3)), "length 2"),
    ],
)
def test_trajectory2d_bad_values(kw, message):
    with pytest.raises(ValueError, match=message.replace("(", r"\(")):
        T2(**{**OK2, **kw})


@pytest.mark.parametrize("kw", [dict(s0="ab"), dict(vmax="fast"), dict(s0=None), dict(v0=3.0)])
def test_trajectory2d_bad_types(kw):
    with pytest.raises(TypeError):
        T2(**{**OK2, **kw})


@pytest.mark.parametrize("cls", [sslplan.Trajectory1d, sslplan.TrajectoryOrientation])
def test_1d_bad_values(cls):
    with pytest.raises(ValueError, match="s0 must be a finite number, got NaN"):
        cls(NAN, 0, 1, 1, 1)
    with pytest.raises(ValueError, match="vmax must be greater than 0"):
        cls(0, 0, 1, 0, 1)
    with pytest.raises(TypeError):
        cls("x", 0, 1, 1, 1)


def test_sampling_bad_times():
    t = T2(**OK2)
    with pytest.raises(ValueError, match="t must be a finite number, got NaN"):
        t.sample(NAN)
    with pytest.raises(ValueError, match="t must be a finite number, got inf"):
        t.sample_many(np.array([0.0, INF]))
    with pytest.raises(TypeError):
        t.sample_many(np.zeros((3, 2)))
    with pytest.raises((TypeError, ValueError)):
        t.sample_many(["a", "b"])
    with pytest.raises(TypeError):
        t.sample("now")


@pytest.mark.parametrize(
    "situation, message",
    [
        ({**SIT, "extra": 1}, "unknown field `extra`"),
        ({**SIT, "origin": [20, 0]}, "origin: position \\[20, 0\\] m lies outside the field boundary"),
        ({**SIT, "origin": [NAN, 0]}, "Out of range float values are not JSON compliant"),
        ({**SIT, "field": "division_c"}, "unknown variant `division_c`"),
        ({**SIT, "ours": [{"id": 1, "pos": [0, 0]}, {"id": 1, "pos": [1, 0]}]}, "id 1 already used"),
        ({**SIT, "params": {"d_max_goal": -1}}, "params.d_max_goal = -1"),
        ({"origin": [0, 0]}, "missing field `field`"),
    ],
)
def test_rate_bad_situations(situation, message):
    with pytest.raises(ValueError, match=message):
        sslplan.rate(situation)


def test_rate_bad_arguments():
    with pytest.raises(ValueError, match=r"grid cell 0.001 m: must be finite and in \[0.01, 3\] m"):
        sslplan.rate(SIT, grid=0.001)
    with pytest.raises(ValueError, match=r"targets must have shape \(N, 2\)"):
        sslplan.rate(SIT, targets=np.zeros((3, 3)))
    with pytest.raises(ValueError, match=r"targets\[1\]: position"):
        sslplan.rate(SIT, targets=[[0, 0], [NAN, 0]])
    with pytest.raises(TypeError, match="situation must be a dict or a path, got object"):
        sslplan.rate(object())
    with pytest.raises(TypeError, match="situation must be a dict or a path, got list"):
        sslplan.rate([1, 2])
    with pytest.raises(ValueError, match="cannot read situation file /nonexistent.json"):
        sslplan.rate("/nonexistent.json")


@pytest.mark.parametrize(
    "kw, message",
    [
        (dict(runs=0), "--runs must be at least 1"),
        (dict(threads=0), "--threads must be at least 1"),
        (dict(noise_pos=-1.0), r"--noise-pos must be a number in \[0, 0.1\] m, got -1"),
        (dict(noise_vel=NAN), r"--noise-vel must be a number in \[0, 1\] m/s, got NaN"),
        (dict(own_margin=INF), r"--own-margin must be a number in \[0, 0.5\] m, got inf"),
        (dict(time_limit=0.0), r"--time-limit must be a number in \(0, 3600\] s, got 0"),
        (dict(sampling="grid"), "--sampling must be systematic or random, got grid"),
        (dict(scenario="/no/such/file.json"), "/no/such/file.json: cannot read"),
        (dict(scenario={"robots": []}), "<dict>: robots: no planner-controlled robot"),
        (dict(runs=-1), "--runs must be a whole number >= 0, got -1"),
        (dict(seed=-5), "--seed must be a whole number >= 0, got -5"),
        (dict(threads=2**70), "--threads must be a whole number >= 0"),
        (dict(threads=1000), "--threads must be at most 256, got 1000"),
        (dict(scenario={"robots": [{"start": [0, 0]}]}), "missing field `dest`"),
        (dict(scenario={"robots": [{"start": [0, 0], "dest": [1, 0], "vmax": -1}]}), "vmax"),
        (dict(scenario={"robots": [], "colour": "red"}), "unknown field `colour`"),
    ],
)
def test_evaluate_bad_settings(kw, message):
    with pytest.raises(ValueError, match=message):
        sslplan.evaluate(**{"runs": 1, **kw})


def test_evaluate_bad_types():
    with pytest.raises(TypeError):
        sslplan.evaluate("random", runs=1.5)
    with pytest.raises(TypeError):
        sslplan.evaluate("random", runs=True)
    with pytest.raises(TypeError):
        sslplan.evaluate("random", runs=1, colour="red")
    with pytest.raises(TypeError, match="scenario must be a name, a path or a dict, got int"):
        sslplan.evaluate(scenario=42, runs=1)


def test_bad_input_never_aborts_the_interpreter():
    # A panic would surface as PanicException (not an Exception) or abort the process.
    script = textwrap.dedent(
        """
        import math, numpy as np, sslplan
        bad = [1e308, -1e308, math.nan, math.inf, -0.0, 0.0, 1e-300, -1.0, 5e-324]
        n = 0
        for a in bad:
            for b in bad:
                for call in (
                    lambda: sslplan.Trajectory2d((a, b), (b, a), (0, 0), a, b),
                    lambda: sslplan.Trajectory2d((0, 0), (a, 0), (b, 1), 3, 3).sample_many([a, b]),
                    lambda: sslplan.Trajectory1d(a, b, 0, abs(a), abs(b)).sample(b),
                    lambda: sslplan.TrajectoryOrientation(a, b, a, 1e15, 1e-15).sample_many(np.array([a])),
                    lambda: sslplan.rate({"field": "division_b", "origin": [0, 0],
                        "opponents": [{"pos": [0, 0], "vel": [a, b]}]}, targets=[[a, b]], grid=abs(a)),
                    lambda: sslplan.evaluate({"robots": [{"start": [0, 0], "dest": [1, 0],
                        "vmax": a, "amax": b}], "time_limit_s": 0.05}, threads=1, time_limit=abs(b)),
                ):
                    try:
                        call()
                    except (ValueError, TypeError, OverflowError):
                        pass
                    n += 1
        print("survived", n)
        """
    )
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    assert "survived 486" in done.stdout
