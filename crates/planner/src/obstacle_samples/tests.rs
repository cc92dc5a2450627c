//! Tests of the sampled obstacles: the shared arrays through the mask against the own samples.

use super::*;
use crate::obstacle::{
    BallObstacle, CircleObstacle, DefenseAreaObstacle, FieldBorderObstacle, OpponentObstacle,
    OwnRobotObstacle,
};
use proptest::prelude::*;
use sslplan_trajectory::{Composed2d, Limits, Traj2d};
use sslplan_world::{BallModel, Field, Rect};

/// A crowded set: the border, a defense area, our robots (moving with priorities,
/// standing), opponents (moving, standing), a static circle and a rolling ball.
fn crowded(seed: &[(f64, f64, f64, f64)]) -> ObstacleSet {
    let l = Limits {
        vmax: 3.0,
        amax: 3.0,
    };
    let mut set = ObstacleSet::new();
    set.push(FieldBorderObstacle::new(
        Field::DIVISION_A.playing_area(),
        0.09,
    ));
    set.push(DefenseAreaObstacle::new(Rect::from_corners(
        DVec2::new(-6.0, -1.8),
        DVec2::new(-4.2, 1.8),
    )));
    for (i, &(x, y, vx, vy)) in seed.iter().enumerate() {
        let (p, v) = (DVec2::new(x, y), DVec2::new(vx, vy));
        match i % 5 {
            0 => {
                let t = Traj2d::new(p, v, DVec2::new(y, x), l).unwrap();
                let o = OwnRobotObstacle::new(i as u32, Composed2d::single(t), 0.05 * i as f64);
                set.push(o.with_priority(i as u32 % 3));
            }
            1 => set.push(OwnRobotObstacle::standing(i as u32, p)),
            2 => set.push(OpponentObstacle::new(p, v)),
            3 => set.push(CircleObstacle::new(p, 0.2 + 0.01 * i as f64)),
            _ => set.push(BallObstacle::new(&BallModel::default(), p, v * 2.0)),
        }
    }
    set
}

/// What robot `req` sees of circle column `j` in `s`: its kind and, at every step, its
/// centre and squared radius (bits).
fn column(s: &Samples<'_>, j: usize) -> (ObstacleKind, Vec<(u64, u64, u64)>) {
    let nc = s.n_circles;
    let at = |k: usize| {
        let i = k * nc + j;
        (s.cx[i].to_bits(), s.cy[i].to_bits(), s.r2[i].to_bits())
    };
    (s.circle_kind[j], (0..s.n_steps).map(at).collect())
}

