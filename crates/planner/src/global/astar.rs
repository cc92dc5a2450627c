//! A* search on the clearance grid (Hart, Nilsson and Raphael, "A Formal Basis for the
//! Heuristic Determination of Minimum Cost Paths", IEEE Trans. SSC 4(2), 1968), 8-connected,
//! with the octile distance as the admissible heuristic. A step costs its length times
//! `1 + CLEARANCE_WEIGHT * (cap - clearance) / cap` (ours), so the path keeps away from
//! obstacles where there is room and still takes a narrow channel when that is the way.
//! When the goal cannot be reached, the expanded cell nearest to it is the end instead.
//!
//! A search depends only on the grid, the start and goal cells and which cells near the
//! start and the goal the endpoint rule opens; when all of them are those of the last
//! search, its result and search tree are reused as they are (ours).
//!
//! Without a way the search closes the whole component of the start: its end is the cell of
//! the component nearest to the goal (ties to the lower index), the same from any start in
//! it. The path there is then the search from the start to that cell. While the grid, the
//! goal cell and the opened cells are the same and a new start lies in the component
//! remembered, only that second search runs (ours): the result is the fresh one exactly.
//!
//! A call closes at most its budget of cells (`PlannerParams::max_grid_cells_per_call`,
//! over all its searches). A search that runs out is kept as it stands, its tree, open
//! list and phase, and the next call continues it from there while the grid and the goal
//! cell are the same and the start has moved less than [`RESUME_RADIUS`] (ours): the result
//! is then that of the search from where it began, so a search of any size is spread over
//! calls instead of making one call long. Searches within the budget are not changed.

use super::grid::{Grid, BLOCKED_CLEARANCE, CLEARANCE_CAP};
use glam::DVec2;
use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// Weight of the clearance term of a step's cost.
const CLEARANCE_WEIGHT: f32 = 2.0;
/// Around the start and the goal, cells that are not inside an obstacle are passable even
/// when blocked (m): a robot standing close to an obstacle, a destination at its edge.
const ENDPOINT_RADIUS: f64 = 0.25;
/// A search that ran out of budget is continued on the next call while its start is
/// within this distance of the start it began from (m): at 3 m/s a robot moves 0.03 m per
/// call, so a search needs ten calls to be dropped.
pub(crate) const RESUME_RADIUS: f64 = 0.3;

/// A search under way, spread over calls ([`AStar::search`]).
#[derive(Debug, Clone, Copy)]
struct Job {
    /// The grid generation, the root (start) cell and the goal cell.
    generation: u64,
    s: usize,
    t: usize,
    /// The start and goal the search began for (m): they decide the endpoint rule.
    start: DVec2,
    goal: DVec2,
    /// Whether the start cell is passable (for the component).
    passable_start: bool,
    /// Where it stands.
    phase: Phase,
    /// The closed cell nearest to the target so far (octile distance, index).
    best: (f32, usize),
}

/// The phase of a [`Job`].
#[derive(Debug, Clone, Copy)]
enum Phase {
    /// The search to the goal cell.
    Main,
    /// No way: the search to the end found (the component's cell nearest to the goal).
    ToEnd(Found),
}

/// The search's buffers, reused call after call.
#[derive(Debug, Clone, Default)]
pub(crate) struct AStar {
    /// Cost from the start per cell; valid where `stamp` is the current one.
    g: Vec<f32>,
    parent: Vec<u32>,
    stamp: Vec<u32>,
    closed: Vec<u32>,
    current: u32,
    heap: BinaryHeap<Reverse<u64>>,
    /// The last search's grid generation, start and goal cells, and its result.
    memo: Option<(u64, usize, usize, Found)>,
    /// The cells the endpoint rule opened for the last search, and for this one.
    memo_open: Vec<u32>,
    open: Vec<u32>,
    /// This search's opened cells sorted (a set), and those of the remembered component.
    open_set: Vec<u32>,
    component_open: Vec<u32>,
    /// The remembered component without a way: its grid generation, goal cell, end cell
    /// and stamp in `component` (0: none).
    pub(crate) component_memo: Option<(u64, usize, usize)>,
    component_stamp: u32,
    /// Searches that reused the remembered component (for tests).
    pub(crate) component_reuses: u64,
    /// Per cell, the stamp of the exhausted search that closed it.
    component: Vec<u32>,
    /// The search under way when the last call ran out of budget.
    job: Option<Job>,
    /// The endpoint rule's cells of the search under way (as `open`).
    job_open: Vec<u32>,
}

