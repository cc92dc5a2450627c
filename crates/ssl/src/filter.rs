//! The vision filter: merges the detections of all cameras into one world state, with a
//! Kalman filter per robot (x, y, orientation, each with its velocity) and for the ball.
//!
//! Each detection is applied at its own capture time, so overlapping cameras and frames that
//! arrive out of order merge naturally. A detection whose innovation is beyond the gate is
//! rejected as an outlier; a track that keeps being contradicted is re-initialised (a robot
//! put somewhere else by hand); a track that is not seen is predicted for a while (dropouts,
//! robots hidden or leaving the field) and removed after [`FilterParams::track_timeout`].
//!
//! Cameras that disagree by a constant offset are reconciled by a per-camera bias estimated
//! online where they overlap ([`cameras`]): every detection is corrected by its camera's
//! bias before it reaches a track, so a robot on the seam does not jump between the
//! cameras' readings.

use crate::wire::{DetectionFrame, RobotDetection};
pub use cameras::CameraBiases;
use cameras::LastSeen;
use glam::DVec2;
use sslplan_trajectory::wrap_angle;
use sslplan_world::{RobotId, Team};

/// Filter parameters (SI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FilterParams {
    /// Robot position measurement noise, standard deviation (m).
    pub robot_pos_sigma: f64,
    /// Robot orientation measurement noise, standard deviation (rad).
    pub robot_angle_sigma: f64,
    /// Robot acceleration noise density (m^2/s^3): how fast the velocity may change.
    pub robot_acc_noise: f64,
    /// Robot angular acceleration noise density (rad^2/s^3).
    pub robot_angular_acc_noise: f64,
    /// Ball position measurement noise (m).
    pub ball_pos_sigma: f64,
    /// Ball acceleration noise density (m^2/s^3); kicks beyond the gate restart the track.
    pub ball_acc_noise: f64,
    /// Innovation gate for robots (m): detections further from the prediction are outliers.
    pub robot_gate: f64,
    /// Innovation gate for the ball (m).
    pub ball_gate: f64,
    /// After this many consecutive outliers a track restarts at the new detections.
    pub reinit_after: u32,
    /// A track not seen for this long is removed (s).
    pub track_timeout: f64,
    /// A track is reported only after this many accepted detections.
    pub min_detections: u32,
    /// Detections below this confidence are ignored.
    pub min_confidence: f64,
    /// Averaging window (samples) of the per-camera bias estimate ([`cameras`]); 0 turns the
    /// camera correction off (every camera taken as it is).
    pub camera_bias_window: u32,
}

impl Default for FilterParams {
    fn default() -> Self {
        FilterParams {
            robot_pos_sigma: 0.005,
            robot_angle_sigma: 0.02,
            robot_acc_noise: 2.0,
            robot_angular_acc_noise: 200.0,
            ball_pos_sigma: 0.005,
            ball_acc_noise: 10.0,
            robot_gate: 0.3,
            ball_gate: 1.0,
            reinit_after: 6,
            track_timeout: 1.0,
            min_detections: 2,
            min_confidence: 0.1,
            camera_bias_window: 500,
        }
    }
}

/// A constant-velocity Kalman filter on one axis: state (position, velocity), white
/// acceleration noise of density `q`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Kf1 {
    /// Position.
    pub p: f64,
    /// Velocity.
    pub v: f64,
    /// Covariance [[pp, pv], [pv, vv]].
    pub cov: [f64; 3],
}

impl Kf1 {
    /// Starts at `p` at rest with variance `var_p` on the position and `var_v` on the velocity.
    pub fn new(p: f64, var_p: f64, var_v: f64) -> Self {
        Kf1 {
            p,
            v: 0.0,
            cov: [var_p, 0.0, var_v],
        }
    }

    /// Predicts `dt` seconds ahead: x = F x, P = F P F' + Q with F = [[1, dt], [0, 1]] and
    /// Q = q [[dt^3/3, dt^2/2], [dt^2/2, dt]].
    pub fn predict(&mut self, dt: f64, q: f64) {
        if dt <= 0.0 {
            return;
        }
        let [pp, pv, vv] = self.cov;
        self.p += self.v * dt;
        let npp = pp + 2.0 * dt * pv + dt * dt * vv + q * dt * dt * dt / 3.0;
        let npv = pv + dt * vv + q * dt * dt / 2.0;
        let nvv = vv + q * dt;
        self.cov = [npp, npv, nvv];
    }

