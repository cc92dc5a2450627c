"""Type stubs of ``sslplan._native``, the Rust extension module (re-exported by ``sslplan``).

SI units throughout: m, s, rad (m/s, m/s^2, rad/s, rad/s^2); the field centre is the origin,
x runs along the field length towards the opponent goal. Every invalid input raises
``ValueError`` (``TypeError`` for a wrong type) with the message the CLI gives.
"""

import os
from typing import Any, Callable, Dict, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str
__build__: str
"""How the extension was compiled: ``"release"`` (what ``pip install`` builds) or ``"debug"``
(``scripts/test-python.sh``'s quick ``--profile dev`` build for the tests: unoptimized, with
debug assertions; ``python -m sslplan.bench`` warns that its figures are not the release's)."""

Vec2 = Tuple[float, float]
"""A point or vector ``(x, y)`` (m, m/s or m/s^2)."""
ArrayLike1 = Union[npt.ArrayLike, Sequence[float]]
"""A 1-D array of times (s); any numeric dtype, converted to float64."""
Array = npt.NDArray[np.float64]

class Trajectory2d:
    """Time-optimal 2D bang-bang trajectory (design paper, section 2.1) from ``s0`` (m) with
    velocity ``v0`` (m/s) to rest at ``s1`` (m), speed at most ``vmax`` (m/s), acceleration at
    most ``amax`` (m/s^2); both axes arrive together (the limits split by ``alpha``).

    Raises ``ValueError`` for NaN or infinite values, magnitudes beyond 1e6 and limits not in
    [1e-15, 1e15]."""

    def __init__(self, s0: Sequence[float], v0: Sequence[float], s1: Sequence[float], vmax: float, amax: float) -> None: ...
    @property
    def total_time(self) -> float:
        """Duration until rest at the target (s)."""
    @property
    def alpha(self) -> float:
        """Angle (rad, in [0, pi/2]) splitting the limits: x gets ``cos(alpha)``, y ``sin(alpha)``."""
    @property
    def target(self) -> Vec2:
        """The target position (m)."""
    def sample(self, t: float) -> Tuple[Vec2, Vec2, Vec2]:
        """``(pos, vel, acc)`` at time ``t`` (s) as ``(x, y)`` tuples (m, m/s, m/s^2); before 0 the
        start, after the end the target at rest. A non-finite ``t`` raises ``ValueError``."""
    def sample_many(self, ts: ArrayLike1) -> Tuple[Array, Array, Array]:
        """``(pos, vel, acc)`` at every time of the 1-D array ``ts`` (s): float64 arrays of shape
        ``(N, 2)`` (m, m/s, m/s^2), computed in Rust without a Python loop."""

class Trajectory1d:
    """Time-optimal 1D bang-bang trajectory from ``s0`` (m) with velocity ``v0`` (m/s) to rest
    at ``s1`` (m), ``|v| <= vmax`` (m/s), ``|a| <= amax`` (m/s^2)."""

    def __init__(self, s0: float, v0: float, s1: float, vmax: float, amax: float) -> None: ...
    @property
    def total_time(self) -> float:
        """Duration until rest at the target (s)."""
    def sample(self, t: float) -> Tuple[float, float, float]:
        """``(pos, vel, acc)`` at time ``t`` (s) (m, m/s, m/s^2)."""
    def sample_many(self, ts: ArrayLike1) -> Tuple[Array, Array, Array]:
        """``(pos, vel, acc)`` at every time of ``ts`` (s): float64 arrays of shape ``(N,)``."""

class TrajectoryOrientation:
    """Time-optimal trajectory of the orientation from ``s0`` (rad) with angular velocity ``v0``
    (rad/s) to rest at ``s1`` (rad) the short way round, limits ``vmax`` (rad/s) and ``amax``
    (rad/s^2). Angles it reports are wrapped to (-pi, pi]."""

    def __init__(self, s0: float, v0: float, s1: float, vmax: float, amax: float) -> None: ...
    @property
    def total_time(self) -> float:
        """Duration until rest at the target (s)."""
    def sample(self, t: float) -> Tuple[float, float, float]:
        """``(angle, angular velocity, angular acceleration)`` at ``t`` (s) (rad, rad/s, rad/s^2)."""
    def sample_many(self, ts: ArrayLike1) -> Tuple[Array, Array, Array]:
        """The same at every time of ``ts`` (s): float64 arrays of shape ``(N,)``."""

