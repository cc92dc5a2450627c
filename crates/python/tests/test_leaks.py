"""No reference cycle or leak over 10,000 calls: Python allocations (tracemalloc) and the
process's resident memory (Rust allocations) stay flat."""

import gc
import tracemalloc

import numpy as np
import pytest

import sslplan

SIT = {"field": "division_a", "origin": [0, 0], "ours": [{"id": 1, "pos": [3, 1]}],
       "opponents": [{"pos": [1, 0.5]}]}


BLUE = np.array([[0, 1.0, 2.0, 0.5, 0.0, 0.1], [4, -1.0, 0.0, 0.0, 0.0, 0.0]])


def rss_bytes():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * 4096


def calls():
    ts = np.linspace(0, 2, 1000)
    t = sslplan.Trajectory2d((0, 0), (1, 0), (2, 1), 3, 3)
    t.sample_many(ts)
    t.sample(0.3)
    sslplan.Trajectory1d(0, 0, 1, 1, 1).sample_many(ts)
    sslplan.rate(SIT, targets=[[2.0, 1.0], [3.0, -1.0]])
    sslplan.World(blue=BLUE).blue
    sslplan.TeamModel(limits={"vmax": 2.0}, planner={"num_angles": 9}).to_dict()
    for bad in (lambda: sslplan.Trajectory2d((0, float("nan")), (0, 0), (1, 1), 1, 1),
                lambda: sslplan.rate({"oops": 1}),
                lambda: sslplan.World(blue=np.zeros((2, 9))),
                lambda: sslplan.TeamModel(planner={"nope": 1})):
        try:
            bad()
        except ValueError:
            pass


def test_no_leak_over_10000_calls():
    for _ in range(200):
        calls()
    gc.collect()
    tracemalloc.start()
    before_py = tracemalloc.take_snapshot()
    before_rss = rss_bytes()
    for _ in range(10_000):
        calls()
    gc.collect()
    after_py = tracemalloc.take_snapshot()
    after_rss = rss_bytes()
    tracemalloc.stop()
    grown = sum(s.size_diff for s in after_py.compare_to(before_py, "filename"))
    # each round allocates ~80 kB of arrays: a leak would grow by ~800 MB
    assert grown < 256 * 1024, f"Python allocations grew by {grown} bytes"
    assert after_rss - before_rss < 32 * 1024 * 1024, f"RSS grew by {after_rss - before_rss} bytes"
    assert gc.collect() == 0