    /// The innovation variance of a position measurement with variance `r`.
    pub fn innovation_var(&self, r: f64) -> f64 {
        self.cov[0] + r
    }

    /// Updates with innovation `y` (measurement minus predicted position), variance `r`.
    pub fn update_innovation(&mut self, y: f64, r: f64) {
        let [pp, pv, vv] = self.cov;
        let s = pp + r;
        let (kp, kv) = (pp / s, pv / s);
        self.p += kp * y;
        self.v += kv * y;
        self.cov = [(1.0 - kp) * pp, (1.0 - kp) * pv, vv - kv * pv];
    }

    /// State `dt` seconds ahead without changing the filter.
    pub fn extrapolate(&self, dt: f64) -> (f64, f64) {
        (self.p + self.v * dt.max(0.0), self.v)
    }
}

#[derive(Debug, Clone, Copy)]
struct RobotTrack {
    team: Team,
    id: RobotId,
    x: Kf1,
    y: Kf1,
    /// Orientation, unwrapped; innovations are wrapped.
    a: Kf1,
    t: f64,
    last_seen: f64,
    detections: u32,
    outliers: u32,
    /// The last raw detection per camera (for the camera biases).
    seen: LastSeen,
}

#[derive(Debug, Clone, Copy)]
struct BallTrack {
    x: Kf1,
    y: Kf1,
    t: f64,
    last_seen: f64,
    detections: u32,
    outliers: u32,
}

/// A filtered robot (SI).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct TrackedRobot {
    /// Team.
    pub team: Team,
    /// Id.
    pub id: RobotId,
    /// Position (m).
    #[serde(skip)]
    pub pos: DVec2,
    /// Velocity (m/s).
    #[serde(skip)]
    pub vel: DVec2,
    /// Orientation (rad, wrapped to (-pi, pi]).
    pub orientation: f64,
    /// Angular velocity (rad/s).
    pub angular_vel: f64,
    /// Capture time of the last accepted detection (s).
    pub last_seen: f64,
}

/// The filtered ball (SI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackedBall {
    /// Position (m).
    pub pos: DVec2,
    /// Velocity (m/s).
    pub vel: DVec2,
    /// Capture time of the last accepted detection (s).
    pub last_seen: f64,
}

/// The filtered world at one time (s, in the vision clock).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct WorldState {
    /// The time this state is predicted to (vision clock, s).
    pub time: f64,
    /// Robots of both teams, sorted by team (blue first) and id.
    pub robots: Vec<TrackedRobot>,
    /// The ball, if tracked.
    pub ball: Option<TrackedBall>,
}

impl WorldState {
    /// The robot of `team` with `id`, if tracked.
    pub fn robot(&self, team: Team, id: RobotId) -> Option<&TrackedRobot> {
        self.robots.iter().find(|r| r.team == team && r.id == id)
    }
}

/// Counters of what the filter did.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize)]
pub struct FilterStats {
    /// Detections applied to a track.
    pub accepted: u64,
    /// Detections rejected as outliers (beyond the gate).
    pub outliers: u64,
    /// Detections ignored (low confidence, too old).
    pub ignored: u64,
    /// Tracks restarted after repeated outliers.
    pub reinitialised: u64,
    /// Tracks removed after the timeout.
    pub timed_out: u64,
}

/// The vision filter of one match (both teams and the ball).
#[derive(Debug, Clone, Default)]
pub struct VisionFilter {
    params: FilterParams,
    robots: Vec<RobotTrack>,
    ball: Option<BallTrack>,
    stats: FilterStats,
    latest: f64,
    cameras: CameraBiases,
}

impl VisionFilter {
    /// A filter with the given parameters.
    pub fn new(params: FilterParams) -> Self {
        VisionFilter {
            params,
            ..Default::default()
        }
    }

    /// Counters.
    pub fn stats(&self) -> FilterStats {
        self.stats
    }

    /// The per-camera biases estimated so far.
    pub fn camera_biases(&self) -> &CameraBiases {
        &self.cameras
    }

    /// The newest capture time seen (s).
    pub fn latest_capture(&self) -> f64 {
        self.latest
    }