class PlannedTrajectory:
    """A planner's trajectory: a first trajectory towards an intermediate destination, from
    ``t_switch`` (s) on a second one to the destination (or a single trajectory)."""

    @property
    def total_time(self) -> float:
        """Duration until rest at the destination (s)."""
    @property
    def t_switch(self) -> float:
        """When the second trajectory takes over (s)."""
    @property
    def target(self) -> Vec2:
        """The destination (m)."""
    def sample(self, t: float) -> Tuple[Vec2, Vec2, Vec2]:
        """``(pos, vel, acc)`` at time ``t`` (s) as ``(x, y)`` tuples (m, m/s, m/s^2)."""
    def sample_many(self, ts: ArrayLike1) -> Tuple[Array, Array, Array]:
        """``(pos, vel, acc)`` at every time of ``ts`` (s): arrays of shape ``(N, 2)``."""

class BestTarget:
    """The best pass target (design paper, equation 8)."""

    @property
    def pos(self) -> Vec2:
        """Where the ball is to be received (m)."""
    @property
    def robot_id(self) -> int:
        """The receiving robot's id."""
    @property
    def strategy(self) -> str:
        """``"redirect_goal"`` or ``"pass"``."""
    @property
    def s_rgoal(self) -> float:
        """Its redirect goal score (equation 12), in [0, 1]."""
    @property
    def s_pass(self) -> float:
        """Its pass score (equation 13), in [0, 1]."""

class Rating:
    """Every score of every rated point, each in [0, 1]: on the grid arrays of shape
    ``(ny, nx)`` (cell ``[iy, ix]`` centred at ``(x[ix], y[iy])``), for given targets arrays of
    shape ``(N,)``."""

    @property
    def p_angle(self) -> Array:
        """Redirect angle probability (equation 9)."""
    @property
    def p_dist_goal(self) -> Array:
        """Distance probability over pass plus shot length (equation 10)."""
    @property
    def p_dist_pass(self) -> Array:
        """Distance probability over the pass length (equation 10)."""
    @property
    def p_pass(self) -> Array:
        """Probability that the pass is not intercepted."""
    @property
    def p_goal(self) -> Array:
        """Score chance of a shot from the point."""
    @property
    def s_rgoal(self) -> Array:
        """Redirect goal score (equation 12)."""
    @property
    def s_pass(self) -> Array:
        """Pass score (equation 13)."""
    @property
    def x(self) -> Optional[Array]:
        """Cell centre x coordinates (m, shape ``(nx,)``); ``None`` for given targets."""
    @property
    def y(self) -> Optional[Array]:
        """Cell centre y coordinates (m, shape ``(ny,)``); ``None`` for given targets."""
    @property
    def points(self) -> Array:
        """The rated points (m, shape ``(N, 2)``; grid cells row by row, ``iy * nx + ix``)."""
    @property
    def best(self) -> Optional[BestTarget]:
        """The best pass target among the receivers' candidates; ``None`` without a receiver."""

def rate(
    situation: Union[Dict[str, Any], str, "os.PathLike[str]"],
    targets: Optional[npt.ArrayLike] = None,
    grid: float = 0.05,
) -> Rating:
    """Rates pass targets (design paper, section 3), as ``sslplan rate`` does.

    ``situation`` is the dict of ``sslplan rate --situation`` (``field``, ``origin`` (m),
    ``ours`` (``{"id", "pos"}``), ``opponents`` (``{"pos", "vel"}``, m and m/s), ``params``;
    numpy arrays allowed) or the path of such a JSON file. ``targets`` is an ``(N, 2)`` array of
    points (m) to rate; without it every cell of a grid of ``grid`` metres (0.01 to 3) over the
    playing area is rated (240 x 180 cells on Division A by default). The GIL is released
    while rating."""

