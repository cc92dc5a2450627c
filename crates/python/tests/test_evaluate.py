"""`evaluate` gives the CLI's `--json` summary: same keys, same numbers for the same seed
(all but the measured times)."""

import json

import pytest

import sslplan

# Measured, not simulated: they differ from run to run.
TIMES = {"planning_ms", "planning_cpu_ms", "wall_clock_s"}
RUN_TIMES = {"planning_ms_avg", "planning_ms_max"}


def comparable(summary):
    out = {k: v for k, v in summary.items() if k not in TIMES}
    out["per_run"] = [{k: v for k, v in r.items() if k not in RUN_TIMES} for r in summary["per_run"]]
    return out


def cli_summary(cli, tmp_path, *args):
    path = tmp_path / "summary.json"
    cli("evaluate", *args, "--json", str(path), "--quiet")
    return json.loads(path.read_text())


def test_random_equals_the_cli(cli, tmp_path):
    ours = sslplan.evaluate("random", runs=3, seed=7, threads=2)
    theirs = cli_summary(cli, tmp_path, "--scenario", "random", "--runs", "3", "--seed", "7", "--threads", "2")
    assert set(ours) == set(theirs)
    assert comparable(ours) == comparable(theirs)
    assert ours["runs"] == 3 and len(ours["per_run"]) == 3


def test_flags_equal_the_cli(cli, tmp_path):
    kw = dict(runs=2, seed=3, threads=1, noise_pos=0.01, delay=True, no_safety=True, own_margin=0.05)
    ours = sslplan.evaluate("random", **kw)
    theirs = cli_summary(
        cli, tmp_path, "--scenario", "random", "--runs", "2", "--seed", "3", "--threads", "1",
        "--noise-pos", "0.01", "--delay", "--no-safety", "--own-margin", "0.05",
    )
    assert comparable(ours) == comparable(theirs)
    assert ours["safety_applied"] is False and ours["own_margin"] == 0.05


SCENARIO = {
    "robots": [{"id": 0, "start": [-2, 0], "dest": [2, 0]}, {"id": 1, "start": [2, 0.1], "dest": [-2, 0]}],
    "opponents": [{"pos": [0, 1.5]}],
    "time_limit_s": 8,
}


def test_scenario_dict_equals_the_file(cli, tmp_path, write_json):
    path = write_json("scenario.json", SCENARIO)
    from_dict = sslplan.evaluate(SCENARIO, threads=1)
    from_file = sslplan.evaluate(path, threads=1)
    theirs = cli_summary(cli, tmp_path, "--scenario", path, "--threads", "1")
    assert from_dict["scenario"] == "<dict>" and from_file["scenario"] == path
    for s in (from_dict, from_file):
        s = comparable(s)
        s["scenario"] = path
        assert s == comparable(theirs)
    assert from_dict["robots"] == 2


def test_progress_is_called_once_per_run():
    calls = []
    sslplan.evaluate("random", runs=4, threads=2, progress=lambda done, total: calls.append((done, total)))
    assert sorted(calls) == [(k, 4) for k in range(1, 5)]


def test_an_exception_in_progress_propagates():
    def fail(done, total):
        raise RuntimeError("stop")

    with pytest.raises(RuntimeError, match="stop"):
        sslplan.evaluate("random", runs=2, threads=1, progress=fail)
