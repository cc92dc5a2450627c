//! From a trace line (the simulator's view of a tick, see `sslplan_sim::trace`) to a
//! [`Frame`]: teams as colours ([`team_of`]: our team blue, the opponents yellow), plans attached to
//! their robots, trajectories as short polylines.

use crate::frame::{point, round_to, EventFrame, Frame, PlanFrame, RobotFrame};
use glam::DVec2;
pub use sslplan_sim::sim::team_of;
use sslplan_sim::trace::{EventKind, TraceLine, TracePlan};
use sslplan_sim::Side;

/// Largest distance (m) of a dropped trajectory sample from the polyline kept.
pub const TRAJ_TOLERANCE: f64 = 0.01;

/// The frame of trace line `line`, at timeline position `index`.
pub fn frame_of(line: &TraceLine, index: usize) -> Frame {
    let plan_of = |side: Side, id: u32| {
        line.plans
            .iter()
            .find(|p| p.team == side && p.id == id)
            .map(plan_frame)
    };
    Frame {
        index,
        run: line.run,
        t: round_to(line.t, 4),
        robots: line
            .robots
            .iter()
            .map(|r| {
                let plan = plan_of(r.team, r.id);
                // The built-in simulator moves robots without turning them.
                RobotFrame::rounded((team_of(r.team), r.id), r.pos, 0.0, r.vel, plan)
            })
            .collect(),
        ball: line.ball.map(|b| point(b.pos, 3)),
        events: line
            .events
            .iter()
            .map(|e| EventFrame {
                crash: e.kind == EventKind::BotCrash,
                pos: point(e.pos, 3),
                robots: e.robots.map(|(s, id)| (team_of(s), id)),
            })
            .collect(),
        playing: true,
        speed: 1.0,
        obstacles: line.obstacles.clone(),
    }
}

fn plan_frame(p: &TracePlan) -> PlanFrame {
    PlanFrame {
        dest: point(p.dest, 3),
        idest: p.idest.map(|d| point(d, 3)),
        traj: polyline(&p.traj, p.traj_dt, p.traj_t),
        safety: p.safety,
        ms: round_to(p.ms, 3),
    }
}

/// A trajectory sampled every `dt` s (its end point, at `total` s, last) as the frame's
/// flat `[t, x, y, ...]` polyline within [`TRAJ_TOLERANCE`] of the samples.
pub fn polyline(samples: &[DVec2], dt: f64, total: f64) -> Vec<f64> {
    let keep = simplify(samples, TRAJ_TOLERANCE);
    let mut traj = Vec::with_capacity(3 * keep.len());
    let last = samples.len().saturating_sub(1);
    for &i in &keep {
        // Samples are `dt` apart; the last one is the end point.
        let t = if i == last { total } else { i as f64 * dt };
        let [x, y] = point(samples[i], 2);
        traj.extend([round_to(t, 2), x, y]);
    }
    traj
}

/// The indices of the points of `pts` that a polyline within `tol` (m) of every point
/// keeps (Ramer-Douglas-Peucker); the first and last are always kept.
pub fn simplify(pts: &[DVec2], tol: f64) -> Vec<usize> {
    if pts.len() <= 2 {
        return (0..pts.len()).collect();
    }
    let mut keep = vec![false; pts.len()];
    keep[0] = true;
    keep[pts.len() - 1] = true;
    // An explicit stack of index ranges: no recursion depth to worry about.
    let mut stack = vec![(0, pts.len() - 1)];
    while let Some((a, b)) = stack.pop() {
        let (far, d) = (a + 1..b)
            .map(|i| (i, distance_to_segment(pts[i], pts[a], pts[b])))
            .fold((a, -1.0), |m, x| if x.1 > m.1 { x } else { m });
        if d > tol {
            keep[far] = true;
            stack.push((a, far));
            stack.push((far, b));
        }
    }
    (0..pts.len()).filter(|&i| keep[i]).collect()
}

/// Distance (m) from `p` to the segment `a`-`b`.
fn distance_to_segment(p: DVec2, a: DVec2, b: DVec2) -> f64 {
    let ab = b - a;
    let len2 = ab.length_squared();
    let s = if len2 > 0.0 {
        ((p - a).dot(ab) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (p - (a + ab * s)).length()
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;
    use sslplan_world::Team;

    proptest! {
        /// Every dropped point lies within the tolerance of the kept polyline, checked by
        /// sampling each kept segment finely (independent of the segment formula).
        #[test]
        fn simplified_polyline_stays_within_tolerance(
            raw in prop::collection::vec((-5.0f64..5.0, -5.0f64..5.0), 0..40),
            tol in 0.001f64..0.5,
        ) {
            let pts: Vec<DVec2> = raw.iter().map(|&(x, y)| DVec2::new(x, y)).collect();
            let keep = simplify(&pts, tol);
            if !pts.is_empty() {
                prop_assert_eq!(keep[0], 0);
                prop_assert_eq!(*keep.last().unwrap(), pts.len() - 1);
            }
            prop_assert!(keep.windows(2).all(|w| w[0] < w[1]));
            for w in keep.windows(2) {
                for (i, p) in pts.iter().enumerate().take(w[1]).skip(w[0] + 1) {
                    let (a, b) = (pts[w[0]], pts[w[1]]);
                    let near = (0..=2000)
                        .map(|k| (a.lerp(b, k as f64 / 2000.0) - *p).length())
                        .fold(f64::INFINITY, f64::min);
                    prop_assert!(near <= tol + (b - a).length() / 2000.0 + 1e-9,
                        "point {} is {} m off", i, near);
                }
            }
        }
    }

    #[test]
    fn plans_go_to_their_robots_and_trajectories_keep_their_times() {
        let line: TraceLine = serde_json::from_str(
            r#"{"v":2,"run":3,"t":1.5,
            "robots":[{"id":1,"team":"own","pos":[0,0],"vel":[0,0]},
                      {"id":1,"team":"opponent","pos":[1,1],"vel":[0,0]}],
            "ball":{"pos":[0.5,0.5]},
            "plans":[{"id":1,"team":"opponent","dest":[2,1],"idest":null,"traj_dt":0.1,
                      "traj":[[1,1],[1.1,1],[1.2,1],[1.3,1.2],[1.35,1.25]],"traj_t":0.37,
                      "safety":"emergency_brake","ms":0.25}],
            "events":[]}"#,
        )
        .unwrap();
        let f = frame_of(&line, 9);
        assert_eq!((f.index, f.run, f.t), (9, 3, 1.5));
        assert_eq!(f.robots[0].team, Team::Blue);
        assert!(f.robots[0].plan.is_none());
        assert_eq!(f.robots[1].team, Team::Yellow);
        let p = f.robots[1].plan.as_ref().unwrap();
        assert_eq!(p.dest, [2.0, 1.0]);
        // Points (1,1) (1.1,1) (1.2,1) lie on one line: the middle one goes.
        assert_eq!(
            p.traj,
            vec![0.0, 1.0, 1.0, 0.2, 1.2, 1.0, 0.3, 1.3, 1.2, 0.37, 1.35, 1.25]
        );
        assert_eq!(f.ball, Some([0.5, 0.5]));
    }

    #[test]
    fn a_straight_line_keeps_its_ends() {
        let pts: Vec<DVec2> = (0..10).map(|i| DVec2::new(i as f64 * 0.3, 1.0)).collect();
        assert_eq!(simplify(&pts, 0.01), vec![0, 9]);
    }
}