def evaluate(
    scenario: Union[str, "os.PathLike[str]", Dict[str, Any]] = "random",
    runs: Optional[int] = None,
    seed: int = 0,
    threads: Optional[int] = None,
    *,
    progress: Optional[Callable[[int, int], Any]] = None,
    noise_pos: float = 0.0,
    noise_vel: float = 0.0,
    delay: bool = False,
    sampling: str = "systematic",
    time_limit: Optional[float] = None,
    apply_safety: bool = True,
    no_safety: bool = False,
    priority_map: bool = False,
    opponent_acc: Optional[float] = None,
    opponent_horizon: Optional[float] = None,
    opponent_moving_horizon: Optional[float] = None,
    opponent_speed_margin: Optional[float] = None,
    own_margin: Optional[float] = None,
    border_margin: Optional[float] = None,
) -> Dict[str, Any]:
    """The paper's evaluation (section 2.7) on the built-in simulator, as ``sslplan evaluate``:
    returns the same summary as its ``--json`` (same keys, same numbers for the same seed, but
    the measured times).

    ``scenario``: ``"random"`` (the paper's 1000 crowded constellations), ``"wall"``,
    ``"rows"`` (16 vs 16), the path of a scenario JSON file, or a dict in the scenario-file
    format. ``runs``: default 1000 for ``random``, 1 otherwise; run ``r`` uses seed
    ``seed + r``. ``threads``: worker threads (default all cores). ``progress(done, total)`` is
    called after each run (from a worker thread, holding the GIL); an exception it raises is
    re-raised once the runs end. The keyword flags are the CLI's: measurement noise
    ``noise_pos`` (m) and ``noise_vel`` (m/s), ``delay`` (plans executed a tick late),
    ``sampling`` (``"systematic"`` or ``"random"``), ``time_limit`` (s), ``no_safety`` (or
    ``apply_safety=False``), ``priority_map``, the opponents' motion model ``opponent_acc``
    (m/s^2), ``opponent_horizon`` and ``opponent_moving_horizon`` (s),
    ``opponent_speed_margin`` (m per m/s), ``own_margin`` (m) and ``border_margin`` (m). The GIL is released while
    the runs go on."""

class Sim:
    """The built-in simulator (100 Hz) of one run of a scenario, stepped from Python: put your
    own decision making on top of the planner with ``set_destination``.

    ``scenario`` and the keyword flags are those of ``evaluate`` (``noise_pos``, ``delay``,
    ``no_safety``, ``own_margin``, ...); the run is the one ``evaluate(scenario, seed=seed)``
    simulates first, with the same numbers."""

    def __init__(self, scenario: Union[str, "os.PathLike[str]", Dict[str, Any]] = "random", seed: int = 0, **flags: Any) -> None: ...
    def step(self, ticks: int = 1) -> bool:
        """Advances ``ticks`` ticks of 10 ms (every team plans, the robots move), stopping early
        once the run is finished; returns whether it is. Releases the GIL meanwhile."""
    @property
    def time(self) -> float:
        """Simulated time (s)."""
    @property
    def finished(self) -> bool:
        """Whether every planner-controlled robot reached or the time limit passed."""
    @property
    def all_reached(self) -> bool:
        """Whether every planner-controlled robot is at its destination (within 0.05 m, below
        0.1 m/s)."""
    def world(self) -> Dict[str, Any]:
        """The world now: ``{"time": s, "robots": [{"team": "own" | "opponent", "id": int,
        "pos": (x, y), "vel": (vx, vy), "planned": bool}], "ball": {"pos": (x, y)} | None}``
        (m, m/s)."""
    def set_destination(self, id: int, dest: Sequence[float], team: str = "own") -> None:
        """Sends the planner-controlled robot ``id`` of ``team`` to ``dest`` (m, inside the field
        boundary) from the next tick on; it counts as not reached until it gets there."""
    @property
    def contacts(self) -> int:
        """Contacts so far (two robots overlapping, at least one planner-controlled)."""
    def events(self) -> Dict[str, int]:
        """Event counts so far: ``contacts``, ``bot_crashes`` (contacts faster than 1.5 m/s),
        ``defense_area_entries``, ``field_exits``."""