    /// Forgets everything (for example when the vision clock jumps back: a simulator restart).
    pub fn reset(&mut self) {
        self.robots.clear();
        self.ball = None;
        self.latest = 0.0;
        self.cameras = CameraBiases::default();
    }

    /// Applies one camera's detection frame.
    pub fn add_frame(&mut self, frame: &DetectionFrame) {
        let t = frame.t_capture;
        if self.latest > 0.0 && t < self.latest - 1.0 {
            // The clock went back by more than a second: a new source or a restart.
            self.reset();
        }
        self.latest = self.latest.max(t);
        for r in &frame.robots {
            self.add_robot(r, frame.camera_id, t);
        }
        self.add_balls(frame, t);
        self.expire(self.latest);
    }

    fn add_robot(&mut self, raw: &RobotDetection, camera: u32, t: f64) {
        let p = self.params;
        if raw.confidence < p.min_confidence || t < self.latest - 0.1 {
            self.stats.ignored += 1;
            return;
        }
        let r_pos = p.robot_pos_sigma * p.robot_pos_sigma;
        let r_ang = p.robot_angle_sigma * p.robot_angle_sigma;
        let Some(track) = self
            .robots
            .iter_mut()
            .find(|tr| tr.team == raw.team && tr.id == raw.id)
        else {
            self.cameras.learn(
                camera,
                raw.pos,
                t,
                DVec2::ZERO,
                &[None; cameras::MAX_CAMERAS],
                p.camera_bias_window,
            );
            let d = RobotDetection {
                pos: self.cameras.correct(camera, raw.pos),
                ..*raw
            };
            let mut track = new_robot_track(&d, t, r_pos, r_ang);
            cameras::record(&mut track.seen, camera, raw.pos, t);
            self.robots.push(track);
            self.robots.sort_by_key(|r| (r.team == Team::Yellow, r.id));
            self.stats.accepted += 1;
            return;
        };
        let velocity = DVec2::new(track.x.v, track.y.v);
        self.cameras.learn(
            camera,
            raw.pos,
            t,
            velocity,
            &track.seen,
            p.camera_bias_window,
        );
        if self.cameras.defer(camera, t, &track.seen) {
            cameras::record(&mut track.seen, camera, raw.pos, t);
            self.stats.ignored += 1;
            return;
        }
        let d = &RobotDetection {
            pos: self.cameras.correct(camera, raw.pos),
            ..*raw
        };
        let dt = t - track.t;
        let mut x = track.x;
        let mut y = track.y;
        x.predict(dt, p.robot_acc_noise);
        y.predict(dt, p.robot_acc_noise);
        let innovation = d.pos - DVec2::new(x.p, y.p);
        if innovation.length() > p.robot_gate {
            track.outliers += 1;
            self.stats.outliers += 1;
            if track.outliers >= p.reinit_after {
                *track = new_robot_track(d, t, r_pos, r_ang);
                cameras::record(&mut track.seen, camera, raw.pos, t);
                self.stats.reinitialised += 1;
            }
            return;
        }
        cameras::record(&mut track.seen, camera, raw.pos, t);
        x.update_innovation(innovation.x, r_pos);
        y.update_innovation(innovation.y, r_pos);
        let mut a = track.a;
        a.predict(dt, p.robot_angular_acc_noise);
        if let Some(o) = d.orientation {
            a.update_innovation(wrap_angle(o - a.p), r_ang);
            a.p = wrap_angle(a.p);
        }
        track.x = x;
        track.y = y;
        track.a = a;
        track.t = t.max(track.t);
        track.last_seen = t.max(track.last_seen);
        track.detections += 1;
        track.outliers = 0;
        self.stats.accepted += 1;
    }

