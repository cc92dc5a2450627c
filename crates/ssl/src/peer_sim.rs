//! A compact simulator that plays the role of grSim or the ER-Force simulator on the network:
//! robots take local or global velocity commands (simulation protocol or grSim's legacy
//! packets), change speed with bounded acceleration and stop when commands stop arriving
//! (watchdog); the ball rolls on the two-phase [`BallModel`]; robot-robot contacts are
//! detected, separated and counted. Vision is published as SSL-Vision wrapper packets, one per
//! camera per frame, with optional Gaussian noise, and geometry once a second.

use crate::proto;
use crate::wire::{geometry_to_proto, Motion, RobotCmd, SimControl};
use glam::DVec2;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use sslplan_trajectory::wrap_angle;
use sslplan_world::{BallModel, Division, Field, RobotId, Team, BALL_RADIUS, ROBOT_RADIUS};

/// Relative normal speed (m/s) above which a robot-robot contact counts as a bot crash (the
/// SSL rules' crash threshold).
pub const CRASH_SPEED: f64 = sslplan_world::rules::BOT_CRASH_SPEED;

/// Physics and vision parameters of the peer simulator (SI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PeerSimConfig {
    /// Division (field size and default team size).
    pub division: Division,
    /// Robots per team.
    pub robots_per_team: u32,
    /// Robot acceleration limit (m/s^2).
    pub acc_max: f64,
    /// Robot speed limit (m/s).
    pub vel_max: f64,
    /// Robot angular acceleration limit (rad/s^2).
    pub angular_acc_max: f64,
    /// Robot angular speed limit (rad/s).
    pub angular_vel_max: f64,
    /// A robot without a command for this long brakes to a stop (s).
    pub watchdog: f64,
    /// Number of cameras: 1, 2 (halves) or 4 (quadrants).
    pub cameras: u32,
    /// How far the camera areas overlap (m).
    pub camera_overlap: f64,
    /// Standard deviation of the position noise of detections (m).
    pub noise_pos: f64,
    /// Standard deviation of the orientation noise (rad).
    pub noise_angle: f64,
    /// Seed of the noise.
    pub seed: u64,
    /// The ball model.
    pub ball: BallModel,
}

impl PeerSimConfig {
    /// Defaults for a division: 11 robots (A) or 6 (B), 4 cameras (A) or 2 (B), 2 mm noise.
    pub fn new(division: Division) -> Self {
        PeerSimConfig {
            division,
            robots_per_team: match division {
                Division::DivisionA => 11,
                Division::DivisionB => 6,
            },
            acc_max: 6.0,
            vel_max: 4.0,
            angular_acc_max: 60.0,
            angular_vel_max: 15.0,
            watchdog: 0.1,
            cameras: match division {
                Division::DivisionA => 4,
                Division::DivisionB => 2,
            },
            camera_overlap: 0.2,
            noise_pos: 0.002,
            noise_angle: 0.01,
            seed: 1,
            ball: BallModel::default(),
        }
    }
}

/// One simulated robot (SI, field frame).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimRobot {
    /// Team.
    pub team: Team,
    /// Id.
    pub id: RobotId,
    /// Position (m).
    pub pos: DVec2,
    /// Velocity (m/s).
    pub vel: DVec2,
    /// Orientation (rad).
    pub orientation: f64,
    /// Angular velocity (rad/s).
    pub angular: f64,
    /// The last motion command and when it arrived (sim time, s).
    pub command: Option<(Motion, f64)>,
    /// On the field.
    pub present: bool,
}

/// One robot-robot contact as it began.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct ContactEvent {
    /// Simulated time (s).
    pub time: f64,
    /// The two robots.
    pub robots: [(Team, RobotId); 2],
    /// Relative normal speed at the start of the contact (m/s).
    pub closing_speed: f64,
}

/// Most contact events kept in [`PeerSim::contact_log`].
pub const MAX_CONTACT_LOG: usize = 256;

/// Contact counters.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize)]
pub struct ContactStats {
    /// Robot pairs that came into contact (counted once per contact).
    pub contacts: u64,
    /// Of those, with relative normal speed above [`CRASH_SPEED`].
    pub crashes: u64,
}