class World:
    """A world snapshot for the team planner (m, m/s, rad, s): ``field`` a division name
    (``"division_a"``, ``"division_b"``) or a dict of its dimensions (m), ``ball`` ``{"pos",
    "vel"}`` or ``None``, ``time`` (s), ``game`` ``"halt"``, ``"stop"`` or ``"play"``.

    Robots come in either or both of two forms (the list first, then blue, then yellow):

    - ``robots``: a list of ``{"team": "blue" | "yellow", "id": int, "pos": (x, y), "vel":
      (vx, vy), "orientation": rad, "angular_vel": rad/s}`` (velocities and angles optional,
      numpy arrays allowed);
    - ``blue``, ``yellow``: one array per team, one row per robot with the columns
      ``World.COLUMNS`` = ``id, x, y, vx, vy, orientation, angular_vel``, shape ``(N, 3)``
      to ``(N, 7)`` (the columns after ``y`` that are left out are 0), e.g.
      ``blue=np.array([[3, -1.0, 0.5, 0.5, 0.0, 0.3]])``.

    A wrong shape, a value that is not finite or an id that is not a whole number in
    ``[0, 2**32)`` raises ``ValueError`` naming the array, row and column."""

    COLUMNS: Tuple[str, str, str, str, str, str, str]
    """The columns of the robot arrays: ``("id", "x", "y", "vx", "vy", "orientation", "angular_vel")``."""

    def __init__(
        self,
        field: Union[str, Dict[str, float]] = "division_a",
        robots: Optional[Sequence[Dict[str, Any]]] = None,
        ball: Optional[Dict[str, Any]] = None,
        time: float = 0.0,
        game: str = "play",
        *,
        blue: Optional[npt.ArrayLike] = None,
        yellow: Optional[npt.ArrayLike] = None,
    ) -> None: ...
    def to_dict(self) -> Dict[str, Any]:
        """The snapshot as plain data: ``time``, ``field`` (dimensions, m), ``robots``, ``ball``, ``game``."""
    @property
    def time(self) -> float:
        """Snapshot time (s)."""
    @property
    def blue(self) -> Array:
        """The blue robots in snapshot order: float64 array of shape ``(N, 7)``, columns ``COLUMNS``."""
    @property
    def yellow(self) -> Array:
        """The yellow robots in snapshot order: float64 array of shape ``(N, 7)``, columns ``COLUMNS``."""

class TeamModel:
    """Every number that turns a snapshot into obstacles and limits: the Rust
    ``sslplan_planner::team::TeamModel``, field by field under the Rust names, the Rust
    default for every field not given. Nested structs are dicts, of which only the keys given
    change::

        TeamModel(border_margin=-0.1, limits={"vmax": 2.0}, planner={"collision_lookahead": 2.0})

    Top level: ``border_margin``, ``defense_area_margin``, ``own_planned_margin``,
    ``own_standing_margin``, ``ball_radius``, ``stop_ball_radius``,
    ``stop_destination_clearance``, ``rule_margin``, ``rule_destination_clearance`` (m),
    ``own_margin_per_speed`` (m per m/s), ``stop_speed`` (m/s), ``defense_areas``,
    ``stopped_free_movement``, ``priority_map``, ``priority_order``, ``check_slow_down`` (bool).

    ``opponent`` (the motion model of robots we do not plan for): ``radius`` (m), ``acc``
    (m/s^2), ``horizon``, ``moving_horizon`` (s), ``full_horizon_speed`` (m/s),
    ``speed_margin`` (m per m/s). ``ball``: ``acc_slide``, ``acc_roll`` (m/s^2), ``k_switch``.
    ``limits``: ``vmax`` (m/s), ``amax`` (m/s^2) of a request without its own;
    ``rot_limits``: ``vmax`` (rad/s), ``amax`` (rad/s^2).

    ``planner`` (every robot's planner, ``sslplan_planner::PlannerParams``):
    ``collision_lookahead``, ``collision_step``, ``switch_step``, ``hysteresis_step``,
    ``hysteresis_bonus``, ``previous_collision_grace``, ``committed_collision_time``,
    ``collision_penalty``, ``border_penalty``, ``slow_down_time``, ``slow_down_time_static``,
    ``emergency_brake_time``, ``moving_brake_margin`` (s), ``front_collision_factor``, ``slow_down_factor``,
    ``angle_step`` (rad), ``distance_offset``, ``distance_step``,
    ``reset_position_threshold``, ``destination_clearance``, ``moving_brake_clearance`` (m),
    ``reset_velocity_threshold``, ``emergency_brake_speed``, ``moving_brake_closing_speed`` (m/s), ``num_angles``,
    ``num_distances``, ``global_follow_angles``, ``max_trajectories_per_call``,
    ``max_grid_cells_per_call``,
    ``random_seed`` (int), ``sampling``
    (``"systematic"`` or ``"random"``), ``swept_collision_check``,
    ``direct_continuation_grace``, ``committed_moving_obstacles``, ``batched_stepping``
    (bool).

    Each field reads back as an attribute (``m.border_margin``; a nested struct as a fresh
    dict, ``m.planner["collision_lookahead"]``); ``repr`` is the Rust value. The model is
    checked by the Rust validation, with the CLI's messages: a value out of range raises
    ``ValueError("invalid team model: planner parameter NAME is out of range: VALUE")``, an
    unknown key ``ValueError`` naming it and the keys there are, a wrong type ``TypeError``."""

    def __init__(self, **fields: Any) -> None: ...
    def replace(self, **fields: Any) -> "TeamModel":
        """A copy with the fields given changed (nested dicts change only their keys), validated."""
    def to_dict(self) -> Dict[str, Any]:
        """Every field as plain data (nested structs as dicts): ``TeamModel(**m.to_dict()) == m``."""
    def __eq__(self, other: object) -> bool: ...
    border_margin: float
    defense_areas: bool
    defense_area_margin: float
    opponent: Dict[str, float]
    own_planned_margin: float
    own_standing_margin: float
    own_margin_per_speed: float
    ball: Dict[str, float]
    ball_radius: float
    stop_ball_radius: float
    stop_destination_clearance: float
    stop_speed: float
    rule_margin: float
    rule_destination_clearance: float
    stopped_free_movement: bool
    priority_map: bool
    priority_order: bool
    check_slow_down: bool
    limits: Dict[str, float]
    rot_limits: Dict[str, float]
    planner: Dict[str, Union[float, int, bool, str]]

