"""Plans a team's moves and the best pass on a Division A field and plots them.

    pip install ./crates/python matplotlib
    python examples/python/plot_team.py team.png

The team planner plans six blue robots from their start to their slot among four yellow
opponents (one call, every robot's trajectory; the dot on a path is its intermediate
destination); the background is the pass score s_pass from the ball at the centre, the star
the best pass target.
"""

import sys

import numpy as np

import sslplan

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    sys.exit("this example plots with matplotlib: pip install matplotlib")

starts = [(-5.0, -3.0), (-4.0, 0.0), (-5.0, 3.0), (-2.0, -2.0), (-2.0, 2.0), (0.0, 0.0)]
slots = [(1.0, -3.5), (3.0, 0.5), (1.0, 3.5), (4.0, -2.0), (4.5, 2.5), (2.0, -0.5)]
opponents = [(2.5, -1.5), (3.5, 1.5), (5.0, 0.0), (1.0, 1.0)]

situation = {
    "field": "division_a",
    "origin": [0.0, 0.0],
    "ours": [{"id": i, "pos": list(p)} for i, p in enumerate(slots)],
    "opponents": [{"pos": list(p)} for p in opponents],
}
rating = sslplan.rate(situation, grid=0.1)

fig, ax = plt.subplots(figsize=(9, 6.75))
extent = (rating.x[0], rating.x[-1], rating.y[0], rating.y[-1])
image = ax.imshow(rating.s_pass, origin="lower", extent=extent, cmap="viridis", vmin=0, vmax=1)
fig.colorbar(image, ax=ax, label="s_pass")
world = sslplan.World(
    robots=[{"team": "blue", "id": i, "pos": p} for i, p in enumerate(starts)]
    + [{"team": "yellow", "id": i, "pos": p} for i, p in enumerate(opponents)]
)
plans = sslplan.TeamPlanner("blue").plan(world, dict(enumerate(slots)))
for i, plan in plans.items():
    if not plan.ok:
        print(f"robot {i} stops: {plan.error}")
        continue
    traj = plan.trajectory
    pos, vel, _ = traj.sample_many(np.linspace(0.0, traj.total_time, 100))
    ax.plot(pos[:, 0], pos[:, 1], color="white")
    if plan.intermediate_destination is not None:
        ax.plot(*traj.sample(traj.t_switch)[0], ".", color="white", markersize=8)
    ax.plot(*slots[i], "o", color="gold", markersize=8)
    ax.annotate(f"{i}: {traj.total_time:.2f} s", slots[i], color="white", xytext=(6, 6), textcoords="offset points")
ax.plot(*np.array(opponents).T, "o", color="red", markersize=8, label="opponents")
if rating.best is not None:
    ax.plot(*rating.best.pos, "*", color="magenta", markersize=18, label=f"best pass to {rating.best.robot_id}")
ax.set(xlabel="x (m)", ylabel="y (m)", title="sslplan: moves to slots and the pass score")
ax.legend(loc="lower left")
out = sys.argv[1] if len(sys.argv) > 1 else "team.png"
fig.savefig(out, dpi=100)
print(f"wrote {out}")
