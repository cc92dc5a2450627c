"""`Sim` stepped from Python: the same run as `evaluate`, destinations set from outside."""

import math

import pytest

import sslplan

SCENARIO = {
    "robots": [{"id": 0, "start": [-2, 0], "dest": [2, 0]}, {"id": 1, "start": [2, 0.1], "dest": [-2, 0]}],
    "opponents": [{"pos": [0, 1.5], "vel": [0, -0.3]}],
    "time_limit_s": 12,
}


def test_stepping_to_the_end_is_the_evaluated_run():
    summary = sslplan.evaluate(SCENARIO, seed=4, threads=1)
    sim = sslplan.Sim(SCENARIO, seed=4)
    ticks = 0
    while not sim.step():
        ticks += 1
    run = summary["per_run"][0]
    assert sim.all_reached == run["reached"]
    if run["reached"]:
        assert sim.time == pytest.approx(run["reach_time_s"], abs=1e-9)
    events = sim.events()
    assert events["contacts"] == run["contacts"] == sim.contacts
    assert events["field_exits"] == run["field_exits"]
    assert events["defense_area_entries"] == run["defense_area_entries"]
    assert ticks > 100


def test_world_and_set_destination():
    sim = sslplan.Sim(SCENARIO)
    world = sim.world()
    assert world["time"] == 0.0 and world["ball"] is None
    assert [(r["team"], r["id"], r["planned"]) for r in world["robots"]] == [
        ("own", 0, True), ("own", 1, True), ("opponent", 0, False)]
    assert world["robots"][0]["pos"] == (-2.0, 0.0)
    sim.step(50)
    assert sim.time == pytest.approx(0.5)
    sim.set_destination(0, (-1.0, -2.0))
    while not sim.step(100):
        pass
    assert sim.all_reached
    me = sim.world()["robots"][0]
    assert math.dist(me["pos"], (-1.0, -2.0)) <= 0.05


def test_bad_sim_input():
    with pytest.raises(ValueError, match="no planner-controlled robot 7 in team own"):
        sslplan.Sim(SCENARIO).set_destination(7, (0, 0))
    with pytest.raises(ValueError, match="dest \\[NaN, 0\\] m must be finite"):
        sslplan.Sim(SCENARIO).set_destination(0, (math.nan, 0))
    with pytest.raises(ValueError, match='team must be "own" or "opponent"'):
        sslplan.Sim(SCENARIO).set_destination(0, (0, 0), team="blue")
    with pytest.raises(TypeError, match="unexpected keyword argument 'colour'"):
        sslplan.Sim(SCENARIO, colour=1)
    with pytest.raises(ValueError, match="--noise-pos must be a number in"):
        sslplan.Sim(SCENARIO, noise_pos=-1.0)
    with pytest.raises(TypeError):
        sslplan.Sim(SCENARIO).step("many")