class Plan:
    """One robot's plan. ``ok`` False means: stop this robot (``error`` says why: not seen,
    halted, planner error)."""

    @property
    def ok(self) -> bool:
        """Whether there is a plan."""
    @property
    def error(self) -> Optional[str]:
        """Why there is no plan."""
    @property
    def trajectory(self) -> Optional[PlannedTrajectory]:
        """The trajectory to drive."""
    @property
    def intermediate_destination(self) -> Optional[Vec2]:
        """The intermediate destination (m); ``None`` for the direct trajectory."""
    @property
    def safety(self) -> Optional[str]:
        """The safety verdict: ``"free"``, ``"reduce_speed"`` or ``"emergency_brake"``."""
    @property
    def time_to_collision(self) -> Optional[float]:
        """Time to the collision behind the verdict (s); ``None`` when free."""
    @property
    def penalty(self) -> Optional[float]:
        """Total penalty of the chosen trajectory (s-like score; lower is better)."""
    @property
    def counters(self) -> Optional[Dict[str, int]]:
        """``trajectories_generated``, ``candidates``, ``candidates_pruned``,
        ``collision_checks``, ``steps``, ``grid_cells_expanded``; ``work_cap_hit`` and
        ``grid_cap_hit`` (bools): the call reached ``max_trajectories_per_call`` or
        ``max_grid_cells_per_call`` of the model's planner parameters."""
    @property
    def clock_ms(self) -> float:
        """Wall clock of the robot's planning call (ms)."""

class TeamPlanner:
    """The team planner of ``team`` (``"blue"`` or ``"yellow"``) with ``model`` (default
    ``TeamModel()``): keeps each robot's planner state between calls."""

    def __init__(self, team: str, model: Optional[TeamModel] = None) -> None: ...
    @property
    def last_call_ms(self) -> float:
        """Wall clock of the Rust planning call inside the last ``plan`` (ms); the Python
        call's time minus this is the binding's overhead."""
    @property
    def last_call_cpu_ms(self) -> float:
        """CPU time of the calling thread inside the Rust planning call of the last ``plan``
        (ms; the robots are planned on worker threads): the Python call's thread CPU time
        minus this is the binding's overhead at any load. 0 without a thread CPU clock."""
    def plan(self, world: World, requests: Dict[int, Union[Sequence[float], Dict[str, Any]]]) -> Dict[int, Plan]:
        """Plans every requested robot against one snapshot: ``requests`` maps robot id to a
        destination ``(x, y)`` (m) or ``{"dest", "orientation" (rad), "vmax" (m/s), "amax"
        (m/s^2), "priority"}``. Releases the GIL while planning."""
