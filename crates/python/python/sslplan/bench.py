"""Benchmarks of the Python package, ``python -m sslplan.bench [--cli PATH] [options]``.

Prints medians (wall clock and this thread's CPU time, which leaves out the time other
processes took the core on a busy machine) of: ``Trajectory2d`` construction, ``sample_many``
on 1,000,000 times, ``TeamPlanner.plan`` for 11 robots, ``rate`` on the full 240 x 180 grid,
and ``evaluate("random", runs=N)``; with ``--cli`` also the CLI's figures for the last two,
run as processes. ``evaluate`` and the CLI's ``evaluate`` run back to back, ``K`` times each,
in alternating order (so that a change of the machine's load hits both alike); their CPU
time is that of every thread of the process (the worker threads do the work)."""

import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from typing import Callable, List, Optional, Tuple

import numpy as np

import sslplan

SITUATION = {
    "field": "division_a",
    "origin": [0.0, 0.0],
    "ours": [{"id": 1, "pos": [3.0, 2.0]}, {"id": 2, "pos": [-2.0, -3.0]}, {"id": 3, "pos": [4.5, -1.5]}],
    "opponents": [{"pos": [2.0, 1.0]}, {"pos": [4.0, -0.5]}, {"pos": [5.0, 1.0]}, {"pos": [-1.0, 2.0]}],
}


def timed(f: Callable[[], object], reps: int) -> Tuple[float, float]:
    """Medians of ``reps`` calls: (wall s, thread CPU s)."""
    walls: List[float] = []
    cpus: List[float] = []
    for _ in range(reps):
        w, c = time.perf_counter(), time.thread_time()
        f()
        cpus.append(time.thread_time() - c)
        walls.append(time.perf_counter() - w)
    return statistics.median(walls), statistics.median(cpus)


def per_call(f: Callable[[], object], n: int, reps: int) -> Tuple[float, float]:
    """Medians over ``reps`` batches of ``n`` calls, per call: (wall s, thread CPU s)."""

    def batch() -> None:
        for _ in range(n):
            f()

    w, c = timed(batch, reps)
    return w / n, c / n


def process(args: List[str], reps: int) -> float:
    """Median wall clock of running a process (s)."""
    walls = []
    for _ in range(reps):
        w = time.perf_counter()
        subprocess.run(args, check=True, capture_output=True)
        walls.append(time.perf_counter() - w)
    return statistics.median(walls)


def child_cpu() -> float:
    """CPU time (user + system, s) of the ended child processes so far."""
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def evaluate_vs_cli(cli: Optional[str], runs: int, threads: Optional[int], reps: int) -> dict:
    """``evaluate("random", runs)`` from Python and, with ``cli``, ``sslplan evaluate`` of the
    same runs, ``reps`` times each back to back in alternating order: medians of wall clock
    and process CPU time (s), and Python's excess over the CLI (%)."""
    ev = None
    if cli:
        ev = [cli, "evaluate", "--scenario", "random", "--runs", str(runs), "--quiet"]
        if threads:
            ev += ["--threads", str(threads)]
    py_wall: List[float] = []
    py_cpu: List[float] = []
    cli_wall: List[float] = []
    cli_cpu: List[float] = []

    def python() -> None:
        w, c = time.perf_counter(), time.process_time()
        sslplan.evaluate("random", runs=runs, threads=threads)
        py_cpu.append(time.process_time() - c)
        py_wall.append(time.perf_counter() - w)

    def process() -> None:
        w, c = time.perf_counter(), child_cpu()
        subprocess.run(ev, check=True, capture_output=True)
        cli_cpu.append(child_cpu() - c)
        cli_wall.append(time.perf_counter() - w)

    for rep in range(reps):
        order = [python, process] if ev is not None else [python]
        for f in order if rep % 2 == 0 else order[::-1]:
            f()
    out = {"runs": runs, "reps": reps, "wall": statistics.median(py_wall), "cpu": statistics.median(py_cpu)}
    if ev is not None:
        out["cli_wall"] = statistics.median(cli_wall)
        out["cli_cpu"] = statistics.median(cli_cpu)
        out["wall_excess_pct"] = (out["wall"] / out["cli_wall"] - 1) * 100
        out["cpu_excess_pct"] = (out["cpu"] / out["cli_cpu"] - 1) * 100
    return out