/// The simulated world.
#[derive(Debug, Clone)]
pub struct PeerSim {
    cfg: PeerSimConfig,
    field: Field,
    /// Robots of both teams.
    pub robots: Vec<SimRobot>,
    /// Ball position (m); change it with [`PeerSim::set_ball`].
    pub ball_pos: DVec2,
    /// Ball velocity (m/s).
    pub ball_vel: DVec2,
    /// The ball's last free start (position, velocity, time): it rolls on the two-phase model
    /// from there until something touches it.
    ball_kick: (DVec2, DVec2, f64),
    /// Simulated time since start (s).
    pub time: f64,
    /// Speed factor of simulated time against wall-clock time.
    pub speed: f64,
    in_contact: Vec<(usize, usize)>,
    stats: ContactStats,
    /// The first [`MAX_CONTACT_LOG`] contacts.
    pub contact_log: Vec<ContactEvent>,
    rng: ChaCha8Rng,
    frame_number: u32,
}

/// The kick-off formation: robot `i` of `n` on its own half (blue on negative x), in rows.
pub fn kickoff_position(field: &Field, team: Team, i: u32, n: u32) -> DVec2 {
    let half = field.length / 2.0;
    let rows = n.div_ceil(4).max(1);
    let row = i / 4;
    let col = i % 4;
    let in_row = (n - row * 4).min(4);
    // Rows between 0.8 m from the center line and the defense area.
    let x = -(0.8 + (half - 2.2) * f64::from(row + 1) / f64::from(rows + 1));
    let y = (f64::from(col) - f64::from(in_row - 1) / 2.0) * (field.width / 5.0);
    let p = DVec2::new(x, y);
    match team {
        Team::Blue => p,
        Team::Yellow => -p,
    }
}

impl PeerSim {
    /// The simulator with `cfg.robots_per_team` robots per team in kick-off formation and the
    /// ball at the center.
    pub fn new(cfg: PeerSimConfig) -> Self {
        let field = Field::of(cfg.division);
        let n = cfg.robots_per_team.min(16);
        let mut robots = Vec::new();
        for team in [Team::Blue, Team::Yellow] {
            for i in 0..n {
                robots.push(SimRobot {
                    team,
                    id: i,
                    pos: kickoff_position(&field, team, i, n),
                    vel: DVec2::ZERO,
                    orientation: if team == Team::Blue {
                        0.0
                    } else {
                        std::f64::consts::PI
                    },
                    angular: 0.0,
                    command: None,
                    present: true,
                });
            }
        }
        PeerSim {
            cfg,
            field,
            robots,
            ball_pos: DVec2::ZERO,
            ball_vel: DVec2::ZERO,
            ball_kick: (DVec2::ZERO, DVec2::ZERO, 0.0),
            time: 0.0,
            speed: 1.0,
            in_contact: Vec::new(),
            stats: ContactStats::default(),
            contact_log: Vec::new(),
            rng: ChaCha8Rng::seed_from_u64(cfg.seed),
            frame_number: 0,
        }
    }

    /// The field.
    pub fn field(&self) -> &Field {
        &self.field
    }

    /// The configuration.
    pub fn config(&self) -> &PeerSimConfig {
        &self.cfg
    }

    /// Contact counters so far.
    pub fn contact_stats(&self) -> ContactStats {
        self.stats
    }

    /// Applies robot commands of `team`; unknown ids are ignored. Returns how many applied.
    pub fn apply_commands(&mut self, team: Team, cmds: &[RobotCmd]) -> usize {
        let mut n = 0;
        for c in cmds {
            if let Some(r) = self
                .robots
                .iter_mut()
                .find(|r| r.team == team && r.id == c.id)
            {
                if let Some(m) = c.motion {
                    r.command = Some((m, self.time));
                    n += 1;
                }
            }
        }
        n
    }

