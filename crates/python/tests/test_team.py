"""`TeamPlanner` binds the Rust team planner: with nothing in the way the plan is the direct
trajectory (the same as `Trajectory2d` with the model's limits); errors mean stop."""

import pytest

import sslplan


def test_a_free_robot_gets_the_direct_trajectory():
    world = sslplan.World(robots=[{"team": "blue", "id": 3, "pos": (-1.0, 0.5), "vel": (0.5, 0.0)}])
    model = sslplan.TeamModel()
    plans = sslplan.TeamPlanner("blue", model).plan(world, {3: (2.0, -1.0)})
    plan = plans[3]
    assert plan.ok and plan.error is None and plan.safety == "free"
    limits = model.limits
    direct = sslplan.Trajectory2d((-1.0, 0.5), (0.5, 0.0), (2.0, -1.0), limits["vmax"], limits["amax"])
    assert plan.intermediate_destination is None
    assert plan.trajectory.total_time == pytest.approx(direct.total_time, abs=1e-9)
    for k in range(11):
        t = direct.total_time * k / 10
        assert plan.trajectory.sample(t)[0] == pytest.approx(direct.sample(t)[0], abs=1e-9)
    assert plan.counters["trajectories_generated"] >= 1
    # Made on first access, then the same object.
    assert plan.trajectory is plan.trajectory and plan.counters is plan.counters
    assert set(plan.counters) == {
        "trajectories_generated",
        "candidates",
        "candidates_pruned",
        "collision_checks",
        "steps",
        "grid_cells_expanded",
        "work_cap_hit",
        "grid_cap_hit",
    }
    assert plan.counters["work_cap_hit"] is False and plan.counters["grid_cap_hit"] is False
    assert plan.time_to_collision is None and plan.penalty > 0


def test_a_capped_call_says_so():
    # A wall of standing opponents across the straight line: the robot must search, and a
    # cap of 5 trajectories stops the search (the counters say so); the default does not.
    opponents = [{"team": "yellow", "id": i, "pos": (0.0, -1.0 + 0.18 * i)} for i in range(12)]
    world = sslplan.World(robots=[{"team": "blue", "id": 0, "pos": (-2.0, 0.0)}] + opponents)
    capped = sslplan.TeamModel(planner={"max_trajectories_per_call": 5})
    free = sslplan.TeamPlanner("blue", sslplan.TeamModel()).plan(world, {0: (2.0, 0.0)})[0]
    cut = sslplan.TeamPlanner("blue", capped).plan(world, {0: (2.0, 0.0)})[0]
    assert free.ok and cut.ok
    assert free.counters["trajectories_generated"] > 5 and free.counters["work_cap_hit"] is False
    assert cut.counters["trajectories_generated"] <= 5 and cut.counters["work_cap_hit"] is True


def test_the_call_times_are_reported():
    world = sslplan.World(robots=[{"team": "blue", "id": i, "pos": (-1.0, i * 0.5)} for i in range(3)])
    planner = sslplan.TeamPlanner("blue")
    planner.plan(world, {i: (2.0, i * 0.5) for i in range(3)})
    assert planner.last_call_ms >= 0 and planner.last_call_cpu_ms >= 0


def test_errors_mean_stop():
    world = sslplan.World(robots=[{"team": "blue", "id": 1, "pos": (0, 0)}], game="halt")
    plans = sslplan.TeamPlanner("blue").plan(world, {1: (1, 1), 7: {"dest": (1, 1)}})
    assert not plans[1].ok and plans[1].trajectory is None
    assert "halted" in plans[1].error
    assert not plans[7].ok


def test_a_robot_in_the_way_is_avoided():
    world = sslplan.World(robots=[{"team": "blue", "id": 0, "pos": (-2, 0)}, {"team": "yellow", "id": 0, "pos": (0, 0)}])
    plan = sslplan.TeamPlanner("blue").plan(world, {0: (2, 0)})[0]
    assert plan.ok and plan.intermediate_destination is not None


def test_bad_team_input():
    with pytest.raises(ValueError, match="unknown variant `green`"):
        sslplan.TeamPlanner("green")
    with pytest.raises(ValueError, match="invalid team model"):
        sslplan.TeamModel(limits={"vmax": -1.0})
    with pytest.raises(ValueError, match="unknown key \"speed\""):
        sslplan.TeamModel(speed=1.0)
    with pytest.raises(ValueError, match="robots"):
        sslplan.World(robots=[{"team": "blue", "pos": (0, 0)}])
    with pytest.raises(ValueError, match="field"):
        sslplan.World(field="division_z")
    with pytest.raises(ValueError):
        sslplan.World(robots=[{"team": "blue", "id": 1, "pos": (float("nan"), 0)}])
    world = sslplan.World(robots=[{"team": "blue", "id": 1, "pos": (0, 0)}])
    with pytest.raises(ValueError, match="unknown key"):
        sslplan.TeamPlanner("blue").plan(world, {1: {"dest": (1, 1), "speed": 2}})
    with pytest.raises(ValueError, match="vmax must be greater than 0"):
        sslplan.TeamPlanner("blue").plan(world, {1: {"dest": (1, 1), "vmax": -2, "amax": 3}})


def test_planned_sample_many_equals_sample():
    # A direct plan and a two-part one (around the opponent), sampled on sorted and shuffled
    # times through the switch and past the end: the same numbers as `sample`, bit for bit.
    import numpy as np

    world = sslplan.World(robots=[{"team": "blue", "id": 0, "pos": (-2, 0)}, {"team": "yellow", "id": 0, "pos": (0, 0)}])
    plans = sslplan.TeamPlanner("blue").plan(world, {0: (2, 0)})
    free = sslplan.TeamPlanner("blue").plan(sslplan.World(robots=[{"team": "blue", "id": 1, "pos": (1, 1)}]), {1: (-1, 2)})
    rng = np.random.default_rng(7)
    for traj in (plans[0].trajectory, free[1].trajectory):
        total, switch = traj.total_time, traj.t_switch
        sorted_ts = np.concatenate([[-1.0, 0.0, switch], np.linspace(0.0, total, 301), [total + 1.0]])
        for ts in (sorted_ts, rng.permutation(sorted_ts)):
            many = traj.sample_many(ts)
            assert many[0].shape == (len(ts), 2)
            for k, t in enumerate(ts):
                one = traj.sample(float(t))
                for i in range(3):
                    assert np.array_equal(many[i][k], np.asarray(one[i])), (t, i, many[i][k], one[i])
    assert plans[0].intermediate_destination is not None and 0 < plans[0].trajectory.t_switch < plans[0].trajectory.total_time
