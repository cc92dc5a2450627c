//! Contacts in the filtered world: pairs of robots closer than two radii, counted once per
//! contact, a bot crash when they close faster than [`CRASH_SPEED`].

use crate::filter::WorldState;
use sslplan_sim::contact::{closing_speed, CRASH_SPEED};
use sslplan_world::{RobotId, Team, ROBOT_RADIUS};

type Pair = ((Team, RobotId), (Team, RobotId));

/// Counts contacts and crashes across cycles.
#[derive(Debug, Default)]
pub struct ContactWatch {
    in_contact: Vec<Pair>,
    now: Vec<Pair>,
    /// Contacts begun.
    pub contacts: u64,
    /// Of those, closing faster than 1.5 m/s.
    pub crashes: u64,
}

impl ContactWatch {
    /// Looks at one cycle's world.
    pub fn observe(&mut self, w: &WorldState) {
        self.now.clear();
        for (i, a) in w.robots.iter().enumerate() {
            for b in &w.robots[i + 1..] {
                let d = b.pos - a.pos;
                if d.length() >= 2.0 * ROBOT_RADIUS {
                    continue;
                }
                let key = ((a.team, a.id), (b.team, b.id));
                if !self.in_contact.contains(&key) {
                    self.contacts += 1;
                    if closing_speed(a.pos, a.vel, b.pos, b.vel) > CRASH_SPEED {
                        self.crashes += 1;
                    }
                }
                self.now.push(key);
            }
        }
        std::mem::swap(&mut self.in_contact, &mut self.now);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn filtered_contacts_counted_once_and_crash_by_closing_speed() {
        let robot = |team, id, x: f64, vx: f64| crate::filter::TrackedRobot {
            team,
            id,
            pos: glam::DVec2::new(x, 0.0),
            vel: glam::DVec2::new(vx, 0.0),
            orientation: 0.0,
            angular_vel: 0.0,
            last_seen: 0.0,
        };
        let mut w = ContactWatch::default();
        // 0.17 m apart (< 0.18), closing at 2 m/s: one contact, one crash.
        let mut world = WorldState {
            robots: vec![
                robot(Team::Blue, 1, 0.0, 1.0),
                robot(Team::Yellow, 2, 0.17, -1.0),
            ],
            ..Default::default()
        };
        w.observe(&world);
        w.observe(&world);
        assert_eq!((w.contacts, w.crashes), (1, 1));
        // Apart, then touching again slowly: a second contact, no crash.
        world.robots[1].pos.x = 0.5;
        w.observe(&world);
        world.robots[1] = robot(Team::Yellow, 2, 0.175, 0.0);
        world.robots[0].vel.x = 0.2;
        w.observe(&world);
        assert_eq!((w.contacts, w.crashes), (2, 1));
    }
}