    /// Applies a simulator control command (teleports, simulation speed).
    pub fn apply_control(&mut self, c: &SimControl) {
        if let Some(b) = c.ball {
            let pos = b.pos.unwrap_or(self.ball_pos);
            let vel = b.vel.unwrap_or(if b.pos.is_some() {
                DVec2::ZERO
            } else {
                self.ball_vel
            });
            self.set_ball(pos, vel);
        }
        for t in &c.robots {
            let idx = self
                .robots
                .iter()
                .position(|r| r.team == t.team && r.id == t.id);
            let idx = match idx {
                Some(i) => i,
                None => {
                    self.robots.push(SimRobot {
                        team: t.team,
                        id: t.id,
                        pos: DVec2::ZERO,
                        vel: DVec2::ZERO,
                        orientation: 0.0,
                        angular: 0.0,
                        command: None,
                        present: false,
                    });
                    self.robots.len() - 1
                }
            };
            let r = &mut self.robots[idx];
            if let Some(p) = t.pos {
                r.pos = p;
                r.vel = DVec2::ZERO;
                r.present = true;
            }
            if let Some(o) = t.orientation {
                r.orientation = wrap_angle(o);
            }
            if let Some(v) = t.vel {
                r.vel = v;
            }
            if let Some(w) = t.angular {
                r.angular = w;
            }
            if let Some(p) = t.present {
                r.present = p;
            }
        }
        if let Some(s) = c.simulation_speed {
            self.speed = s;
        }
    }

    /// Advances the simulation by `dt` simulated seconds.
    pub fn step(&mut self, dt: f64) {
        if !(dt.is_finite() && dt > 0.0) {
            return;
        }
        let cfg = self.cfg;
        for r in self.robots.iter_mut().filter(|r| r.present) {
            let (target_vel, target_w) = match r.command {
                Some((m, t)) if self.time - t <= cfg.watchdog => {
                    m.to_global(r.orientation).unwrap_or((DVec2::ZERO, 0.0))
                }
                _ => (DVec2::ZERO, 0.0),
            };
            let target_vel = target_vel.clamp_length_max(cfg.vel_max);
            let target_w = target_w.clamp(-cfg.angular_vel_max, cfg.angular_vel_max);
            // Bounded acceleration towards the commanded velocity.
            let dv = (target_vel - r.vel).clamp_length_max(cfg.acc_max * dt);
            let v_new = r.vel + dv;
            r.pos += 0.5 * (r.vel + v_new) * dt;
            r.vel = v_new;
            let dw =
                (target_w - r.angular).clamp(-cfg.angular_acc_max * dt, cfg.angular_acc_max * dt);
            let w_new = r.angular + dw;
            r.orientation = wrap_angle(r.orientation + 0.5 * (r.angular + w_new) * dt);
            r.angular = w_new;
            // Boundary walls.
            let wall = self.field.boundary().grown(-ROBOT_RADIUS);
            if !wall.contains(r.pos) {
                r.pos = wall.clamp(r.pos);
                r.vel = DVec2::ZERO;
            }
        }
        self.robot_contacts();
        self.step_ball(dt);
        self.time += dt;
    }

    fn robot_contacts(&mut self) {
        let mut now = Vec::new();
        let n = self.robots.len();
        for i in 0..n {
            for j in i + 1..n {
                let (a, b) = (self.robots[i], self.robots[j]);
                if !(a.present && b.present) {
                    continue;
                }
                let d = b.pos - a.pos;
                let dist = d.length();
                if dist >= 2.0 * ROBOT_RADIUS {
                    continue;
                }
                let normal = if dist > 1e-9 { d / dist } else { DVec2::X };
                let closing = (a.vel - b.vel).dot(normal);
                if !self.in_contact.contains(&(i, j)) {
                    self.stats.contacts += 1;
                    if self.contact_log.len() < MAX_CONTACT_LOG {
                        self.contact_log.push(ContactEvent {
                            time: self.time,
                            robots: [(a.team, a.id), (b.team, b.id)],
                            closing_speed: closing,
                        });
                    }
                    if closing > CRASH_SPEED {
                        self.stats.crashes += 1;
                    }
                }
                now.push((i, j));
                // Separate and remove the closing velocity (inelastic).
                let push = 0.5 * (2.0 * ROBOT_RADIUS - dist) * normal;
                self.robots[i].pos -= push;
                self.robots[j].pos += push;
                if closing > 0.0 {
                    self.robots[i].vel -= 0.5 * closing * normal;
                    self.robots[j].vel += 0.5 * closing * normal;
                }
            }
        }
        self.in_contact = now;
    }

