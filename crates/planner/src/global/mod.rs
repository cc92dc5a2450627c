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

pub(crate) use escape::escape;

use crate::{ObstacleSet, PlanRequest};
use glam::DVec2;

/// The global path's buffers and its mode, carried from call to call.
#[derive(Debug, Clone, Default)]
pub(crate) struct GlobalPlanner {
    grid: grid::Grid,
    astar: astar::AStar,
    /// The grid path's points, start to end (m).
    points: Vec<DVec2>,
    /// The shortened path's waypoints after the start (m).
    pub(crate) waypoints: Vec<DVec2>,
    /// The robot follows the global path (set when it was needed, cleared once the
    /// destination is in sight).
    pub(crate) active: bool,
}

/// One call's global path.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Route {
    /// Whether it ends at the destination (else at the reachable point nearest to it).
    pub(crate) reaches: bool,
    /// Its length (m), start to end along the waypoints.
    pub(crate) length: f64,
}

impl GlobalPlanner {
    /// Plans the global path from `start` to `dest` (m) over this call's standing
    /// obstacles; the waypoints are in [`GlobalPlanner::waypoints`].
    pub(crate) fn route(
        &mut self,
        req: &PlanRequest,
        obstacles: &ObstacleSet,
        start: DVec2,
        dest: DVec2,
    ) -> Route {
        self.grid.build(req, obstacles, start, dest);
        let found = self.astar.search(&self.grid, start, dest);
        self.points.clear();
        let mut i = found.end;
        let s = self.grid.cell_of(start);
        if found.reached_goal {
            self.points.push(dest);
        } else if i != s {
            self.points.push(self.grid.center(i));
        }
        while i != s {
            i = self.astar.parent(i);
            if i != s {
                self.points.push(self.grid.center(i));
            }
        }
        self.points.push(start);
        self.points.reverse();
        smooth::shorten(&self.grid, &self.points, &mut self.waypoints);
        let mut length = 0.0;
        let mut from = start;
        for w in &self.waypoints {
            length += from.distance(*w);
            from = *w;
        }
        Route {
            reaches: found.reached_goal,
            length,
        }
    }

    /// Length of the path from waypoint `k` to its end (m).
    pub(crate) fn remaining_from(&self, k: usize) -> f64 {
        self.waypoints
            .windows(2)
            .skip(k)
            .map(|w| w[0].distance(w[1]))
            .sum()
    }
}
