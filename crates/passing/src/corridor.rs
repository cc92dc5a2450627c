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
use crate::situation::MAX_OPPONENTS;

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
///
/// Only margins below `cutoff` matter to the caller (`p_pass` is 1 above `margin_max`):
/// an opponent whose reach time to the nearest point of the whole path, minus the ball's
/// time to the target, is at least `cutoff` cannot bring the margin below it and is skipped,
/// so the result is exact below `cutoff` and some value `>= cutoff` otherwise.
pub(crate) fn reach_margin(
    origin: DVec2,
    target: DVec2,
    opponents: &[PassOpponent],
    radius: f64,
    model: &ReachModel,
    cutoff: f64,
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
    let s2 = s.length_squared();
    let len = s2.sqrt();
    let dir = if len > 1e-12 { s / len } else { DVec2::X };
    let kick = kick_speed(&ball, len, receive_speed);
    let traj = ball.trajectory(origin, dir * kick);
    // (a ball kicked to arrive at zero speed stops at the target up to rounding)
    let stop = traj.stop_time();
    let stop_dist = traj.distance(stop);
    let time_at = |d: f64| {
        traj.time_for_distance(d)
            .or_else(|| (d <= stop_dist + 1e-9 * (1.0 + d)).then_some(stop))
    };
    let Some(t_total) = time_at(len) else {
        return f64::NEG_INFINITY;
    };
    let a = opponent_acc.max(1e-9);
    // |v| t + a t^2 / 2 = gap
    let reach = |speed: f64, gap: f64| ((speed * speed + 2.0 * a * gap).sqrt() - speed) / a;
    let mut near = [0usize; MAX_OPPONENTS];
    let mut n_near = 0;
    for (i, o) in opponents.iter().enumerate().take(MAX_OPPONENTS) {
        let qs = o.q.dot(s);
        let d2 = if s2 <= 1e-18 || qs <= 0.0 {
            o.q2
        } else if qs >= s2 {
            (o.pos - target).length_squared()
        } else {
            let c = o.q.perp_dot(s);
            c * c / s2
        };
        let gap = (d2.sqrt() - radius).max(0.0);
        if reach(o.speed, gap) - t_total < cutoff {
            near[n_near] = i;
            n_near += 1;
        }
    }
    let mut margin = f64::INFINITY;
    if n_near == 0 {
        return margin;
    }
    let n = samples.max(1);
    for k in 1..=n {
        let dist = len * f64::from(k) / f64::from(n);
        let t_ball = if k == n {
            t_total
        } else {
            match time_at(dist) {
                Some(t) => t,
                None => return f64::NEG_INFINITY,
            }
        };
        let p = origin + dir * dist;
        for &i in &near[..n_near] {
            let o = &opponents[i];
            let gap = ((p - o.pos).length() - radius).max(0.0);
            margin = margin.min(reach(o.speed, gap) - t_ball);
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

    fn v(p: (f64, f64)) -> DVec2 {
        DVec2::new(p.0, p.1)
    }

    proptest! {
        #[test]
        fn pruned_margin_is_exact_below_the_cutoff(o in (-5.0..5.0f64, -4.0..4.0f64),
                                                    t in (-5.0..5.0f64, -4.0..4.0f64),
                                                    opps in prop::collection::vec(
                                                        ((-6.0..6.0f64, -4.5..4.5f64), 0.0..3.0f64), 1..11),
                                                    cutoff in 0.0..1.5f64) {
            let (origin, target) = (v(o), v(t));
            let opponents: Vec<PassOpponent> = opps.iter().map(|&(p, speed)| {
                let q = v(p) - origin;
                PassOpponent { pos: v(p), q, q2: q.length_squared(), speed }
            }).collect();
            let model = ReachModel { ball: BallModel::default(), receive_speed: 3.0, opponent_acc: 3.0, samples: 12 };
            // every opponent at every sample, written out here
            let len = (target - origin).length();
            let dir = if len > 1e-12 { (target - origin) / len } else { DVec2::X };
            let traj = model.ball.trajectory(origin, dir * model.ball.kick_speed_for(len, 3.0));
            let mut full = f64::INFINITY;
            for k in 1..=12 {
                let d = len * f64::from(k) / 12.0;
                let tb = traj.time_for_distance(d * (1.0 - 1e-12)).unwrap();
                for op in &opponents {
                    let gap = ((origin + dir * d - op.pos).length() - 0.1115).max(0.0);
                    let t_opp = ((op.speed * op.speed + 6.0 * gap).sqrt() - op.speed) / 3.0;
                    full = full.min(t_opp - tb);
                }
            }
            let got = reach_margin(origin, target, &opponents, 0.1115, &model, cutoff);
            if full < cutoff - 1e-6 {
                prop_assert!((got - full).abs() < 1e-6, "got {got} full {full}");
            } else {
                prop_assert!(got >= cutoff - 1e-6, "got {got} full {full}");
            }
        }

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