    /// Puts the ball at `pos` with velocity `vel` (m, m/s), starting a new free roll.
    pub fn set_ball(&mut self, pos: DVec2, vel: DVec2) {
        self.ball_pos = pos;
        self.ball_vel = vel;
        self.ball_kick = (pos, vel, self.time);
    }

    fn step_ball(&mut self, dt: f64) {
        let t_end = self.time + dt;
        let (p0, v0, t0) = self.ball_kick;
        let traj = self.cfg.ball.trajectory(p0, v0);
        self.ball_pos = traj.position(t_end - t0);
        self.ball_vel = traj.velocity(t_end - t0);
        let free = (self.ball_pos, self.ball_vel);
        // Robots push the ball (robots are heavy: the ball takes their normal velocity).
        for r in self.robots.iter().filter(|r| r.present) {
            let d = self.ball_pos - r.pos;
            let dist = d.length();
            let min = ROBOT_RADIUS + BALL_RADIUS;
            if dist < min {
                let n = if dist > 1e-9 { d / dist } else { DVec2::X };
                self.ball_pos = r.pos + n * min;
                let rel = (self.ball_vel - r.vel).dot(n);
                if rel < 0.0 {
                    self.ball_vel -= 1.5 * rel * n;
                }
            }
        }
        // Walls reflect.
        let wall = self.field.boundary().grown(-BALL_RADIUS);
        if self.ball_pos.x < wall.min.x || self.ball_pos.x > wall.max.x {
            self.ball_vel.x *= -0.5;
        }
        if self.ball_pos.y < wall.min.y || self.ball_pos.y > wall.max.y {
            self.ball_vel.y *= -0.5;
        }
        self.ball_pos = wall.clamp(self.ball_pos);
        if (self.ball_pos, self.ball_vel) != free {
            // Touched: a new free roll from here.
            self.ball_kick = (self.ball_pos, self.ball_vel, t_end);
        }
    }

    /// The area (m) camera `cam` sees, overlap included.
    pub fn camera_area(&self, cam: u32) -> sslplan_world::Rect {
        let b = self.field.boundary();
        let half = self.cfg.camera_overlap / 2.0;
        let c = b.center();
        let (min, max) = match self.cfg.cameras {
            2 => {
                if cam == 0 {
                    (b.min, DVec2::new(c.x + half, b.max.y))
                } else {
                    (DVec2::new(c.x - half, b.min.y), b.max)
                }
            }
            4 => {
                let (lx, ly) = (cam % 2 == 0, cam < 2);
                let x = if lx {
                    (b.min.x, c.x + half)
                } else {
                    (c.x - half, b.max.x)
                };
                let y = if ly {
                    (b.min.y, c.y + half)
                } else {
                    (c.y - half, b.max.y)
                };
                (DVec2::new(x.0, y.0), DVec2::new(x.1, y.1))
            }
            _ => (b.min, b.max),
        };
        sslplan_world::Rect { min, max }
    }

    fn gauss(&mut self) -> f64 {
        sslplan_world::noise::standard_normal(&mut self.rng)
    }

    /// One wrapper packet per camera for the current state (millimetres on the wire),
    /// `t_capture` = simulated time, as grSim does. `t_sent` is set by the caller.
    pub fn detection_packets(&mut self) -> Vec<proto::SslWrapperPacket> {
        let cameras = match self.cfg.cameras {
            2 | 4 => self.cfg.cameras,
            _ => 1,
        };
        let mut out = Vec::with_capacity(cameras as usize);
        self.frame_number = self.frame_number.wrapping_add(1);
        for cam in 0..cameras {
            let area = self.camera_area(cam);
            let mut frame = proto::SslDetectionFrame {
                frame_number: self.frame_number,
                t_capture: self.time,
                t_sent: self.time,
                t_capture_camera: None,
                camera_id: cam,
                ..Default::default()
            };
            let (sp, sa) = (self.cfg.noise_pos, self.cfg.noise_angle);
            if area.contains(self.ball_pos) {
                let p = self.ball_pos + sp * DVec2::new(self.gauss(), self.gauss());
                frame.balls.push(proto::SslDetectionBall {
                    confidence: 0.9,
                    area: Some(100),
                    x: (p.x * 1000.0) as f32,
                    y: (p.y * 1000.0) as f32,
                    z: Some(0.0),
                    pixel_x: 0.0,
                    pixel_y: 0.0,
                });
            }
            for k in 0..self.robots.len() {
                let r = self.robots[k];
                if !r.present || !area.contains(r.pos) {
                    continue;
                }
                let p = r.pos + sp * DVec2::new(self.gauss(), self.gauss());
                let o = wrap_angle(r.orientation + sa * self.gauss());
                let d = proto::SslDetectionRobot {
                    confidence: 0.9,
                    robot_id: Some(r.id),
                    x: (p.x * 1000.0) as f32,
                    y: (p.y * 1000.0) as f32,
                    orientation: Some(o as f32),
                    pixel_x: 0.0,
                    pixel_y: 0.0,
                    height: Some(150.0),
                };
                match r.team {
                    Team::Blue => frame.robots_blue.push(d),
                    Team::Yellow => frame.robots_yellow.push(d),
                }
            }
            out.push(proto::SslWrapperPacket {
                detection: Some(frame),
                geometry: None,
                source: Some(proto::SslSource::Other as i32),
            });
        }
        out
    }

