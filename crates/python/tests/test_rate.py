"""`rate` against the paper's formulas (section 3) on hand-made situations, and against the
CLI's `sslplan rate --json` on the same situation."""

import json
import math

import numpy as np
import pytest

import sslplan

GOAL = (6.0, 0.0)  # Division A: the opponent goal centre at x = length / 2
ALPHA_MIN, ALPHA_MAX = math.radians(45), math.radians(100)


def rel(x, lo, hi):
    return min(1.0, max(0.0, (x - lo) / (hi - lo)))


def expected_free(origin, target):
    """Equations 9, 10, 12, 13 with no opponent: free corridor, p_pass = 1."""
    a = (origin[0] - target[0], origin[1] - target[1])
    b = (GOAL[0] - target[0], GOAL[1] - target[1])
    d_pass, d_shot = math.hypot(*a), math.hypot(*b)
    alpha = math.acos(max(-1.0, min(1.0, (a[0] * b[0] + a[1] * b[1]) / (d_pass * d_shot))))
    p_angle = 1.0 - rel(alpha, ALPHA_MIN, ALPHA_MAX)
    p_dist_goal = 1.0 - rel(d_pass + d_shot, 0.0, 12.0)
    p_dist_pass = 1.0 - rel(d_pass, 0.0, 9.0)
    return p_angle, p_dist_goal, p_dist_pass


FREE = {"field": "division_a", "origin": [-2.0, 1.0], "ours": [{"id": 4, "pos": [3.0, -1.0]}]}


def test_free_field_follows_the_formulas():
    targets = np.array([[3.0, -1.0], [4.0, 2.5], [-4.0, 3.0], [1.0, 1.0], [5.0, 0.2]])
    r = sslplan.rate(FREE, targets=targets)
    assert r.x is None and r.s_pass.shape == (5,)
    for k, t in enumerate(targets):
        p_angle, p_dist_goal, p_dist_pass = expected_free(FREE["origin"], t)
        assert r.p_angle[k] == pytest.approx(p_angle, abs=1e-12)
        assert r.p_dist_goal[k] == pytest.approx(p_dist_goal, abs=1e-12)
        assert r.p_dist_pass[k] == pytest.approx(p_dist_pass, abs=1e-12)
        assert r.p_pass[k] == 1.0
        # equation 12 with the floors 0.75, equation 13
        s_rgoal = p_angle * p_dist_goal * max(r.p_goal[k], 0.75) * 1.0
        assert r.s_rgoal[k] == pytest.approx(s_rgoal, abs=1e-12)
        assert r.s_pass[k] == pytest.approx(p_dist_pass, abs=1e-12)


def test_goal_in_full_view_scores_one():
    # 1 m in front of the goal centre the 1.8 m goal spans 2 atan(0.9) >> 0.2 rad
    r = sslplan.rate(FREE, targets=[[5.0, 0.0]])
    assert r.p_goal[0] == 1.0


def test_an_opponent_on_the_pass_line_blocks_it():
    situation = dict(FREE, opponents=[{"pos": [0.5, 0.0]}])  # midway between origin and target
    r = sslplan.rate(situation, targets=[[3.0, -1.0]])
    assert r.p_pass[0] == 0.0
    assert r.s_pass[0] == 0.0
    free = sslplan.rate(FREE, targets=[[3.0, -1.0]])
    assert free.p_pass[0] == 1.0


def test_grid_equals_the_cli(cli, write_json):
    situation = {
        "field": "division_a",
        "origin": [0.5, -0.5],
        "ours": [{"id": 1, "pos": [3, 2]}, {"id": 2, "pos": [-1, -3]}, {"id": 3, "pos": [0.5, -0.5]}],
        "opponents": [{"pos": [2, 1]}, {"pos": [4.5, -0.5], "vel": [0.5, 0]}],
    }
    path = write_json("situation.json", situation)
    out = json.loads(cli("rate", "--situation", path, "--grid", "0.25", "--json", "-"))
    r = sslplan.rate(situation, grid=0.25)
    ny, nx = r.s_pass.shape
    assert (nx, ny) == (48, 36) and r.x.shape == (nx,) and r.y.shape == (ny,)
    assert len(out["points"]) == nx * ny
    for i, point in enumerate(out["points"]):
        iy, ix = divmod(i, nx)
        assert [r.x[ix], r.y[iy]] == pytest.approx(point["pos"], abs=1e-12)
        assert list(r.points[i]) == pytest.approx(point["pos"], abs=1e-12)
        for key in ("p_angle", "p_dist_goal", "p_dist_pass", "p_pass", "p_goal", "s_rgoal", "s_pass"):
            assert getattr(r, key)[iy, ix] == point[key]
    assert r.best.robot_id == out["best"]["robot_id"]
    assert list(r.best.pos) == out["best"]["pos"]
    assert r.best.strategy == out["best"]["strategy"]


def test_targets_equal_the_cli(cli, write_json):
    targets = [[1.0, 2.0], [5.5, -0.3], [-5.9, 4.4]]
    sit = write_json("s.json", FREE)
    tgt = write_json("t.json", targets)
    out = json.loads(cli("rate", "--situation", sit, "--targets", tgt, "--json", "-"))
    r = sslplan.rate(FREE, targets=np.array(targets))
    for k, point in enumerate(out["points"]):
        assert r.s_rgoal[k] == point["s_rgoal"] and r.p_goal[k] == point["p_goal"]


def test_situation_from_a_file_and_numpy_positions(write_json):
    path = write_json("s.json", FREE)
    numpy_form = dict(FREE, origin=np.array([-2.0, 1.0]))
    a = sslplan.rate(path, targets=[[1, 1]])
    b = sslplan.rate(numpy_form, targets=[[1, 1]])
    assert a.s_rgoal[0] == b.s_rgoal[0]
