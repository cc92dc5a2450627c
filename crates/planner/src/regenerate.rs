//! A plan generated again from another state: the same intermediate destination, switch
//! time and destination (section 2.4's two-part trajectory), as a robot's own trajectory
//! generation does when it starts from where it really is, or under another limit.

use crate::PlanResult;
use glam::DVec2;
use sslplan_trajectory::{Composed2d, Limits, Traj2d};

impl PlanResult {
    /// The plan's trajectory generated from `pos` (m) with `vel` (m/s) under `limits`:
    /// the direct trajectory to [`PlanResult::dest`], or the first part to the intermediate
    /// destination and from [`PlanResult::t_switch`] on the second to `dest`. `None` when
    /// the generator rejects the input (non-finite state, bad limits).
    pub fn regenerate(&self, pos: DVec2, vel: DVec2, limits: Limits) -> Option<Composed2d> {
        match self.intermediate_destination {
            None => Traj2d::new(pos, vel, self.dest, limits)
                .map(Composed2d::single)
                .ok(),
            Some(idest) => Traj2d::new(pos, vel, idest, limits)
                .and_then(|first| Composed2d::new(first, self.t_switch, self.dest, limits))
                .ok(),
        }
    }
}
