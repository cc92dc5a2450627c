//! `p_pass`, the chance that a pass from the origin to the target is not intercepted.
//!
//! Two modes (see [`crate::PassMode`]):
//! - **corridor** (the paper, section 3.2): the free corridor width `w`, the smallest distance
//!   from an opponent's center to the segment origin -> target minus robot and ball radius;
//!   `p_pass = rel(w, w_min, w_max)`. Purely geometric: an opponent 1 m beside a 9 m pass
//!   counts the same as 1 m beside a 1 m pass, and velocities are ignored.
//! - **reach time** (beyond the paper): along the ball's path, sampled at `path_samples`
//!   points, compare when the ball passes (two-phase ball model, kicked so that it arrives at
//!   `receive_speed`) with when the opponent can be there. The opponent's motion model keeps
//!   its current speed, free in direction, and accelerates at `opponent_acc` towards the point:
//!   it covers `|v| t + a t^2 / 2`, so its reach time to a point at distance `D` (minus the
//!   catch radius robot + ball) is `(-|v| + sqrt(|v|^2 + 2 a D)) / a`. This never underrates
//!   an opponent's reach. `p_pass = rel(margin, margin_min, margin_max)` with `margin` the
//!   smallest (opponent time - ball time) over samples and opponents. Long, slow passes and
//!   fast opponents score lower than the corridor says; short fast passes past nearby
//!   opponents higher.
//!
//! Opponents closer to the origin than `ignore_radius` are ignored in both modes: they cannot
//! intercept a ball that has just been kicked.

use sslplan_world::{BallModel, DVec2};

use crate::rel::rel;

/// An opponent as `p_pass` needs it, precomputed once per situation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct PassOpponent {
    /// Center (m).
    pub pos: DVec2,
    /// Center relative to the pass origin (m).
    pub q: DVec2,
    /// `|q|^2` (m^2).
    pub q2: f64,
    /// Current speed (m/s).
    pub speed: f64,
}

/// The free corridor width `w` (m) of the pass `origin -> target`: the smallest distance from
/// an opponent's center to the segment minus `radius` (robot + ball). `+inf` without
/// opponents. Allocation-free; one square root per call.
#[inline]
pub(crate) fn corridor_width(
    origin: DVec2,
    target: DVec2,
    opponents: &[PassOpponent],
    radius: f64,
) -> f64 {
    let s = target - origin;
    let s2 = s.length_squared();
    if opponents.is_empty() {
        return f64::INFINITY;
    }
    if s2 <= 1e-18 {
        let m = opponents.iter().fold(f64::INFINITY, |m, o| m.min(o.q2));
        return m.sqrt() - radius;
    }
    // squared segment distance times s2, per case, so no division per opponent
    let mut best = f64::INFINITY;
    for o in opponents {
        let qs = o.q.dot(s);
        let d2s2 = if qs <= 0.0 {
            o.q2 * s2
        } else if qs >= s2 {
            (o.pos - target).length_squared() * s2
        } else {
            let c = o.q.perp_dot(s);
            c * c
        };
        best = best.min(d2s2);
    }
    (best / s2).sqrt() - radius
}

/// The kick speed (m/s) with which a ball covers `distance` (m) and still has `end_speed`
/// (m/s) there, on the two-phase model in closed form (the same answer as
/// [`BallModel::kick_speed_for`], which bisects). Sliding decelerates at `a_s` down to
/// `k v0`, rolling at `a_r` after that:
/// - still sliding at the end (`end_speed >= k v0`): `v0^2 = end_speed^2 + 2 a_s distance`;
/// - else `v0^2 (1 - k^2) / (2 a_s) + (k^2 v0^2 - end_speed^2) / (2 a_r) = distance`.
pub(crate) fn kick_speed(ball: &BallModel, distance: f64, end_speed: f64) -> f64 {
    let a_s = ball.acc_slide.abs().max(1e-9);
    let a_r = ball.acc_roll.abs().max(1e-9);
    let k = ball.k_switch.clamp(0.0, 1.0);
    let d = distance.max(0.0);
    let ve = end_speed.max(0.0);
    let sliding = (ve * ve + 2.0 * a_s * d).sqrt();
    if ve >= k * sliding {
        return sliding;
    }
    let per_v0_sq = (1.0 - k * k) / (2.0 * a_s) + k * k / (2.0 * a_r);
    ((d + ve * ve / (2.0 * a_r)) / per_v0_sq).sqrt()
}

/// The models of the reach-time mode.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct ReachModel {
    /// The ball's two-phase model.
    pub ball: BallModel,
    /// Speed the ball should have at the target (m/s).
    pub receive_speed: f64,
    /// Opponent acceleration (m/s^2).
    pub opponent_acc: f64,
    /// Points sampled along the path.
    pub samples: u32,
}

/// The reach-time margin (s) of the pass `origin -> target`: the smallest (opponent reach
/// time - ball time) over `samples` points of the ball's path and all opponents; `+inf`
/// without opponents, `-inf` if the ball cannot get there.
pub(crate) fn reach_margin(
    origin: DVec2,
    target: DVec2,
    opponents: &[PassOpponent],
    radius: f64,
    model: &ReachModel,
) -> f64 {
    let ReachModel {
        ball,
        receive_speed,
        opponent_acc,
        samples,
    } = *model;
    if opponents.is_empty() {
        return f64::INFINITY;
    }
    let s = target - origin;
    let len = s.length();
    let dir = if len > 1e-12 { s / len } else { DVec2::X };
    let kick = kick_speed(&ball, len, receive_speed);
    let traj = ball.trajectory(origin, dir * kick);
    let a = opponent_acc.max(1e-9);
    let n = samples.max(1);
    let mut margin = f64::INFINITY;
    for k in 1..=n {
        let dist = len * f64::from(k) / f64::from(n);
        let Some(t_ball) = traj.time_for_distance(dist) else {
            return f64::NEG_INFINITY;
        };
        let p = origin + dir * dist;
        for o in opponents {
            let gap = ((p - o.pos).length() - radius).max(0.0);
            // |v| t + a t^2 / 2 = gap
            let t_opp = ((o.speed * o.speed + 2.0 * a * gap).sqrt() - o.speed) / a;
            margin = margin.min(t_opp - t_ball);
        }
    }
    margin
}

/// `p_pass = rel(w, w_min, w_max)` (paper, section 3.2; 1 without opponents).
#[inline]
pub(crate) fn p_pass_corridor(w: f64, w_min: f64, w_max: f64) -> f64 {
    rel(w, w_min, w_max)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn closed_form_kick_speed_matches_the_bisection(d in 0.0..12.0f64, ve in 0.0..6.0f64,
                                                        a_s in 0.5..8.0f64, a_r in 0.1..1.0f64,
                                                        k in 0.0..1.0f64) {
            let ball = BallModel { acc_slide: a_s, acc_roll: a_r, k_switch: k };
            let want = ball.kick_speed_for(d, ve);
            let got = kick_speed(&ball, d, ve);
            prop_assert!((got - want).abs() < 1e-6 * want.max(1.0), "got {got} want {want}");
            // and the ball really arrives with that speed
            let traj = ball.trajectory(DVec2::ZERO, DVec2::new(got, 0.0));
            let t = traj.time_for_distance(d * (1.0 - 1e-12)).unwrap();
            prop_assert!((traj.speed(t) - ve).abs() < 1e-4, "speed {} want {ve}", traj.speed(t));
        }
    }
}
