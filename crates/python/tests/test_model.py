"""`TeamModel` takes every field of the Rust team model by its Rust name (nested structs as
dicts), keeps the Rust defaults for the rest, reads every field back and checks with the
Rust validation. The defaults and the list of fields are checked against the Rust value's
own `Debug` text (the repr), parsed here independently of the binding's field table."""

import math
import re
import subprocess
import os

import pytest

import sslplan

GROUPS = ("opponent", "ball", "limits", "rot_limits", "planner")


def parse_debug(text):
    """Rust `Debug` of a struct (`Name { a: 1.0, b: Inner { c: true }, d: Variant }`) as a
    nested dict of strings."""
    tokens = re.findall(r"[A-Za-z_]\w*|-?[\d.]+(?:e-?\d+)?|NaN|inf|[{}:,]", text)
    pos = 0

    def struct():
        nonlocal pos
        assert re.match(r"[A-Za-z_]\w*$", tokens[pos]) and tokens[pos + 1] == "{", tokens[pos:pos + 3]
        pos += 2
        out = {}
        while tokens[pos] != "}":
            name = tokens[pos]
            assert tokens[pos + 1] == ":"
            pos += 2
            if pos + 1 < len(tokens) and tokens[pos + 1] == "{":
                out[name] = struct()
            else:
                out[name] = tokens[pos]
                pos += 1
            if tokens[pos] == ",":
                pos += 1
        pos += 1
        return out

    return struct()


def leaves(d, prefix=()):
    for k, v in d.items():
        if isinstance(v, dict):
            yield from leaves(v, prefix + (k,))
        else:
            yield prefix + (k,), v


def lookup(d, path):
    for k in path:
        d = d[k]
    return d


def as_python(text):
    if text in ("true", "false"):
        return text == "true"
    if re.match(r"[A-Z]", text):
        return text.lower()
    return float(text)


DEFAULT = sslplan.TeamModel()
RUST = parse_debug(repr(DEFAULT))
FIELDS = [path for path, _ in leaves(RUST)]


def test_every_rust_field_is_a_key_with_the_rust_default():
    d = DEFAULT.to_dict()
    assert set(d) == set(RUST)
    for group in GROUPS:
        assert set(d[group]) == set(RUST[group]), group
    assert len(FIELDS) == len(list(leaves(d))) > 50
    for path, text in leaves(RUST):
        value = lookup(d, path)
        assert value == as_python(text), path
        assert type(value) in (float, bool, int, str), path
    assert DEFAULT.planner["collision_lookahead"] == 3.0 and DEFAULT.planner["num_angles"] == 15
    assert DEFAULT.limits == {"vmax": 3.0, "amax": 3.0}


def changed(path, value):
    """A valid value other than the default."""
    if isinstance(value, bool):
        return not value
    if isinstance(value, str):
        return "random" if value == "systematic" else "systematic"
    if isinstance(value, int):
        return value // 2 if value else 7
    return value * 0.5 if value else 0.01


def kwargs(path, value):
    if len(path) == 1:
        return {path[0]: value}
    return {path[0]: {path[1]: value}}


@pytest.mark.parametrize("path", FIELDS, ids=".".join)
def test_every_field_round_trips(path):
    default = lookup(DEFAULT.to_dict(), path)
    new = changed(path, default)
    m = sslplan.TeamModel(**kwargs(path, new))
    assert lookup(m.to_dict(), path) == new
    read = getattr(m, path[0])
    assert (read if len(path) == 1 else read[path[1]]) == new
    # Only that field changed, and the dict gives the same model back.
    for other, text in leaves(RUST):
        if other != path:
            assert lookup(m.to_dict(), other) == as_python(text), other
    assert sslplan.TeamModel(**m.to_dict()) == m != DEFAULT
    assert DEFAULT.replace(**kwargs(path, new)) == m


def rust_name(path):
    """How the Rust validation names a field."""
    if path[0] in ("limits", "rot_limits"):
        return path[0]
    if path[0] in ("opponent", "ball"):
        return ".".join(path)
    return path[-1]


@pytest.mark.parametrize("path", FIELDS, ids=".".join)
def test_every_bad_value_raises(path):
    default = lookup(DEFAULT.to_dict(), path)
    name = ".".join(path)
    if isinstance(default, bool):
        for bad in ("yes", 1, None):
            with pytest.raises(TypeError, match=re.escape(f"{name} must be a bool")):
                sslplan.TeamModel(**kwargs(path, bad))
        return
    if isinstance(default, str):
        with pytest.raises(ValueError, match=r"planner.sampling must be systematic or random, got \"sobol\""):
            sslplan.TeamModel(**kwargs(path, "sobol"))
        with pytest.raises(TypeError, match=re.escape(f"{name} must be a str")):
            sslplan.TeamModel(**kwargs(path, 1))
        return
    if isinstance(default, int):
        for bad in (-1, 2**64):
            with pytest.raises(ValueError, match=f"invalid team model: planner parameter {path[-1]} is out of range"):
                sslplan.TeamModel(**kwargs(path, bad))
        for bad in (1.5, True, "3"):
            with pytest.raises(TypeError, match=re.escape(f"{name} must be an int")):
                sslplan.TeamModel(**kwargs(path, bad))
        return
    for bad in (math.nan, -math.inf):
        with pytest.raises(ValueError, match=re.escape(f"invalid team model: planner parameter {rust_name(path)} ")):
            sslplan.TeamModel(**kwargs(path, bad))
    for bad in ("1", True, None, [1.0]):
        with pytest.raises(TypeError, match=re.escape(f"{name} must be a number")):
            sslplan.TeamModel(**kwargs(path, bad))


