"""Plans a team's moves and the best pass on a Division A field, prints them and plots them.

    pip install ./crates/python            # and, for the picture: pip install matplotlib
    python examples/python/plot_team.py team.png

The team planner plans six blue robots (ours) from their start to their slot among four
yellow opponents, in one call for every robot (the dot on a path is its intermediate
destination). The background is the pass score s_pass of each point for a pass from the
ball at the centre; the star is the best pass target. Without matplotlib the script prints
the plans and the best pass and skips the picture.
"""

import sys

import numpy as np

import sslplan

# One row per robot: id, x, y (m); World.COLUMNS names every column an array may have.
starts = np.array([[0, -5.0, -3.0], [1, -4.0, 0.0], [2, -5.0, 3.0], [3, -2.0, -2.0], [4, -2.0, 2.0], [5, 0.0, 0.0]])
slots = {0: (1.0, -3.5), 1: (3.0, 0.5), 2: (1.0, 3.5), 3: (4.0, -2.0), 4: (4.5, 2.5), 5: (2.0, -0.5)}
opponents = np.array([[0, 2.5, -1.5], [1, 3.5, 1.5], [2, 5.0, 0.0], [3, 1.0, 1.0]])

world = sslplan.World(blue=starts, yellow=opponents)
plans = sslplan.TeamPlanner("blue", sslplan.TeamModel()).plan(world, slots)
for i, plan in sorted(plans.items()):
    if plan.ok:
        via = "directly" if plan.intermediate_destination is None else "via ({:.2f}, {:.2f})".format(*plan.intermediate_destination)
        print(f"robot {i}: {plan.trajectory.total_time:.2f} s to {slots[i]} {via}, safety {plan.safety}")
    else:
        print(f"robot {i} stops: {plan.error}")

situation = {
    "field": "division_a",
    "origin": [0.0, 0.0],
    "ours": [{"id": i, "pos": list(p)} for i, p in slots.items()],
    "opponents": [{"pos": list(p)} for p in opponents[:, 1:3]],
}
rating = sslplan.rate(situation, grid=0.1)
best = rating.best
if best is not None:
    print(f"best pass: to robot {best.robot_id} at ({best.pos[0]:.2f}, {best.pos[1]:.2f}), {best.strategy}")

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    print("no picture: matplotlib is not installed (pip install matplotlib)")
    sys.exit(0)

fig, ax = plt.subplots(figsize=(9, 7.2))
extent = (rating.x[0], rating.x[-1], rating.y[0], rating.y[-1])
image = ax.imshow(rating.s_pass, origin="lower", extent=extent, cmap="gray", vmin=0, vmax=1)
fig.colorbar(image, ax=ax, label="pass score s_pass")
for i, plan in plans.items():
    if not plan.ok:
        continue
    traj = plan.trajectory
    pos, _, _ = traj.sample_many(np.linspace(0.0, traj.total_time, 100))
    ax.plot(pos[:, 0], pos[:, 1], color="tab:blue", linewidth=2)
    if plan.intermediate_destination is not None:
        ax.plot(*traj.sample(traj.t_switch)[0], ".", color="tab:blue", markersize=9)
    ax.annotate(f"{i}: {traj.total_time:.2f} s", slots[i], color="cyan", xytext=(6, 6), textcoords="offset points")
ax.plot(*starts[:, 1:3].T, "o", color="tab:blue", markersize=9, label="ours (blue): start and path")
ax.plot(*np.array(list(slots.values())).T, "o", color="cyan", markersize=7, label="destinations (cyan)")
ax.plot(*opponents[:, 1:3].T, "o", color="gold", markersize=9, label="opponents (yellow)")
if best is not None:
    ax.plot(*best.pos, "*", color="magenta", markersize=18, label=f"best pass target (to {best.robot_id})")
ax.set(xlabel="x (m)", ylabel="y (m)")
ax.legend(loc="lower left", fontsize=8)
fig.text(0.5, 0.01, "sslplan: six robots planned to their slots, and the pass score from the centre", ha="center")
out = sys.argv[1] if len(sys.argv) > 1 else "team.png"
fig.savefig(out, dpi=100)
print(f"wrote {out}")
