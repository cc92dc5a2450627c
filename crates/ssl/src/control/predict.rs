//! Latency compensation of our own robots: the filter knows where a robot was when its last
//! frame was captured; the plan must start where it will be when the cycle's command takes
//! effect. Over that window the robot drives the commands we already sent, so it is
//! predicted by integrating them (the way SSL teams compensate their loop's dead time);
//! the constant-velocity prediction of the filter is what is left for the others.
//!
//! Model: a command sent at `s` is the velocity the robot's drive aims at from `s + d` on,
//! `d` the command delay ([`super::ControlParams::command_delay`]), until the next one; the
//! drive reaches it at an acceleration of at most `a`
//! ([`super::ControlParams::drive_acc`]), along the straight line in velocity space. From
//! the filtered state at capture time `tc`, the robot is advanced over `[tc, now + d]` (the
//! commands sent over `[tc - d, now]`) segment by segment, each in closed form: the
//! velocity moves towards the segment's command by `a` per second until it gets there, the
//! position by the mean of the velocities (exact for that motion). Without an older
//! remembered command the window starts by keeping the filtered velocity. With `a`
//! infinite each command takes effect at once (`p(tc) + integral of v_cmd`), which
//! mispredicts a braking robot badly: an emergency brake from 2.5 m/s takes 0.4 s at
//! 6 m/s^2, and a robot predicted at rest at once is planned (and avoided by its team mates
//! and planned against by itself) where it is not. Allocation-free: a ring per robot id.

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
    /// instead by its commands from its capture time `r.last_seen` to `now + delay` (s),
    /// each reached at an acceleration of at most `acc` (m/s^2; infinite: at once; not
    /// positive: taken as infinite). Unchanged when no command to it is remembered.
    pub fn predict(&self, r: &mut TrackedRobot, r_time: f64, now: f64, (delay, acc): (f64, f64)) {
        let Some(ring) = self.rings.get(r.id as usize).filter(|g| g.len > 0) else {
            return;
        };
        let acc = if acc > 0.0 { acc } else { f64::INFINITY };
        // Back to the capture time (the filter's prediction is linear, clamped to 0.5 s).
        let tc = r.last_seen.min(r_time);
        let back = (r_time - tc).clamp(0.0, 0.5);
        let mut pos = r.pos - r.vel * back;
        let mut angle = r.orientation - r.angular_vel * back;
        let (start, end) = (tc - delay, now);
        if end <= start {
            return;
        }
        // The drive's velocity at the capture, and what it aims at before the first command
        // of the window: the filtered velocity.
        let mut vel = r.vel;
        let (mut target, mut angular) = (r.vel, r.angular_vel);
        let mut t = start;
        for k in 0..ring.len {
            let s = ring.get(k);
            if s.t > t {
                let until = s.t.min(end);
                drive(&mut pos, &mut vel, target, until - t, acc);
                angle += angular * (until - t);
                t = until;
            }
            if s.t > end {
                break;
            }
            target = s.vel;
            angular = s.angular;
        }
        drive(&mut pos, &mut vel, target, end - t, acc);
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

/// Advances `pos` and `vel` by `dt` (s) while the velocity moves straight towards `target`
/// at `acc` (m/s^2, may be infinite) until it gets there: with `tau = |target - vel| / acc`,
/// `pos += (vel + target) / 2 * tau + target * (dt - tau)` when `tau <= dt`, else the
/// velocity after `dt` and the mean of both.
fn drive(pos: &mut DVec2, vel: &mut DVec2, target: DVec2, dt: f64, acc: f64) {
    if acc == f64::INFINITY {
        // At once, also for a command that takes effect just now.
        *pos += target * dt.max(0.0);
        *vel = target;
        return;
    }
    if dt <= 0.0 {
        return;
    }
    let dv = target - *vel;
    let gap = dv.length();
    if gap <= acc * dt {
        let tau = if gap > 0.0 { gap / acc } else { 0.0 };
        *pos += (*vel + target) * (0.5 * tau) + target * (dt - tau);
        *vel = target;
    } else {
        let v1 = *vel + dv * (acc * dt / gap);
        *pos += (*vel + v1) * (0.5 * dt);
        *vel = v1;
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
        h.predict(&mut r, 1.02, 1.0, (0.02, f64::INFINITY));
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
        h.predict(&mut r, 1.02, 1.0, (0.02, f64::INFINITY));
        // [0.94, 0.98] at 0.5 m/s from x(0.96) = 0: 0.02 m; then standing.
        assert!((r.pos.x - 0.02).abs() < 1e-12, "{:?}", r.pos);
        assert_eq!(r.vel, DVec2::ZERO);
    }

    proptest::proptest! {
        /// Against the model integrated here in 10 us steps: over robot time from the
        /// capture to `now + d`, the drive aims at the command sent `d` earlier (before any:
        /// the filtered velocity) and moves its velocity towards it by at most `acc` per
        /// second.
        #[test]
        fn a_bounded_drive_is_integrated_in_closed_form(
            v0 in (-3.0f64..3.0, -3.0f64..3.0),
            cmds in proptest::collection::vec((0.0f64..0.08, -3.0f64..3.0, -3.0f64..3.0), 0..6),
            acc in 1.0f64..20.0,
            delay in 0.0f64..0.04,
        ) {
            let (tc, now) = (1.0, 1.04);
            let mut sent: Vec<Sent> = cmds
                .iter()
                .map(|&(dt, x, y)| Sent { t: tc - 0.04 + dt, vel: DVec2::new(x, y), angular: 0.0 })
                .collect();
            sent.sort_by(|a, b| a.t.total_cmp(&b.t));
            // One command long before, so that the ring is never empty.
            let first = Sent { t: 0.0, vel: DVec2::new(v0.0, v0.1), angular: 0.0 };
            let mut h0 = CommandHistory::default();
            h0.record(3, first);
            sent.iter().for_each(|&c| h0.record(3, c));
            let start = robot(DVec2::new(0.5, -0.2), DVec2::new(v0.0, v0.1), tc);
            let mut r = start;
            h0.predict(&mut r, tc, now, (delay, acc));
            // Independent: small steps of the model.
            let steps = 40_000;
            let step = (now + delay - tc) / steps as f64;
            let (mut p, mut v) = (start.pos, start.vel);
            for i in 0..steps {
                let tau = tc + (i as f64 + 0.5) * step;
                let target = sent
                    .iter()
                    .rev()
                    .find(|c| c.t + delay <= tau)
                    .map_or(start.vel, |c| c.vel);
                let dv = target - v;
                let v1 = v + dv.clamp_length_max(acc * step);
                p += (v + v1) * (0.5 * step);
                v = v1;
            }
            proptest::prop_assert!((r.pos - p).length() < 1e-3, "{:?} vs {:?}", r.pos, p);
            proptest::prop_assert!((r.vel - v).length() < 1e-2, "{:?} vs {:?}", r.vel, v);
        }
    }

    #[test]
    fn a_braking_robot_slides_on_at_the_drive_acceleration() {
        // At 2.5 m/s along x when captured at 1.0 s; a stop sent at 0.98 s (driving from
        // 1.0 s); predicted to 1.04 + 0.02 s: 0.06 s of braking at 6 m/s^2.
        let mut h = CommandHistory::default();
        h.record(
            3,
            Sent {
                t: 0.5,
                vel: DVec2::new(2.5, 0.0),
                angular: 0.0,
            },
        );
        h.record(
            3,
            Sent {
                t: 0.98,
                vel: DVec2::ZERO,
                angular: 0.0,
            },
        );
        let mut r = robot(DVec2::ZERO, DVec2::new(2.5, 0.0), 1.0);
        h.predict(&mut r, 1.0, 1.04, (0.02, 6.0));
        let (v, x) = (2.5 - 6.0 * 0.06, 2.5 * 0.06 - 0.5 * 6.0 * 0.06 * 0.06);
        assert!(
            (r.vel.x - v).abs() < 1e-12 && (r.pos.x - x).abs() < 1e-12,
            "{r:?}"
        );
        // At once (the old model) it would stand where the stop took effect.
        let mut r = robot(DVec2::ZERO, DVec2::new(2.5, 0.0), 1.0);
        h.predict(&mut r, 1.0, 1.04, (0.02, f64::INFINITY));
        assert_eq!(r.vel, DVec2::ZERO);
        assert!(r.pos.x.abs() < 1e-12);
    }

    #[test]
    fn without_commands_nothing_changes_and_the_ring_keeps_the_newest() {
        let mut h = CommandHistory::default();
        let mut r = robot(DVec2::new(1.0, 2.0), DVec2::new(0.3, 0.0), 0.5);
        let before = r;
        h.predict(&mut r, 0.6, 0.58, (0.02, 6.0));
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