proptest! {
    /// The team's shared circles read through a robot's mask are the circles sampled
    /// for that robot alone (one step at a time, the baseline; and in runs): the same
    /// circles in the same order, bit for bit at every step, and culling keeps the same
    /// ones for any track. Independent of the code under test: which circles count is
    /// decided here from the obstacles' ids and priorities and, for a lower robot,
    /// whether it comes within `amax t^2 / 2` of the coasting start at some step up to
    /// the slow-down time. The second mask (every robot, for the verdict) keeps every
    /// circle but the robot's own.
    #[test]
    fn shared_circles_through_the_mask_are_the_robots_own(
        seed in proptest::collection::vec(
            (-4.0f64..4.0, -3.0f64..3.0, -2.0f64..2.0, -2.0f64..2.0), 1..24),
        id in 0u32..8, priority in 0u32..4,
        track in proptest::collection::vec((-5.0f64..5.0, -3.5f64..3.5), 9),
        start in (-4.0f64..4.0, -3.0f64..3.0, -3.0f64..3.0, -3.0f64..3.0),
    ) {
        let (spos, svel) = (DVec2::new(start.0, start.1), DVec2::new(start.2, start.3));
        let mut set = crowded(&seed);
        let req = PlanRequest::new(id, DVec2::ZERO, DVec2::ZERO, DVec2::X, Limits {
            vmax: 3.0, amax: 3.0,
        }).with_priority(priority);
        let fast = PlannerParams::default();
        let base = fast.baseline();
        let (mut alone, mut scalar) = (SampledObstacles::default(), SampledObstacles::default());
        alone.sample(&fast, &req, &set, (spos, svel)).unwrap();
        scalar.sample(&base, &req, &set, (spos, svel)).unwrap();
        set.sample_steps(&fast);
        let (mut shared, mut every) = (SampledObstacles::default(), SampledObstacles::default());
        shared.sample(&fast, &req, &set, (spos, svel)).unwrap();
        every.sample_all_robots(&fast, &req, &set).unwrap();
        let (a, b, c) = (alone.view(&set), scalar.view(&set), shared.view(&set));
        prop_assert!(c.mask.is_some() && a.mask.is_none() && b.mask.is_none());
        let all = every.view(&set);
        prop_assert_eq!(all.n_circles, c.n_circles);
        prop_assert_eq!(every.n_neglected, 0);
        let reachable = |e: &ObstacleEntry| {
            let steps = (fast.slow_down_time / fast.collision_step + 1e-9) as usize;
            (0..=steps).any(|k| {
                let t = k as f64 * fast.collision_step;
                let d = e.as_obstacle().shape_at(t).signed_distance(spos + svel * t);
                d <= 0.5 * 3.0 * t * t
            })
        };
        // The columns that count, by the priority map's rule written out here.
        let counting: Vec<usize> = set
            .entries()
            .iter()
            .filter(|e| is_circle(e))
            .enumerate()
            .filter(|(_, e)| match e {
                ObstacleEntry::OwnRobot(o) => {
                    o.id != id && (o.priority.is_none_or(|p| p >= priority) || reachable(e))
                }
                _ => true,
            })
            .map(|(j, _)| j)
            .collect();
        let neglected = set
            .entries()
            .iter()
            .filter(|e| matches!(e, ObstacleEntry::OwnRobot(o)
                if o.id != id && o.priority.is_some_and(|p| p < priority) && !reachable(e)))
            .count();
        prop_assert_eq!(shared.n_neglected, neglected);
        prop_assert_eq!(alone.n_neglected, neglected);
        for (j, e) in set.entries().iter().filter(|e| is_circle(e)).enumerate() {
            let own = matches!(e, ObstacleEntry::OwnRobot(o) if o.id == id);
            prop_assert_eq!(all.counts(j), !own, "circle {}", j);
        }
        prop_assert_eq!(a.n_circles, counting.len());
        prop_assert_eq!(b.n_circles, counting.len());
        for (own, &j) in counting.iter().enumerate() {
            prop_assert!(c.counts(j));
            prop_assert_eq!(column(&a, own), column(&c, j));
            prop_assert_eq!(column(&b, own), column(&c, j));
        }
        prop_assert_eq!((0..c.n_circles).filter(|&j| c.counts(j)).count(), counting.len());
        let track: Vec<DVec2> = track.iter().map(|&(x, y)| DVec2::new(x, y)).collect();
        for w in 0..a.n_windows {
            let mut out = [vec![0u16; a.n_circles], vec![0u16; b.n_circles], vec![0u16; c.n_circles]];
            let n = [
                a.circles_near(&track, w, &mut out[0]),
                b.circles_near(&track, w, &mut out[1]),
                c.circles_near(&track, w, &mut out[2]),
            ];
            let mapped: Vec<usize> =
                out[2][..n[2]].iter().map(|&j| counting.iter().position(|&x| x == j as usize).unwrap()).collect();
            let own: Vec<usize> = out[0][..n[0]].iter().map(|&j| j as usize).collect();
            let base: Vec<usize> = out[1][..n[1]].iter().map(|&j| j as usize).collect();
            prop_assert_eq!(&own, &mapped, "window {}", w);
            prop_assert_eq!(&base, &mapped, "window {}", w);
        }
    }
}