/// Most cells the endpoint rule can open around one point (a disc of
/// [`ENDPOINT_RADIUS`] on cells of at least the grid's smallest side).
fn open_bound() -> usize {
    let side = (2.0 * ENDPOINT_RADIUS / super::grid::CELL).ceil() as usize + 2;
    side * side
}

/// What a search found: the end cell (the goal, or the reachable cell nearest to it).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Found {
    pub(crate) end: usize,
    pub(crate) reached_goal: bool,
}

/// Whether cell `i` may be entered on a search from `start` to `goal` (m): free, or
/// blocked but not inside an obstacle near either end (the endpoint rule).
fn passable(grid: &Grid, start: DVec2, goal: DVec2, i: usize) -> bool {
    let c = grid.clearance[i];
    c >= BLOCKED_CLEARANCE
        || (c > 0.0
            && (grid.center(i).distance(start) <= ENDPOINT_RADIUS
                || grid.center(i).distance(goal) <= ENDPOINT_RADIUS))
}

/// Octile distance between two cells (in cells).
fn octile(grid: &Grid, a: usize, b: usize) -> f32 {
    octile_of(
        (a % grid.nx).abs_diff(b % grid.nx),
        (a / grid.nx).abs_diff(b / grid.nx),
    )
}

/// Octile distance of a cell offset (in cells).
#[inline]
fn octile_of(dx: usize, dy: usize) -> f32 {
    let (dx, dy) = (dx as f32, dy as f32);
    let (lo, hi) = if dx < dy { (dx, dy) } else { (dy, dx) };
    hi + (std::f32::consts::SQRT_2 - 1.0) * lo
}

