//! The control loop's cycles to frames (`sslplan run --view`): the loop only copies each
//! cycle into a recycled [`CycleFrame`] and hands it to its tap
//! (`sslplan_ssl::live::tap`); a thread of the viewer converts it here and publishes it,
//! so the conversion's work and allocations stay off the loop's thread.

use crate::convert::polyline;
use crate::frame::{point, round_to, Frame, PlanFrame, RobotFrame, TraceObstacle};
use crate::hub::FrameSink;
use sslplan_sim::trace::{sample_trajectory, Verdict, TRAJ_SAMPLE_DT};
use sslplan_ssl::live::tap::{CycleFrame, CyclePlan, FrameFeed};
use sslplan_world::{RobotId, Team};

/// The frame of cycle `c`, at position `index` of the stream.
pub fn frame_of_cycle(c: &CycleFrame, index: usize) -> Frame {
    let plan_of = |team: Team, id: RobotId| {
        c.plans
            .iter()
            .find(|p| team == c.team && p.id == id)
            .map(plan_frame)
    };
    Frame {
        index,
        run: 0,
        t: round_to(c.t, 4),
        robots: c
            .robots
            .iter()
            .map(|r| {
                let plan = plan_of(r.team, r.id);
                RobotFrame::rounded((r.team, r.id), r.pos, r.orientation, r.vel, plan)
            })
            .collect(),
        ball: c.ball.map(|b| point(b, 3)),
        events: Vec::new(),
        playing: true,
        speed: 1.0,
        obstacles: c
            .obstacles
            .iter()
            .filter_map(|(kind, shape)| TraceObstacle::of(*kind, shape))
            .collect(),
    }
}

fn plan_frame(p: &CyclePlan) -> PlanFrame {
    let total = p.trajectory.total_time();
    let total = if total.is_finite() { total } else { 0.0 };
    PlanFrame {
        dest: point(p.dest, 3),
        idest: p.idest.map(|d| point(d, 3)),
        traj: polyline(&sample_trajectory(&p.trajectory), TRAJ_SAMPLE_DT, total),
        safety: Verdict::from(&p.safety),
        ms: round_to(p.ms, 3),
    }
}

/// Converts the loop's frames from `feed` and publishes them into `sink` (never waiting
/// for the pages), until the loop's tap is gone.
pub fn forward(feed: &FrameFeed, sink: &FrameSink) {
    let mut index = 0;
    while let Some(c) = feed.recv() {
        sink.set_field(c.field);
        let frame = frame_of_cycle(&c, index);
        feed.recycle(c);
        sink.publish(frame);
        index += 1;
    }
}

/// [`forward`] on a thread of its own, at nice value `nice` when given (a refused one
/// leaves the thread as it was).
pub fn spawn_forward(
    feed: FrameFeed,
    sink: FrameSink,
    nice: Option<i32>,
) -> std::thread::JoinHandle<()> {
    std::thread::spawn(move || {
        if let Some(n) = nice {
            let _ = sslplan_ssl::sched::lower_priority(n);
        }
        forward(&feed, &sink)
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec2;
    use sslplan_planner::team::{MoveRequest, TeamModel, TeamPlanner};
    use sslplan_world::{Field, RobotSnapshot, WorldSnapshot};

    /// One blue robot planning past a yellow one: the frame has both robots, the blue
    /// one's plan from its position to its destination, and the obstacles (the yellow
    /// robot a circle where it stands).
    #[test]
    fn a_cycle_becomes_a_frame_with_plan_and_obstacles() {
        let field = Field::DIVISION_B;
        let mut snap = WorldSnapshot::new(0.0, field);
        let robot = |team, id, x: f64| RobotSnapshot {
            team,
            id,
            pos: DVec2::new(x, 0.0),
            vel: DVec2::ZERO,
            orientation: 0.0,
            angular_vel: 0.0,
        };
        snap.robots.push(robot(Team::Blue, 3, -2.0));
        snap.robots.push(robot(Team::Yellow, 5, 0.0));
        let mut planner = TeamPlanner::new(Team::Blue, TeamModel::default()).unwrap();
        planner.plan(&snap, &[MoveRequest::new(3, DVec2::new(2.0, 0.0))]);
        let tracked = |r: &RobotSnapshot| sslplan_ssl::filter::TrackedRobot {
            team: r.team,
            id: r.id,
            pos: r.pos,
            vel: r.vel,
            orientation: 0.25,
            angular_vel: 0.0,
            last_seen: 0.0,
        };
        let robots: Vec<_> = snap.robots.iter().map(tracked).collect();
        let mut c = CycleFrame::new();
        c.fill((1.5, Team::Blue, field), &robots, None, &planner, false);
        let f = frame_of_cycle(&c, 7);
        assert_eq!((f.index, f.t), (7, 1.5));
        assert_eq!(f.robots.len(), 2);
        assert!(f.robots[1].plan.is_none(), "yellow is not ours");
        assert_eq!(f.robots[0].o, 0.25);
        let p = f.robots[0].plan.as_ref().unwrap();
        assert_eq!(p.dest, [2.0, 0.0]);
        let n = p.traj.len();
        assert_eq!(&p.traj[1..3], &[-2.0, 0.0], "starts at the robot");
        assert!((p.traj[n - 2] - 2.0).abs() < 0.006 && p.traj[n - 1].abs() < 0.006);
        assert!(p.traj.chunks(3).all(|q| q[0] >= 0.0));
        let yellow = f.obstacles.iter().any(|o| {
            matches!(o.shape, crate::frame::TraceShape::Circle([x, y, r]) if x == 0.0 && y == 0.0 && r >= 0.18)
        });
        assert!(yellow, "{:?}", f.obstacles);
        // A stopped cycle (HALT, vision lost) shows the robots only.
        c.fill((1.6, Team::Blue, field), &robots, None, &planner, true);
        let f = frame_of_cycle(&c, 8);
        assert!(f.obstacles.is_empty() && f.robots.iter().all(|r| r.plan.is_none()));
    }
}