def team_overhead() -> dict:
    """TeamPlanner.plan for 11 robots on the rows world (the first 11 of our 16 robots,
    each sent to its mirror image): Python call, Rust call, and the difference (us, wall
    clock); ``overhead_cpu`` is the difference of the calling thread's CPU time (the robots
    are planned on worker threads), which the machine's load does not inflate."""
    robots = sslplan.Sim("rows").world()["robots"]
    team = {"own": "blue", "opponent": "yellow"}
    world = sslplan.World(
        robots=[{"team": team[r["team"]], "id": r["id"], "pos": r["pos"], "vel": r["vel"]} for r in robots]
    )
    ours = [r for r in robots if r["team"] == "own"][:11]
    requests = {r["id"]: (-r["pos"][0], r["pos"][1]) for r in ours}
    planner = sslplan.TeamPlanner("blue")
    total, inner, over_cpu = [], [], []
    for _ in range(200):
        w, c = time.perf_counter(), time.thread_time()
        planner.plan(world, requests)
        cpu = time.thread_time() - c
        total.append((time.perf_counter() - w) * 1e6)
        inner.append(planner.last_call_ms * 1e3)
        over_cpu.append((cpu - planner.last_call_cpu_ms * 1e-3) * 1e6)
    over = [t - i for t, i in zip(total, inner)]
    return {
        "python": statistics.median(total),
        "rust": statistics.median(inner),
        "overhead": statistics.median(over),
        "overhead_cpu": statistics.median(over_cpu),
    }


def small_figures(out: dict, cli: Optional[str]) -> None:
    """Every figure but evaluate's, into ``out``."""

    def ctor() -> object:
        return sslplan.Trajectory2d((0.5, -1.0), (1.0, 0.5), (3.0, 2.0), 3.0, 3.0)

    w, c = per_call(ctor, 20_000, 15)
    out["trajectory2d_new_us"] = {"wall": w * 1e6, "cpu": c * 1e6}
    traj = ctor()
    ts = np.linspace(0.0, traj.total_time, 1_000_000)
    w, c = timed(lambda: traj.sample_many(ts), 15)
    out["sample_many_1e6_ms"] = {"wall": w * 1e3, "cpu": c * 1e3}
    out["team_plan_11_robots_us"] = team_overhead()
    w, _ = timed(lambda: sslplan.rate(SITUATION), 9)
    out["rate_grid_240x180_ms"] = {"wall": w * 1e3}
    if cli:
        with tempfile.TemporaryDirectory() as d:
            sit = os.path.join(d, "situation.json")
            with open(sit, "w") as f:
                json.dump(SITUATION, f)
            out["rate_grid_240x180_ms"]["cli_process"] = process([cli, "rate", "--situation", sit], 9) * 1e3


def main(argv: List[str]) -> int:
    p = argparse.ArgumentParser(prog="python -m sslplan.bench", description=__doc__.splitlines()[0])
    p.add_argument("--cli", help="path of the sslplan CLI to compare rate and evaluate with")
    p.add_argument("--runs", type=int, default=1000, help="runs of evaluate random (default 1000)")
    p.add_argument("--threads", type=int, default=None, help="threads of evaluate (default all)")
    p.add_argument("--reps", type=int, default=3, help="repetitions of evaluate and the CLI's (default 3)")
    which = p.add_mutually_exclusive_group()
    which.add_argument("--evaluate-only", action="store_true", help="only evaluate and the CLI's")
    which.add_argument("--no-evaluate", action="store_true", help="every figure but evaluate's")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    a = p.parse_args(argv)
    out = {"build": {"extension": sslplan.__build__}}
    if sslplan.__build__ != "release":
        print(
            f"warning: sslplan's extension is a {sslplan.__build__} build (unoptimized, debug "
            "assertions: scripts/test-python.sh's --profile dev); these figures are not those "
            "of the release wheel that `pip install ./crates/python` builds",
            file=sys.stderr,
        )
    if not a.evaluate_only:
        small_figures(out, a.cli)
    if not a.no_evaluate:
        out["evaluate_random_s"] = evaluate_vs_cli(a.cli, a.runs, a.threads, a.reps)
    if a.json:
        print(json.dumps(out))
    else:
        for name, figures in out.items():
            shown = (f"{k} {v:.4g}" if isinstance(v, (int, float)) else f"{k} {v}" for k, v in figures.items())
            print(f"{name:<24} " + ", ".join(shown))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