/// A heap entry: the key in the high half, the cell in the low half, so that entries
/// order by key, then by cell (one comparison).
#[inline]
fn entry(key: u32, cell: usize) -> Reverse<u64> {
    Reverse(((key as u64) << 32) | cell as u64)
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
        for v in [
            &mut self.parent,
            &mut self.stamp,
            &mut self.closed,
            &mut self.component,
        ] {
            v.reserve(n.saturating_sub(v.len()));
        }
        self.heap
            .reserve(heap_bound(n).saturating_sub(self.heap.len()));
        for v in [
            &mut self.open,
            &mut self.memo_open,
            &mut self.open_set,
            &mut self.component_open,
            &mut self.job_open,
        ] {
            v.reserve((2 * open_bound()).saturating_sub(v.len()));
        }
    }

    /// Writes into `open` the cells near `start` and `goal` (m) that are blocked but not
    /// inside an obstacle, which the endpoint rule opens, in index order per point.
    fn collect_open(&mut self, grid: &Grid, start: DVec2, goal: DVec2) {
        self.open.clear();
        for p in [start, goal] {
            let lo = grid.cell_of(p - DVec2::splat(ENDPOINT_RADIUS));
            let hi = grid.cell_of(p + DVec2::splat(ENDPOINT_RADIUS));
            for iy in lo / grid.nx..=hi / grid.nx {
                for ix in lo % grid.nx..=hi % grid.nx {
                    let i = iy * grid.nx + ix;
                    let c = grid.clearance[i];
                    if c > 0.0
                        && c < BLOCKED_CLEARANCE
                        && grid.center(i).distance(p) <= ENDPOINT_RADIUS
                    {
                        self.open.push(i as u32);
                    }
                }
            }
        }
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
            self.component.clear();
            self.component.resize(n, 0);
            self.component_memo = None;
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
            self.component.iter_mut().for_each(|s| *s = 0);
            self.component_memo = None;
            self.current = 1;
        }
    }

    /// The parent of cell `i` on the search tree (itself for the start).
    pub(crate) fn parent(&self, i: usize) -> usize {
        self.parent[i] as usize
    }

    /// Searches from `start` to `goal` (m), closing at most `budget` cells (what it
    /// closes is taken off). `None`: the budget ran out, the search is kept and the next
    /// call continues it ([`RESUME_RADIUS`]). The tree of a result leads from its end
    /// back to the cell the search began from ([`AStar::parent`]; the root is its own
    /// parent), which is the start's cell unless the search was continued.
    pub(crate) fn search(
        &mut self,
        grid: &Grid,
        start: DVec2,
        goal: DVec2,
        budget: &mut u32,
    ) -> Option<Found> {
        let (s, t) = (grid.cell_of(start), grid.cell_of(goal));
        self.collect_open(grid, start, goal);
        if let Some((generation, ms, mt, found)) = self.memo {
            if (generation, ms, mt) == (grid.generation, s, t) && self.open == self.memo_open {
                return Some(found);
            }
        }
        if let Some(job) = self.job {
            if (job.generation, job.t) == (grid.generation, t)
                && job.start.distance(start) <= RESUME_RADIUS
                && job.goal.distance(goal) <= RESUME_RADIUS
            {
                return self.run(grid, budget);
            }
        }
        // A new search overwrites the tree the memo refers to.
        self.memo = None;
        self.open_set.clear();
        self.open_set.extend_from_slice(&self.open);
        self.open_set.sort_unstable();
        self.open_set.dedup();
        self.job_open.clone_from(&self.open);
        let passable_start = passable(grid, start, goal, s);
        let mut job = Job {
            generation: grid.generation,
            s,
            t,
            start,
            goal,
            passable_start,
            phase: Phase::Main,
            best: (f32::INFINITY, s),
        };
        let target = match self.component_memo {
            Some((generation, mt, end))
                if (generation, mt) == (grid.generation, t)
                    && passable_start
                    && self.component.get(s) == Some(&self.component_stamp)
                    && self.open_set == self.component_open =>
            {
                // Same component as the last exhausted search: the same end.
                self.component_reuses += 1;
                job.phase = Phase::ToEnd(Found {
                    end,
                    reached_goal: false,
                });
                end
            }
            _ => t,
        };
        self.job = Some(job);
        self.begin(grid, target);
        self.run(grid, budget)
    }

    /// Starts the search of the kept job towards cell `target`.
    fn begin(&mut self, grid: &Grid, target: usize) {
        let Some(job) = self.job.as_mut() else {
            return;
        };
        let s = job.s;
        job.best = (octile(grid, s, target), s);
        let n = grid.nx * grid.ny;
        self.prepare(n);
        let cur = self.current;
        self.g[s] = 0.0;
        self.parent[s] = s as u32;
        self.stamp[s] = cur;
        self.heap.push(entry(key(octile(grid, s, target)), s));
    }

    /// Runs the kept job within `budget` through its phases; its result when it ends.
    fn run(&mut self, grid: &Grid, budget: &mut u32) -> Option<Found> {
        loop {
            let job = self.job?;
            let target = match job.phase {
                Phase::Main => job.t,
                Phase::ToEnd(found) => found.end,
            };
            let reached = self.search_fresh(grid, target, budget)?;
            let job = self.job?;
            let found = match job.phase {
                Phase::ToEnd(found) => found,
                Phase::Main if reached.reached_goal => reached,
                Phase::Main => {
                    self.remember_component(grid, job.t, reached.end, job.passable_start);
                    if reached.end != job.s {
                        self.job = Some(Job {
                            phase: Phase::ToEnd(reached),
                            ..job
                        });
                        self.begin(grid, reached.end);
                        continue;
                    }
                    reached
                }
            };
            self.job = None;
            self.memo = Some((job.generation, job.s, job.t, found));
            self.memo_open.clone_from(&self.job_open);
            return Some(found);
        }
    }

    /// Remembers the cells the exhausted search closed, its component, when its start
    /// cell is passable (else the start may join components no other start joins).
    fn remember_component(&mut self, grid: &Grid, t: usize, end: usize, passable_start: bool) {
        if !passable_start {
            self.component_memo = None;
            return;
        }
        self.component.clone_from(&self.closed);
        self.component_stamp = self.current;
        self.component_open.clone_from(&self.open_set);
        self.component_memo = Some((grid.generation, t, end));
    }

    /// The kept job's search towards cell `t`, continued until it ends or `budget` cells
    /// are closed (`None`, the search kept as it stands).
    fn search_fresh(&mut self, grid: &Grid, t: usize, budget: &mut u32) -> Option<Found> {
        let mut job = self.job?;
        let (start, goal) = (job.start, job.goal);
        let passable = |i: usize| passable(grid, start, goal, i);
        let cur = self.current;
        let mut best = job.best;
        let mut result = None;
        while let Some(&Reverse(e)) = self.heap.peek() {
            let i = (e & u64::from(u32::MAX)) as usize;
            if self.closed[i] == cur {
                self.heap.pop();
                continue;
            }
            if *budget == 0 {
                break;
            }
            self.heap.pop();
            *budget -= 1;
            self.closed[i] = cur;
            if i == t {
                result = Some(Found {
                    end: t,
                    reached_goal: true,
                });
                break;
            }
            let h = octile(grid, i, t);
            if h < best.0 || (h == best.0 && i < best.1) {
                best = (h, i);
            }
            self.expand(grid, i, t, &passable);
        }
        if result.is_none() && self.heap.is_empty() {
            result = Some(Found {
                end: best.1,
                reached_goal: false,
            });
        }
        job.best = best;
        self.job = Some(job);
        result
    }

    /// Relaxes the 8 neighbours of `i`.
    fn expand(&mut self, grid: &Grid, i: usize, t: usize, passable: &impl Fn(usize) -> bool) {
        let cur = self.current;
        let (ix, iy) = ((i % grid.nx) as isize, (i / grid.nx) as isize);
        let (tx, ty) = ((t % grid.nx) as isize, (t / grid.nx) as isize);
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
                let h = octile_of(jx.abs_diff(tx), jy.abs_diff(ty));
                self.heap.push(entry(key(g + h), j));
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A wall at column 8 with one cell the endpoint rule may open (blocked, not inside),
    /// at (0.85, 0.75) m; cells of 0.1 m.
    fn wall_with_door() -> Grid {
        let (nx, ny) = (20, 11);
        let mut c = vec![CLEARANCE_CAP; nx * ny];
        for iy in 0..ny {
            c[iy * nx + 8] = 0.0;
        }
        c[7 * nx + 8] = 0.01;
        Grid::from_cells(0.1, nx, c)
    }

    #[test]
    fn a_remembered_search_is_reused_only_when_the_same_cells_are_open() {
        let grid = wall_with_door();
        let goal = DVec2::new(1.5, 0.55);
        // Two starts in the same cell: the door is within reach of the first only.
        let (near, far) = (DVec2::new(0.69, 0.59), DVec2::new(0.61, 0.51));
        assert_eq!(grid.cell_of(near), grid.cell_of(far));
        let fresh = |p| {
            AStar::default()
                .search(&grid, p, goal, &mut { u32::MAX })
                .unwrap()
        };
        assert!(fresh(near).reached_goal && !fresh(far).reached_goal);
        let mut a = AStar::default();
        let mut search = |p| a.search(&grid, p, goal, &mut { u32::MAX }).unwrap();
        assert_eq!(search(near), fresh(near));
        assert_eq!(search(far), fresh(far));
        assert_eq!(search(near), fresh(near));
        // Same cells open: the remembered result, and the tree it leaves is intact.
        let end = search(near + DVec2::splat(0.001)).end;
        assert_eq!(end, grid.cell_of(goal));
        let (mut i, mut hops) = (end, 0);
        while i != grid.cell_of(near) && hops < 1000 {
            i = a.parent(i);
            hops += 1;
        }
        assert!(hops < 1000, "the tree leads back to the start");
    }
}