    fn add_balls(&mut self, frame: &DetectionFrame, t: f64) {
        let p = self.params;
        let r = p.ball_pos_sigma * p.ball_pos_sigma;
        let cameras = self.cameras;
        let candidates = frame
            .balls
            .iter()
            .filter(|b| b.confidence >= p.min_confidence)
            .map(|b| crate::wire::BallDetection {
                pos: cameras.correct(frame.camera_id, b.pos),
                ..*b
            });
        let Some(track) = self.ball.as_mut() else {
            // Start on the most confident ball.
            if let Some(b) = candidates.max_by(|a, b| a.confidence.total_cmp(&b.confidence)) {
                self.ball = Some(BallTrack {
                    x: Kf1::new(b.pos.x, r, 1.0),
                    y: Kf1::new(b.pos.y, r, 1.0),
                    t,
                    last_seen: t,
                    detections: 1,
                    outliers: 0,
                });
                self.stats.accepted += 1;
            }
            return;
        };
        let dt = t - track.t;
        let mut x = track.x;
        let mut y = track.y;
        x.predict(dt, p.ball_acc_noise);
        y.predict(dt, p.ball_acc_noise);
        let pred = DVec2::new(x.p, y.p);
        // The detection closest to the prediction is the ball; the others are outliers.
        let mut best: Option<(f64, DVec2)> = None;
        let mut n = 0u64;
        for b in candidates {
            n += 1;
            let d = (b.pos - pred).length();
            if best.is_none_or(|(bd, _)| d < bd) {
                best = Some((d, b.pos));
            }
        }
        let Some((dist, pos)) = best else {
            return;
        };
        self.stats.outliers += n - 1;
        if dist > p.ball_gate {
            self.stats.outliers += 1;
            track.outliers += 1;
            if track.outliers >= p.reinit_after {
                *track = BallTrack {
                    x: Kf1::new(pos.x, r, 1.0),
                    y: Kf1::new(pos.y, r, 1.0),
                    t,
                    last_seen: t,
                    detections: 1,
                    outliers: 0,
                };
                self.stats.reinitialised += 1;
            }
            return;
        }
        x.update_innovation(pos.x - pred.x, r);
        y.update_innovation(pos.y - pred.y, r);
        track.x = x;
        track.y = y;
        track.t = t.max(track.t);
        track.last_seen = t.max(track.last_seen);
        track.detections += 1;
        track.outliers = 0;
        self.stats.accepted += 1;
    }

    /// Removes the tracks not seen for [`FilterParams::track_timeout`] before `now` (s), so
    /// tracks expire while no frames arrive.
    pub fn expire(&mut self, now: f64) {
        let timeout = self.params.track_timeout;
        let before = self.robots.len();
        self.robots.retain(|r| now - r.last_seen <= timeout);
        self.stats.timed_out += (before - self.robots.len()) as u64;
        if self.ball.is_some_and(|b| now - b.last_seen > timeout) {
            self.ball = None;
            self.stats.timed_out += 1;
        }
    }

    /// The world predicted to `time` (vision clock, s), into `out` (reused, no allocation
    /// once its capacity suffices).
    pub fn world_at(&self, time: f64, out: &mut WorldState) {
        out.time = time;
        out.robots.clear();
        let min = self.params.min_detections;
        for r in self.robots.iter().filter(|r| r.detections >= min) {
            let dt = (time - r.t).clamp(0.0, 0.5);
            let (px, vx) = r.x.extrapolate(dt);
            let (py, vy) = r.y.extrapolate(dt);
            let (pa, va) = r.a.extrapolate(dt);
            out.robots.push(TrackedRobot {
                team: r.team,
                id: r.id,
                pos: DVec2::new(px, py),
                vel: DVec2::new(vx, vy),
                orientation: wrap_angle(pa),
                angular_vel: va,
                last_seen: r.last_seen,
            });
        }
        out.ball = self.ball.filter(|b| b.detections >= min).map(|b| {
            let dt = (time - b.t).clamp(0.0, 0.5);
            let (px, vx) = b.x.extrapolate(dt);
            let (py, vy) = b.y.extrapolate(dt);
            TrackedBall {
                pos: DVec2::new(px, py),
                vel: DVec2::new(vx, vy),
                last_seen: b.last_seen,
            }
        });
    }
}

fn new_robot_track(d: &RobotDetection, t: f64, r_pos: f64, r_ang: f64) -> RobotTrack {
    RobotTrack {
        team: d.team,
        id: d.id,
        x: Kf1::new(d.pos.x, r_pos, 4.0),
        y: Kf1::new(d.pos.y, r_pos, 4.0),
        a: Kf1::new(d.orientation.unwrap_or(0.0), r_ang, 10.0),
        t,
        last_seen: t,
        detections: 1,
        outliers: 0,
        seen: [None; cameras::MAX_CAMERAS],
    }
}

pub mod cameras;
#[cfg(test)]
mod tests;
