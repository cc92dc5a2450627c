//! The global path (ours, beyond the paper, whose planner "will never reach" the wall's
//! destination): when the sampled intermediate destinations of section 2.4 leave the robot
//! without a collision-free way, or only with one that heads away while the way round is
//! much longer than the straight line, a coarse path over the standing obstacles seeds the
//! intermediate destination and where the candidate ends.
//!
//! * `grid.rs`: the clearance grid of the standing obstacles;
//! * `astar.rs`: A* on it (Hart, Nilsson, Raphael 1968), or the reachable cell nearest to
//!   the destination when there is no way;
//! * `smooth.rs`: the grid path shortened to waypoints by line of sight;
//! * `escape.rs`: the candidates through the first waypoint, rated like every other.
//!
//! Every buffer lives in [`GlobalPlanner`], kept by the robot's planner: nothing is
//! allocated per call once the buffers have grown.

mod astar;
mod escape;
mod grid;
mod smooth;
#[cfg(test)]
mod tests;

pub(crate) use escape::{clear_way, escape};

use crate::border::allowed_area;
use crate::obstacle::Shape;
use crate::{ObstacleSet, PlanRequest};
use glam::DVec2;

/// The global path's buffers and its mode, carried from call to call.
#[derive(Debug, Clone, Default)]
pub(crate) struct GlobalPlanner {
    grid: grid::Grid,
    astar: astar::AStar,
    /// This call's standing obstacles ([`GlobalPlanner::standing`]).
    standing: Vec<Shape>,
    /// Whether `standing` is this call's.
    standing_ready: bool,
    /// The grid path's points, start to end (m).
    points: Vec<DVec2>,
    /// The shortened path's waypoints after the start (m).
    pub(crate) waypoints: Vec<DVec2>,
    /// The robot follows the global path (set when it was needed, cleared once the
    /// destination is in sight).
    pub(crate) active: bool,
    /// Consecutive calls whose search backed away without a free candidate (hovering).
    pub(crate) backing_calls: u32,
    /// Where the robot holds when the last call found no way (m).
    hold: Option<DVec2>,
    /// The first waypoint of the last global candidate chosen (m): kept while it still
    /// leads on (hysteresis, [`GlobalPlanner::keep_waypoint`]).
    pub(crate) previous_waypoint: Option<DVec2>,
    /// Consecutive calls that chose a candidate through the first waypoint driving freely
    /// to it: from [`SETTLED_CALLS`] on, the search may rate fewer destinations
    /// (`PlannerParams::global_follow_angles`).
    pub(crate) free_calls: u32,
    /// The grid generation and destination cell of the route in `waypoints`, and whether
    /// it reaches: the route found so far, used while a new search runs over calls.
    route_of: Option<(u64, usize, bool)>,
    /// Grid cells this call may still close (`PlannerParams::max_grid_cells_per_call`).
    cells_left: u32,
    /// Grid cells closed this call.
    pub(crate) cells_expanded: u32,
    /// This call's search ran out of cells.
    pub(crate) cells_cap_hit: bool,
}

/// Standing obstacles the buffers have room for from the first call (more grow them once).
const STANDING_CAPACITY: usize = 128;
/// Consecutive free calls on the global path after which following it has settled (at
/// 100 Hz, 0.1 s): brief spells, as in a crowd, keep the whole search.
pub(crate) const SETTLED_CALLS: u32 = 10;
/// A hold point is kept while the robot is this close to it (m).
const HOLD_RADIUS: f64 = 0.3;
/// The previous first waypoint is dropped once the robot is this close to it (m).
const PASSED_RADIUS: f64 = 0.3;

/// One call's global path.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Route {
    /// Whether it ends at the destination (else at the reachable point nearest to it).
    pub(crate) reaches: bool,
    /// Its length (m), start to end along the waypoints.
    pub(crate) length: f64,
    /// The search is under way (out of cells this call) and no route found so far leads
    /// to this destination: there is no route yet.
    pub(crate) pending: bool,
}

impl GlobalPlanner {
    /// Leaves the global path (the way is clear).
    pub(crate) fn leave(&mut self) {
        self.active = false;
        self.previous_waypoint = None;
        self.free_calls = 0;
    }

    /// Forgets the mode (a state reset): not following the path, no hold, no backing.
    pub(crate) fn reset(&mut self) {
        self.leave();
        self.hold = None;
        self.backing_calls = 0;
    }

    /// Grows every buffer to the largest grid once (the first call), so that a robot that
    /// needs the global path for the first time later allocates nothing.
    pub(crate) fn reserve(&mut self) {
        let n = grid::MAX_CELLS;
        if self.points.capacity() >= n + 2 {
            return;
        }
        self.grid.reserve(n, STANDING_CAPACITY);
        self.standing
            .reserve(STANDING_CAPACITY.saturating_sub(self.standing.len()));
        self.astar.reserve(n);
        self.points.reserve(n + 2);
        self.waypoints.reserve(n + 2);
    }

    /// Starts a planning call: the standing obstacles are collected again when needed,
    /// and the searches may close `max_cells` grid cells in all.
    pub(crate) fn begin_call(&mut self, max_cells: u32) {
        self.standing_ready = false;
        self.cells_left = max_cells;
        self.cells_expanded = 0;
        self.cells_cap_hit = false;
    }

