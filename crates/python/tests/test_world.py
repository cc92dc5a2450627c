"""`World` takes robots as dicts or as numpy arrays with one row per robot (columns
`World.COLUMNS`), gives the same snapshot both ways and reads the robots back as arrays."""

import numpy as np
import pytest

import sslplan

BLUE = np.array([[3, -1.0, 0.5, 0.5, 0.0, 0.3, 1.0], [0, -4.0, -2.0, 0.0, 0.2, -1.0, 0.0]])
YELLOW = np.array([[1, 0.0, 0.0], [5, 2.0, -1.0]])


def dicts(team, rows):
    """The list-of-dicts form of an array, written out here."""
    out = []
    for row in np.asarray(rows, dtype=float):
        full = list(row) + [0.0] * (7 - len(row))
        out.append({"team": team, "id": int(full[0]), "pos": full[1:3], "vel": full[3:5],
                    "orientation": full[5], "angular_vel": full[6]})
    return out


def test_arrays_give_the_snapshot_of_the_dicts():
    from_arrays = sslplan.World(blue=BLUE, yellow=YELLOW, time=1.5)
    from_dicts = sslplan.World(robots=dicts("blue", BLUE) + dicts("yellow", YELLOW), time=1.5)
    assert from_arrays.to_dict() == from_dicts.to_dict()
    assert sslplan.World.COLUMNS == ("id", "x", "y", "vx", "vy", "orientation", "angular_vel")


def test_arrays_read_back_with_every_column():
    w = sslplan.World(blue=BLUE, yellow=YELLOW.tolist())
    assert w.blue.dtype == np.float64 and w.blue.shape == (2, 7)
    np.testing.assert_array_equal(w.blue, BLUE)
    np.testing.assert_array_equal(w.yellow, np.hstack([YELLOW, np.zeros((2, 4))]))
    d = sslplan.World(robots=dicts("yellow", YELLOW))
    np.testing.assert_array_equal(d.yellow, w.yellow)
    assert d.blue.shape == (0, 7)
    empty = sslplan.World(blue=np.empty((0, 6)))
    assert empty.to_dict()["robots"] == []


def test_lists_and_arrays_add_up_in_order():
    w = sslplan.World(robots=[{"team": "yellow", "id": 9, "pos": (1, 1)}], blue=BLUE[:1, :3])
    robots = w.to_dict()["robots"]
    assert [(r["team"], r["id"]) for r in robots] == [("yellow", 9), ("blue", 3)]


def test_the_planner_plans_the_same_on_both():
    requests = {3: (2.0, 1.0), 0: (3.0, -3.0)}
    a = sslplan.TeamPlanner("blue").plan(sslplan.World(blue=BLUE, yellow=YELLOW), requests)
    b = sslplan.TeamPlanner("blue").plan(
        sslplan.World(robots=dicts("blue", BLUE) + dicts("yellow", YELLOW)), requests
    )
    ts = np.linspace(0, 3, 31)
    for i in requests:
        assert a[i].ok and b[i].ok
        np.testing.assert_array_equal(a[i].trajectory.sample_many(ts)[0], b[i].trajectory.sample_many(ts)[0])


@pytest.mark.parametrize(
    "bad",
    [np.zeros(6), np.zeros((2, 2)), np.zeros((2, 8)), np.zeros((1, 2, 6)), [[1, 2, 3], [1, 2]], 5.0],
    ids=["1-D", "2 columns", "8 columns", "3-D", "ragged", "scalar"],
)
def test_wrong_shapes_raise(bad):
    with pytest.raises(ValueError, match=r"^blue"):
        sslplan.World(blue=bad)


def test_the_shape_message_says_what_fits():
    with pytest.raises(ValueError) as e:
        sslplan.World(yellow=np.zeros((4, 2)))
    assert str(e.value) == (
        "yellow must be an array of shape (N, 3) to (N, 7), one row per robot with the columns "
        "id, x, y, vx, vy, orientation, angular_vel; got shape (4, 2)"
    )


def test_bad_values_raise():
    with pytest.raises(ValueError, match=r"blue\[1, 3\] \(vx\) must be finite, got NaN"):
        sslplan.World(blue=[[0, 0, 0, 0], [1, 0, 0, np.nan]])
    with pytest.raises(ValueError, match=r"yellow\[0, 2\] \(y\) must be finite, got inf"):
        sslplan.World(yellow=[[0, 0, np.inf]])
    for bad_id in (1.5, -1, 2.0**32):
        with pytest.raises(ValueError, match=r"blue\[0, 0\] \(id\) must be a whole number"):
            sslplan.World(blue=[[bad_id, 0, 0]])
    with pytest.raises(ValueError, match="blue: could not convert"):
        sslplan.World(blue=[["one", 0, 0]])
