//! Latency compensation of our own robots: the filter knows where a robot was when its last
//! frame was captured; the plan must start where it will be when the cycle's command takes
//! effect. Over that window the robot drives the commands we already sent, so it is
//! predicted by integrating them (the way SSL teams compensate their loop's dead time);
//! the constant-velocity prediction of the filter is what is left for the others.
//!
//! Model: a command sent at `s` drives the robot from `s + d` on, `d` the command delay
//! ([`super::ControlParams::command_delay`]), until the next one. The state at capture time
//! `tc` advanced to `now + d` is then `p(tc) + integral of v_cmd(s) over [tc - d, now]`, and
//! the velocity there the last command's. Parts of the window before the first remembered
//! command are driven at the filtered velocity. Allocation-free: a ring per robot id.

use crate::filter::TrackedRobot;
use crate::wire::MAX_ROBOT_ID;
use glam::DVec2;
use sslplan_trajectory::wrap_angle;
use sslplan_world::RobotId;

/// Commands remembered per robot: 0.4 s at 80 cycles per second.
pub const CAPACITY: usize = 32;

/// One sent command in the field frame.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Sent {
    /// Send time (s, local clock).
    pub t: f64,
    /// Velocity (m/s, field frame).
    pub vel: DVec2,
    /// Angular velocity (rad/s).
    pub angular: f64,
}

#[derive(Debug, Clone, Copy)]
struct Ring {
    buf: [Sent; CAPACITY],
    /// Index of the oldest entry.
    head: usize,
    len: usize,
}

impl Default for Ring {
    fn default() -> Self {
        Ring {
            buf: [Sent::default(); CAPACITY],
            head: 0,
            len: 0,
        }
    }
}

impl Ring {
    fn push(&mut self, s: Sent) {
        let at = (self.head + self.len) % CAPACITY;
        self.buf[at] = s;
        if self.len == CAPACITY {
            self.head = (self.head + 1) % CAPACITY;
        } else {
            self.len += 1;
        }
    }

    fn get(&self, k: usize) -> Sent {
        self.buf[(self.head + k) % CAPACITY]
    }
}

/// The commands sent to each of our robots lately.
#[derive(Debug, Clone)]
pub struct CommandHistory {
    rings: [Ring; MAX_ROBOT_ID as usize + 1],
}

impl Default for CommandHistory {
    fn default() -> Self {
        CommandHistory {
            rings: [Ring::default(); MAX_ROBOT_ID as usize + 1],
        }
    }
}

impl CommandHistory {
    /// Remembers a command sent to robot `id` (ignored for ids beyond the wire's range).
    pub fn record(&mut self, id: RobotId, sent: Sent) {
        if let Some(r) = self.rings.get_mut(id as usize) {
            r.push(sent);
        }
    }

    /// Forgets every command (the robots were stopped by other means).
    pub fn clear(&mut self) {
        self.rings.iter_mut().for_each(|r| r.len = 0);
    }

    /// Robot `r`, filtered and predicted at constant velocity to `r_time` (s), advanced
    /// instead by its commands from its capture time `r.last_seen` to `now + delay` (s).
    /// Unchanged when no command to it is remembered.
    pub fn predict(&self, r: &mut TrackedRobot, r_time: f64, now: f64, delay: f64) {
        let Some(ring) = self.rings.get(r.id as usize).filter(|g| g.len > 0) else {
            return;
        };
        // Back to the capture time (the filter's prediction is linear, clamped to 0.5 s).
        let tc = r.last_seen.min(r_time);
        let back = (r_time - tc).clamp(0.0, 0.5);
        let mut pos = r.pos - r.vel * back;
        let mut angle = r.orientation - r.angular_vel * back;
        let (start, end) = (tc - delay, now);
        if end <= start {
            return;
        }
        // Before the first command of the window: the filtered velocity.
        let (mut vel, mut angular) = (r.vel, r.angular_vel);
        let mut t = start;
        for k in 0..ring.len {
            let s = ring.get(k);
            if s.t > t {
                let until = s.t.min(end);
                pos += vel * (until - t);
                angle += angular * (until - t);
                t = until;
            }
            if s.t > end {
                break;
            }
            vel = s.vel;
            angular = s.angular;
        }
        pos += vel * (end - t);
        angle += angular * (end - t);
        if !(pos.is_finite() && vel.is_finite() && angle.is_finite() && angular.is_finite()) {
            return;
        }
        r.pos = pos;
        r.vel = vel;
        r.orientation = wrap_angle(angle);
        r.angular_vel = angular;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use sslplan_world::Team;

    fn robot(pos: DVec2, vel: DVec2, last_seen: f64) -> TrackedRobot {
        TrackedRobot {
            team: Team::Blue,
            id: 3,
            pos,
            vel,
            orientation: 0.0,
            angular_vel: 0.0,
            last_seen,
        }
    }

    #[test]
    fn commands_over_the_window_are_integrated() {
        let mut h = CommandHistory::default();
        // 1 m/s along x from 0.9 s, 2 m/s from 1.0 s; captured at 0.96 s at x = 0 standing
        // (the filter lags), predicted at constant velocity to 1.02 s.
        for (t, v) in [(0.9, 1.0), (1.0, 2.0)] {
            let vel = DVec2::new(v, 0.0);
            h.record(
                3,
                Sent {
                    t,
                    vel,
                    angular: 0.0,
                },
            );
        }
        let mut r = robot(DVec2::ZERO, DVec2::ZERO, 0.96);
        h.predict(&mut r, 1.02, 1.0, 0.02);
        // Window [0.94, 1.0]: 0.06 s at 1 m/s (the command sent at 1.0 drives from 1.02).
        assert!((r.pos.x - 0.06).abs() < 1e-12, "{:?}", r.pos);
        assert_eq!(r.vel, DVec2::new(2.0, 0.0));
    }

    #[test]
    fn before_the_first_command_the_filtered_velocity_drives() {
        let mut h = CommandHistory::default();
        h.record(
            3,
            Sent {
                t: 0.98,
                vel: DVec2::ZERO,
                angular: 0.0,
            },
        );
        // Filtered at 0.5 m/s, its state predicted 0.06 s past its capture at 0.96 s.
        let mut r = robot(DVec2::new(0.03, 0.0), DVec2::new(0.5, 0.0), 0.96);
        h.predict(&mut r, 1.02, 1.0, 0.02);
        // [0.94, 0.98] at 0.5 m/s from x(0.96) = 0: 0.02 m; then standing.
        assert!((r.pos.x - 0.02).abs() < 1e-12, "{:?}", r.pos);
        assert_eq!(r.vel, DVec2::ZERO);
    }

    #[test]
    fn without_commands_nothing_changes_and_the_ring_keeps_the_newest() {
        let mut h = CommandHistory::default();
        let mut r = robot(DVec2::new(1.0, 2.0), DVec2::new(0.3, 0.0), 0.5);
        let before = r;
        h.predict(&mut r, 0.6, 0.58, 0.02);
        assert_eq!(r, before);
        for k in 0..(CAPACITY + 5) {
            let vel = DVec2::new(k as f64, 0.0);
            h.record(
                3,
                Sent {
                    t: k as f64,
                    vel,
                    angular: 0.0,
                },
            );
        }
        let ring = &h.rings[3];
        assert_eq!(ring.len, CAPACITY);
        assert_eq!(ring.get(0).t, 5.0);
        // Out-of-range ids are ignored.
        h.record(200, Sent::default());
    }
}
