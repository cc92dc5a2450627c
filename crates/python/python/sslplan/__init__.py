"""sslplan: time-optimal trajectories, team path planning, pass rating and the simulator of
the RoboCup Small Size League planner, from Python (the Rust crates underneath, via pyo3).

SI units throughout: metres, seconds, radians; the field centre is the origin, x runs along
the field length towards the opponent goal. See the type stubs (``_native.pyi``) for every
name with its units.
"""

from ._native import (
    BestTarget,
    Plan,
    PlannedTrajectory,
    Rating,
    Sim,
    TeamModel,
    TeamPlanner,
    Trajectory1d,
    Trajectory2d,
    TrajectoryOrientation,
    World,
    __build__,
    __version__,
    evaluate,
    rate,
)

__all__ = [
    "BestTarget",
    "Plan",
    "PlannedTrajectory",
    "Rating",
    "Sim",
    "TeamModel",
    "TeamPlanner",
    "Trajectory1d",
    "Trajectory2d",
    "TrajectoryOrientation",
    "World",
    "__build__",
    "__version__",
    "evaluate",
    "rate",
]