def test_out_of_range_values_raise_the_rust_message():
    cases = {
        "planner parameter border_margin is out of range: 200": {"border_margin": 200.0},
        "planner parameter collision_step is out of range: 0": {"planner": {"collision_step": 0.0}},
        "planner parameter collision_lookahead / collision_step is out of range: 3000": {
            "planner": {"collision_step": 0.001}
        },
        "planner parameter ball.k_switch is out of range: 1.5": {"ball": {"k_switch": 1.5}},
        "planner parameter opponent.acc is out of range: -1": {"opponent": {"acc": -1.0}},
        "planner parameter num_angles * num_distances is out of range: 5000": {
            "planner": {"num_angles": 1000, "num_distances": 5}
        },
        "planner parameter max_trajectories_per_call is out of range: 0": {"planner": {"max_trajectories_per_call": 0}},
    }
    for message, kw in cases.items():
        with pytest.raises(ValueError) as e:
            sslplan.TeamModel(**kw)
        assert str(e.value) == f"invalid team model: {message}"


def test_the_message_is_the_clis(tmp_path):
    exe = os.environ.get("SSLPLAN_CLI")
    if not exe:
        pytest.skip("the sslplan CLI is not built (set SSLPLAN_CLI)")
    done = subprocess.run(
        [exe, "evaluate", "--scenario", "wall", "--border-margin", "200", "--quiet"],
        capture_output=True, text=True, check=False,
    )
    assert done.returncode != 0
    with pytest.raises(ValueError) as e:
        sslplan.TeamModel(border_margin=200)
    assert str(e.value) in done.stderr


def test_unknown_keys_and_wrong_groups():
    with pytest.raises(ValueError, match=r"unknown key \"speed\"; the keys are border_margin, "):
        sslplan.TeamModel(speed=1.0)
    with pytest.raises(ValueError, match=r"unknown key \"vmax\""):
        sslplan.TeamModel(vmax=1.0)
    with pytest.raises(ValueError, match=r"unknown key \"planner.lookahead\"; the planner keys are collision_lookahead, "):
        sslplan.TeamModel(planner={"lookahead": 1.0})
    with pytest.raises(ValueError, match=r"unknown key \"limits.v\""):
        sslplan.TeamModel(limits={"v": 1.0})
    with pytest.raises(TypeError, match="planner must be a dict, got float"):
        sslplan.TeamModel(planner=1.0)
    with pytest.raises(TypeError, match="keys must be strings"):
        sslplan.TeamModel(planner={1: 2.0})
    with pytest.raises(AttributeError, match="no attribute 'vmax'"):
        DEFAULT.vmax  # noqa: B018


def test_nested_dicts_change_only_their_keys():
    m = sslplan.TeamModel(planner={"collision_lookahead": 2.0}, limits={"vmax": 2.0})
    assert m.planner["collision_lookahead"] == 2.0
    assert m.planner["collision_step"] == DEFAULT.planner["collision_step"]
    assert m.limits == {"vmax": 2.0, "amax": 3.0}
    r = m.replace(planner={"sampling": "random"})
    assert r.planner["collision_lookahead"] == 2.0 and r.planner["sampling"] == "random"
    assert m.planner["sampling"] == "systematic"  # m is unchanged (frozen)
    assert "planner" in dir(m) and "replace" in dir(m)


def test_the_planner_plans_with_the_model():
    world = sslplan.World(robots=[{"team": "blue", "id": 3, "pos": (-1.0, 0.5)}])
    for vmax, amax in ((3.0, 3.0), (1.5, 2.0)):
        model = sslplan.TeamModel(limits={"vmax": vmax, "amax": amax})
        plan = sslplan.TeamPlanner("blue", model).plan(world, {3: (2.0, -1.0)})[3]
        direct = sslplan.Trajectory2d((-1.0, 0.5), (0.0, 0.0), (2.0, -1.0), vmax, amax)
        assert plan.trajectory.total_time == pytest.approx(direct.total_time, abs=1e-9)
    # A model without the field border lets the robot leave the field.
    # (The destination moves inside the border: 4.5 m, the half width, minus the margin.)
    outside = (0.0, 5.0)
    free = sslplan.TeamModel(border_margin=-0.2)
    plan = sslplan.TeamPlanner("blue", free).plan(world, {3: outside})[3]
    assert plan.trajectory.target[1] == pytest.approx(4.5 + 0.2, abs=0.02)
    plan = sslplan.TeamPlanner("blue").plan(world, {3: outside})[3]
    assert plan.trajectory.target[1] == pytest.approx(4.5 - 0.09, abs=0.02)
