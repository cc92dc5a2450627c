//! What a [`crate::Planner`] carries from one call to the next (section 2.6): the previous
//! trajectory and intermediate destination, the assumed start state taken from the
//! previous trajectory, and the reusable buffers of the search.

use crate::global::GlobalPlanner;
use crate::obstacle_samples::SampledObstacles;
use crate::rating::Scratch;
use crate::{DebugCandidate, PlanRequest, PlannerParams};
use glam::DVec2;
use sslplan_trajectory::Composed2d;

/// The previous call's plan.
#[derive(Debug, Clone, Copy)]
pub(crate) struct PreviousPlan {
    pub(crate) trajectory: Composed2d,
    /// Frame time of that call (s), if it had one.
    pub(crate) time: Option<f64>,
    /// Its safety verdict was not [`crate::Safety::Free`]: the robot was told to drive it
    /// slower or to brake, so it is no longer where the trajectory says.
    pub(crate) slowed: bool,
}

/// What the planner carries from one call to the next, plus reusable buffers.
#[derive(Debug, Clone, Default)]
pub(crate) struct State {
    pub(crate) previous: Option<PreviousPlan>,
    pub(crate) previous_intermediate: Option<DVec2>,
    pub(crate) debug: Vec<DebugCandidate>,
    pub(crate) sampled: SampledObstacles,
    /// The same call's obstacles with every robot (the priority map's safety verdict).
    pub(crate) sampled_every_robot: SampledObstacles,
    pub(crate) scratch: Scratch,
    /// Calls so far (seeds the random intermediate destinations).
    pub(crate) calls: u64,
    /// The previous call chose a continuation whose collision was graced (committed).
    pub(crate) previous_graced: bool,
    /// The global path's buffers and mode ([`crate::global`]).
    pub(crate) global: GlobalPlanner,
}

/// The state a call plans from (m, m/s), and whether it was reset from the measurement.
#[derive(Debug, Clone, Copy)]
pub(crate) struct StartState {
    pub(crate) pos: DVec2,
    pub(crate) vel: DVec2,
    pub(crate) reset: bool,
}

impl State {
    pub(crate) fn reset(&mut self) {
        self.previous = None;
        self.previous_intermediate = None;
        self.previous_graced = false;
        self.global.reset();
    }

    pub(crate) fn previous_intermediate(&self) -> Option<DVec2> {
        self.previous_intermediate
    }

    pub(crate) fn previous_trajectory(&self) -> Option<&Composed2d> {
        self.previous.as_ref().map(|p| &p.trajectory)
    }

    pub(crate) fn debug_candidates(&self) -> &[DebugCandidate] {
        &self.debug
    }

    /// Section 2.6: the start state is the previous trajectory's state at the elapsed time,
    /// unless the measurement differs from it by more than the reset thresholds (or there is
    /// no previous trajectory or frame time): then the measurement. After a slow-down or
    /// emergency brake verdict (ours) the measurement, without a reset of the hysteresis:
    /// the robot drove that trajectory slower, and a plan from where it would have been
    /// is not the path it then drives (a robot regenerating it from its true state passed
    /// 0.17 m from a standing robot the plan cleared by 0.19 m, `random` seed 432).
    pub(crate) fn assumed_start(&self, params: &PlannerParams, req: &PlanRequest) -> StartState {
        let measured = StartState {
            pos: req.pos,
            vel: req.vel,
            reset: true,
        };
        let (Some(prev), Some(now)) = (self.previous, req.time) else {
            return measured;
        };
        let Some(then) = prev.time else {
            return measured;
        };
        if prev.slowed {
            return StartState {
                reset: false,
                ..measured
            };
        }
        let dt = now - then;
        if !(dt >= 0.0 && dt.is_finite()) {
            return measured;
        }
        let s = prev.trajectory.state(dt);
        if s.pos.is_finite()
            && s.vel.is_finite()
            && (s.pos - req.pos).length() <= params.reset_position_threshold
            && (s.vel - req.vel).length() <= params.reset_velocity_threshold
        {
            StartState {
                pos: s.pos,
                vel: s.vel,
                reset: false,
            }
        } else {
            measured
        }
    }

    /// The previous switch time as seen from now (s), when there is a previous plan with a
    /// frame time and this call has one: negative once it has passed.
    pub(crate) fn previous_switch_from_now(&self, req: &PlanRequest) -> Option<f64> {
        match (self.previous, req.time) {
            (Some(prev), Some(now)) => prev
                .time
                .map(|then| prev.trajectory.t_switch() - (now - then)),
            _ => None,
        }
    }
}