    /// A wrapper packet with the geometry only.
    pub fn geometry_packet(&self) -> proto::SslWrapperPacket {
        proto::SslWrapperPacket {
            detection: None,
            geometry: Some(geometry_to_proto(&self.field, &self.cfg.ball)),
            source: Some(proto::SslSource::Other as i32),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::wire::decode_vision;
    use prost::Message;

    fn sim() -> PeerSim {
        let mut c = PeerSimConfig::new(Division::DivisionB);
        c.noise_pos = 0.0;
        c.noise_angle = 0.0;
        PeerSim::new(c)
    }

    #[test]
    fn kickoff_formation_is_on_own_half_without_overlap() {
        for div in [Division::DivisionA, Division::DivisionB] {
            let s = PeerSim::new(PeerSimConfig::new(div));
            let n = s.robots.len();
            assert_eq!(n, 2 * PeerSimConfig::new(div).robots_per_team as usize);
            for r in &s.robots {
                let own_half = match r.team {
                    Team::Blue => r.pos.x < -0.5,
                    Team::Yellow => r.pos.x > 0.5,
                };
                assert!(
                    own_half && s.field().playing_area().contains(r.pos),
                    "{r:?}"
                );
            }
            for i in 0..n {
                for j in i + 1..n {
                    assert!((s.robots[i].pos - s.robots[j].pos).length() > 4.0 * ROBOT_RADIUS);
                }
            }
        }
    }

    #[test]
    fn bounded_acceleration_and_watchdog() {
        let mut s = sim();
        let start = s.robots[0].pos;
        let cmd = RobotCmd::moving(
            0,
            Motion::Global {
                vel: DVec2::new(0.0, 2.0),
                angular: 0.0,
            },
        );
        // 0.2 s of acceleration at 6 m/s^2 towards 2 m/s: 1.2 m/s, 0.12 m.
        for _ in 0..200 {
            s.apply_commands(Team::Blue, &[cmd]);
            s.step(0.001);
        }
        let r = s.robots[0];
        assert!((r.vel.y - 1.2).abs() < 1e-9, "{:?}", r.vel);
        assert!((r.pos.y - start.y - 0.12).abs() < 1e-6);
        // Commands stop: after the 0.1 s watchdog the robot brakes at 6 m/s^2 to rest.
        for _ in 0..600 {
            s.step(0.001);
        }
        assert!(s.robots[0].vel.length() < 1e-9);
        // During the 0.1 s watchdog it still accelerates (to 1.8 m/s, 0.15 m), then brakes at
        // 6 m/s^2 (1.8^2 / 12 = 0.27 m); one 1 ms step of slack.
        let moved = s.robots[0].pos.y - start.y;
        assert!((moved - 0.12 - 0.15 - 0.27).abs() < 5e-3, "{moved}");
    }

    #[test]
    fn local_command_drives_in_the_robot_frame() {
        let mut s = sim();
        // Yellow robots face pi: forward is -x.
        let k = s
            .robots
            .iter()
            .position(|r| r.team == Team::Yellow)
            .unwrap();
        let id = s.robots[k].id;
        let cmd = RobotCmd::moving(
            id,
            Motion::Local {
                forward: 1.0,
                left: 0.0,
                angular: 0.0,
            },
        );
        for _ in 0..100 {
            s.apply_commands(Team::Yellow, &[cmd]);
            s.step(0.01);
        }
        assert!((s.robots[k].vel - DVec2::new(-1.0, 0.0)).length() < 1e-6);
    }

    #[test]
    fn head_on_collision_is_a_crash_and_robots_do_not_overlap() {
        let mut s = sim();
        let ctl = SimControl {
            robots: vec![
                crate::wire::TeleportRobot {
                    team: Team::Blue,
                    id: 0,
                    pos: Some(DVec2::new(-0.5, 0.0)),
                    orientation: Some(0.0),
                    vel: None,
                    angular: None,
                    present: None,
                },
                crate::wire::TeleportRobot {
                    team: Team::Yellow,
                    id: 0,
                    pos: Some(DVec2::new(0.5, 0.0)),
                    orientation: Some(0.0),
                    vel: None,
                    angular: None,
                    present: None,
                },
            ],
            ..Default::default()
        };
        s.apply_control(&ctl);
        s.set_ball(DVec2::new(0.0, 2.0), DVec2::ZERO);
        let go = |v: f64| {
            RobotCmd::moving(
                0,
                Motion::Global {
                    vel: DVec2::new(v, 0.0),
                    angular: 0.0,
                },
            )
        };
        for _ in 0..300 {
            s.apply_commands(Team::Blue, &[go(1.5)]);
            s.apply_commands(Team::Yellow, &[go(-1.5)]);
            s.step(0.002);
            let d = (s.robots[0].pos
                - s.robots
                    .iter()
                    .find(|r| r.team == Team::Yellow && r.id == 0)
                    .unwrap()
                    .pos)
                .length();
            assert!(d > 2.0 * ROBOT_RADIUS - 0.02);
        }
        let st = s.contact_stats();
        assert_eq!(st.contacts, 1);
        assert_eq!(st.crashes, 1, "closing speed 3 m/s > 1.5");
    }

    #[test]
    fn ball_rolls_on_the_two_phase_model() {
        let mut s = sim();
        s.set_ball(DVec2::new(0.0, 1.0), DVec2::new(2.0, 0.0));
        for _ in 0..100 {
            s.step(0.01);
        }
        // Independent check: slide from 2 to 10/7 m/s at 3.6 m/s^2 takes 0.1587 s and covers
        // (4 - 100/49)/7.2 m; then rolling at 0.4 m/s^2 for the rest of the second.
        let vs = 2.0 * 5.0 / 7.0;
        let ts = (2.0 - vs) / 3.6;
        let tr = 1.0 - ts;
        let x = (4.0 - vs * vs) / 7.2 + vs * tr - 0.2 * tr * tr;
        assert!((s.ball_pos.x - x).abs() < 1e-6, "{} vs {x}", s.ball_pos.x);
    }

    #[test]
    fn vision_packets_decode_to_the_true_state_and_cameras_overlap() {
        let mut c = PeerSimConfig::new(Division::DivisionA);
        c.noise_pos = 0.0;
        c.noise_angle = 0.0;
        let mut s = PeerSim::new(c);
        // A robot on the center line is seen by two cameras (overlap).
        s.robots[0].pos = DVec2::new(0.05, 2.0);
        let packets = s.detection_packets();
        assert_eq!(packets.len(), 4);
        let mut seen = 0;
        let mut robots = 0;
        for p in &packets {
            let d = decode_vision(&p.encode_to_vec())
                .unwrap()
                .detection
                .unwrap();
            robots += d.robots.len();
            for r in &d.robots {
                if r.team == Team::Blue && r.id == 0 {
                    seen += 1;
                    assert!((r.pos - DVec2::new(0.05, 2.0)).length() < 1e-3);
                }
            }
        }
        assert_eq!(seen, 2);
        assert!(robots >= s.robots.len());
        let g = decode_vision(&s.geometry_packet().encode_to_vec()).unwrap();
        assert_eq!(g.geometry.unwrap().field, Field::DIVISION_A);
    }
}
