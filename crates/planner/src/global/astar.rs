//! A* search on the clearance grid (Hart, Nilsson and Raphael, "A Formal Basis for the
//! Heuristic Determination of Minimum Cost Paths", IEEE Trans. SSC 4(2), 1968), 8-connected,
//! with the octile distance as the admissible heuristic. A step costs its length times
//! `1 + CLEARANCE_WEIGHT * (cap - clearance) / cap` (ours), so the path keeps away from
//! obstacles where there is room and still takes a narrow channel when that is the way.
//! When the goal cannot be reached, the expanded cell nearest to it is the end instead.

use super::grid::{Grid, BLOCKED_CLEARANCE, CLEARANCE_CAP};
use glam::DVec2;
use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// Weight of the clearance term of a step's cost.
const CLEARANCE_WEIGHT: f32 = 2.0;
/// Around the start and the goal, cells that are not inside an obstacle are passable even
/// when blocked (m): a robot standing close to an obstacle, a destination at its edge.
const ENDPOINT_RADIUS: f64 = 0.25;

/// The search's buffers, reused call after call.
#[derive(Debug, Clone, Default)]
pub(crate) struct AStar {
    /// Cost from the start per cell; valid where `stamp` is the current one.
    g: Vec<f32>,
    parent: Vec<u32>,
    stamp: Vec<u32>,
    closed: Vec<u32>,
    current: u32,
    heap: BinaryHeap<Reverse<(u32, u32)>>,
}

/// What a search found: the end cell (the goal, or the reachable cell nearest to it).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Found {
    pub(crate) end: usize,
    pub(crate) reached_goal: bool,
}

/// Octile distance between two cells (in cells).
fn octile(grid: &Grid, a: usize, b: usize) -> f32 {
    let dx = (a % grid.nx).abs_diff(b % grid.nx) as f32;
    let dy = (a / grid.nx).abs_diff(b / grid.nx) as f32;
    let (lo, hi) = if dx < dy { (dx, dy) } else { (dy, dx) };
    hi + (std::f32::consts::SQRT_2 - 1.0) * lo
}

/// Most heap entries one search can push on `n` cells: every cell is closed at most once
/// and then relaxes at most its 8 neighbours, plus the start (lazy deletion keeps stale
/// entries, so this, not `n`, bounds the heap).
fn heap_bound(n: usize) -> usize {
    8 * n + 1
}

/// Orders non-negative floats by their bits.
fn key(f: f32) -> u32 {
    f.max(0.0).to_bits()
}

impl AStar {
    /// Room for `n` cells.
    pub(crate) fn reserve(&mut self, n: usize) {
        self.g.reserve(n.saturating_sub(self.g.len()));
        for v in [&mut self.parent, &mut self.stamp, &mut self.closed] {
            v.reserve(n.saturating_sub(v.len()));
        }
        self.heap
            .reserve(heap_bound(n).saturating_sub(self.heap.len()));
    }

    fn prepare(&mut self, n: usize) {
        if self.g.len() != n {
            self.g.clear();
            self.g.resize(n, 0.0);
            self.parent.clear();
            self.parent.resize(n, 0);
            self.stamp.clear();
            self.stamp.resize(n, 0);
            self.closed.clear();
            self.closed.resize(n, 0);
            self.current = 0;
            let want = heap_bound(n);
            if self.heap.capacity() < want {
                self.heap.reserve(want - self.heap.len());
            }
        }
        self.heap.clear();
        self.current = self.current.wrapping_add(1);
        if self.current == 0 {
            self.stamp.iter_mut().for_each(|s| *s = 0);
            self.closed.iter_mut().for_each(|s| *s = 0);
            self.current = 1;
        }
    }

    /// The parent of cell `i` on the search tree (itself for the start).
    pub(crate) fn parent(&self, i: usize) -> usize {
        self.parent[i] as usize
    }

    /// Searches from `start` to `goal` (m).
    pub(crate) fn search(&mut self, grid: &Grid, start: DVec2, goal: DVec2) -> Found {
        let n = grid.nx * grid.ny;
        self.prepare(n);
        let (s, t) = (grid.cell_of(start), grid.cell_of(goal));
        let passable = |i: usize| {
            let c = grid.clearance[i];
            c >= BLOCKED_CLEARANCE
                || (c > 0.0
                    && (grid.center(i).distance(start) <= ENDPOINT_RADIUS
                        || grid.center(i).distance(goal) <= ENDPOINT_RADIUS))
        };
        let cur = self.current;
        self.g[s] = 0.0;
        self.parent[s] = s as u32;
        self.stamp[s] = cur;
        self.heap.push(Reverse((key(octile(grid, s, t)), s as u32)));
        let mut best = (octile(grid, s, t), s);
        while let Some(Reverse((_, i))) = self.heap.pop() {
            let i = i as usize;
            if self.closed[i] == cur {
                continue;
            }
            self.closed[i] = cur;
            if i == t {
                return Found {
                    end: t,
                    reached_goal: true,
                };
            }
            let h = octile(grid, i, t);
            if h < best.0 {
                best = (h, i);
            }
            self.expand(grid, i, t, &passable);
        }
        Found {
            end: best.1,
            reached_goal: false,
        }
    }

    /// Relaxes the 8 neighbours of `i`.
    fn expand(&mut self, grid: &Grid, i: usize, t: usize, passable: &dyn Fn(usize) -> bool) {
        let cur = self.current;
        let (ix, iy) = ((i % grid.nx) as isize, (i / grid.nx) as isize);
        for (dx, dy) in [
            (1, 0),
            (-1, 0),
            (0, 1),
            (0, -1),
            (1, 1),
            (1, -1),
            (-1, 1),
            (-1, -1),
        ] {
            let (jx, jy) = (ix + dx, iy + dy);
            if jx < 0 || jy < 0 || jx >= grid.nx as isize || jy >= grid.ny as isize {
                continue;
            }
            let j = jy as usize * grid.nx + jx as usize;
            if self.closed[j] == cur || !passable(j) {
                continue;
            }
            let diagonal = dx != 0 && dy != 0;
            // No corner cutting: a diagonal step needs both side cells passable.
            if diagonal
                && (!passable(iy as usize * grid.nx + jx as usize)
                    || !passable(jy as usize * grid.nx + ix as usize))
            {
                continue;
            }
            let len = if diagonal {
                std::f32::consts::SQRT_2
            } else {
                1.0
            };
            let c = grid.clearance[i].min(grid.clearance[j]).max(0.0);
            let cost = len * (1.0 + CLEARANCE_WEIGHT * (CLEARANCE_CAP - c) / CLEARANCE_CAP);
            let g = self.g[i] + cost;
            if self.stamp[j] != cur || g < self.g[j] {
                self.stamp[j] = cur;
                self.g[j] = g;
                self.parent[j] = i as u32;
                self.heap
                    .push(Reverse((key(g + octile(grid, j, t)), j as u32)));
            }
        }
    }
}