    /// One search within what is left of this call's cells; `None` when they ran out.
    fn run_search(&mut self, start: DVec2, goal: DVec2) -> Option<astar::Found> {
        let before = self.cells_left;
        let found = self
            .astar
            .search(&self.grid, start, goal, &mut self.cells_left);
        self.cells_expanded += before - self.cells_left;
        self.cells_cap_hit |= found.is_none();
        found
    }

    /// This call's standing obstacles that count for the robot (collected once per call).
    pub(crate) fn standing(&mut self, req: &PlanRequest, obstacles: &ObstacleSet) -> &[Shape] {
        if !self.standing_ready {
            grid::collect_standing(req, obstacles, &mut self.standing);
            self.standing_ready = true;
        }
        &self.standing
    }

    /// Builds the clearance grid of this call's standing obstacles, or keeps it when they
    /// and the area are those it was built from (then [`GlobalPlanner::search`]).
    pub(crate) fn build_grid(
        &mut self,
        req: &PlanRequest,
        obstacles: &ObstacleSet,
        start: DVec2,
        dest: DVec2,
    ) {
        self.standing(req, obstacles);
        self.grid
            .build(&self.standing, allowed_area(obstacles), start, dest);
        let n = self.grid.nx * self.grid.ny;
        if self.points.capacity() < n + 2 {
            self.points.reserve(n + 2);
        }
        if self.waypoints.capacity() < n + 2 {
            self.waypoints.reserve(n + 2);
        }
    }

    /// The global path from `start` to `dest` (m) on the grid built last; its waypoints
    /// are in [`GlobalPlanner::waypoints`]. While a search runs over calls (out of this
    /// call's cells) the route found last for the same grid and destination stands, or
    /// the route is [`Route::pending`].
    pub(crate) fn search(&mut self, start: DVec2, dest: DVec2) -> Route {
        if let Some(h) = self.hold.filter(|h| h.distance(start) <= HOLD_RADIUS) {
            // Still no way? Searching from the destination ends as soon as its (small)
            // region is exhausted; then the robot keeps holding where it holds. Until the
            // search has ended, it holds too.
            match self.run_search(dest, start) {
                Some(found) if found.reached_goal => self.hold = None,
                _ => {
                    self.waypoints.clear();
                    self.waypoints.push(h);
                    self.route_of = None;
                    return Route {
                        reaches: false,
                        length: start.distance(h),
                        pending: false,
                    };
                }
            }
        }
        let dest_cell = self.grid.cell_of(dest);
        let Some(found) = self.run_search(start, dest) else {
            return match self.route_of {
                Some((generation, cell, reaches))
                    if (generation, cell) == (self.grid.generation, dest_cell) =>
                {
                    Route {
                        reaches,
                        length: self.length_from(start),
                        pending: false,
                    }
                }
                _ => Route {
                    reaches: false,
                    length: 0.0,
                    pending: true,
                },
            };
        };
        self.points.clear();
        let mut i = found.end;
        // The root of the tree: the start's cell, or where a continued search began.
        let n = self.grid.nx * self.grid.ny;
        let mut root = i;
        for _ in 0..n {
            let p = self.astar.parent(root);
            if p == root {
                break;
            }
            root = p;
        }
        if found.reached_goal {
            self.points.push(dest);
        } else if i != root {
            self.points.push(self.grid.center(i));
        }
        while i != root {
            i = self.astar.parent(i);
            if i != root {
                self.points.push(self.grid.center(i));
            }
        }
        self.points.push(start);
        self.points.reverse();
        smooth::shorten(&self.grid, &self.points, &mut self.waypoints);
        let length = self.length_from(start);
        self.hold = if found.reached_goal {
            None
        } else {
            Some(self.waypoints.last().copied().unwrap_or(start))
        };
        self.route_of = Some((self.grid.generation, dest_cell, found.reached_goal));
        Route {
            reaches: found.reached_goal,
            length,
            pending: false,
        }
    }

    /// The length of the route from `start` along the waypoints (m).
    fn length_from(&self, start: DVec2) -> f64 {
        let mut length = 0.0;
        let mut from = start;
        for w in &self.waypoints {
            length += from.distance(*w);
            from = *w;
        }
        length
    }

    /// The first waypoint to use from `start` (m) on the way to `next`: the previous one
    /// while the robot has not come near it and both legs through it keep the clearance
    /// of the new path's ends (hysteresis), else the new one `w1`.
    pub(crate) fn keep_waypoint(&self, start: DVec2, w1: DVec2, next: DVec2) -> DVec2 {
        let Some(p) = self.previous_waypoint else {
            return w1;
        };
        if p.distance(start) <= PASSED_RADIUS || p == w1 {
            return w1;
        }
        let g = &self.grid;
        let threshold = grid::CLEARANCE_CAP
            .min(g.clearance_at(start))
            .min(g.clearance_at(w1))
            .min(g.clearance_at(next))
            - 1e-3;
        if g.clearance_at(p) >= threshold
            && smooth::visible(g, start, p, threshold)
            && smooth::visible(g, p, next, threshold)
        {
            p
        } else {
            w1
        }
    }
}
