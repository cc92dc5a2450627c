//! Settling at the destination (issue 17): once a robot has stopped at its destination it
//! is held there instead of being re-planned from every new measurement, so that
//! centimetre-scale measurement disagreement (cameras that disagree, noise) does not turn
//! into motion.
//!
//! A robot settles when its plan has run to its end (the planner's start state, taken from
//! the previous trajectory, is at rest at the destination) and it is measured within
//! [`ControlParams::settle_distance`] of the destination. From
//! then on the planner is given the hold position at rest as the robot's state (the
//! expected state, kept while the measurement differs from it by less than the measurement
//! uncertainty), and the follower's position correction ignores the first
//! [`ControlParams::settle_deadband`] of the gap. The robot is released (planned from the
//! measurement again) when it is measured more than [`ControlParams::settle_release`] from
//! the hold position (pushed away), when its plan leaves the hold position (a new target, an
//! opponent to avoid), when the game state changes, or when the team planner is reset (HALT,
//! vision lost, new targets).

use super::ControlParams;
use glam::DVec2;
use sslplan_planner::team::RobotPlan;
use sslplan_world::RobotId;

/// A plan has ended when its start state is this close (m, m/s) to rest at its end.
const SETTLED_PLAN: f64 = 1e-3;

/// Robot ids that can be held (0..=15).
const IDS: usize = 16;

/// The hold positions of the team's robots.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Settling {
    hold: [Option<DVec2>; IDS],
}

impl Settling {
    /// Releases every robot.
    pub(crate) fn clear(&mut self) {
        self.hold = [None; IDS];
    }

    /// Where robot `id` is held (m), if it is.
    pub(crate) fn hold(&self, id: RobotId) -> Option<DVec2> {
        self.hold.get(id as usize).copied().flatten()
    }

    /// After this cycle's plan of robot `id` measured at `measured` (m): settles or releases.
    pub(crate) fn update(&mut self, p: &ControlParams, plan: &RobotPlan, measured: DVec2) {
        let Some(slot) = self.hold.get_mut(plan.id as usize) else {
            return;
        };
        let Ok(res) = &plan.result else {
            *slot = None;
            return;
        };
        let end = res.trajectory.target();
        *slot = match *slot {
            Some(h)
                if (measured - h).length() <= p.settle_release && (end - h).length() <= 1e-3 =>
            {
                Some(h)
            }
            Some(_) => None,
            None if (end - measured).length() <= p.settle_distance
                && (res.start_pos - end).length() <= SETTLED_PLAN
                && res.start_vel.length() <= SETTLED_PLAN =>
            {
                Some(end)
            }
            None => None,
        };
    }
}

/// The gap `gap` (m) less a deadband of `width` (m) along its direction: zero inside.
pub(crate) fn deadband(gap: DVec2, width: f64) -> DVec2 {
    let l = gap.length();
    if l <= width || l == 0.0 {
        DVec2::ZERO
    } else {
        gap * ((l - width) / l)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn deadband_removes_exactly_the_first_width(
            x in -0.1f64..0.1, y in -0.1f64..0.1, w in 0.0f64..0.05
        ) {
            let g = DVec2::new(x, y);
            let d = deadband(g, w);
            let l = (x * x + y * y).sqrt();
            if l <= w {
                prop_assert_eq!(d, DVec2::ZERO);
            } else {
                // Same direction, length l - w.
                prop_assert!((d.length() - (l - w)).abs() < 1e-12);
                prop_assert!((d.x * y - d.y * x).abs() < 1e-12 && d.dot(g) > 0.0);
            }
        }
    }
}
