//! The simulator ([`sslplan_sim::World`], [`sslplan_sim::vision`]) as a network peer in
//! the role of grSim or the ER-Force simulator: wire adaptation only. Robot commands of the
//! simulation protocol and grSim's legacy packets become the simulator's velocity commands
//! (lost at the realism profile's rate), simulator control becomes teleports, and the
//! simulated cameras' frames become SSL-Vision wrapper packets (millimetres on the wire),
//! geometry once a second.

use crate::proto;
use crate::wire::{geometry_to_proto, Motion, RobotCmd, SimControl};
use glam::DVec2;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use sslplan_sim::dynamics::{RobotDynamics, VelCommand};
use sslplan_sim::realism::Realism;
use sslplan_sim::vision::{CameraFrame, Vision};
pub use sslplan_sim::world::{
    kickoff_position, ContactEvent, ContactStats, SimRobot, World, MAX_CONTACT_LOG,
};
use sslplan_trajectory::wrap_angle;
use sslplan_world::{BallModel, Division, Field, Team};

pub use sslplan_sim::contact::CRASH_SPEED;

/// The simulated world and its cameras as `sim serve` runs them (SI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PeerSimConfig {
    /// Division (field size and default team size).
    pub division: Division,
    /// Robots per team.
    pub robots_per_team: u32,
    /// The robots' dynamics (the realism profile's response lag replaces its own).
    pub dynamics: RobotDynamics,
    /// Noise, cameras, losses and lag ([`Realism`]).
    pub realism: Realism,
    /// Seed of the noise and the losses.
    pub seed: u64,
    /// The ball model.
    pub ball: BallModel,
}

impl PeerSimConfig {
    /// Defaults for a division: 11 robots (A) or 6 (B), 4 cameras (A) or 2 (B) overlapping
    /// by 0.2 m, 2 mm position and 0.01 rad orientation noise, 100 Hz, nothing lost or
    /// delayed: the tests' world (`sim serve` sets its `--realism` profile, default
    /// `realistic`; see [`Realism`] for the named profiles).
    pub fn new(division: Division) -> Self {
        PeerSimConfig {
            division,
            robots_per_team: match division {
                Division::DivisionA => 11,
                Division::DivisionB => 6,
            },
            dynamics: RobotDynamics::default(),
            realism: Realism {
                robot_pos_sigma_m: 0.002,
                ball_pos_sigma_m: 0.002,
                robot_angle_sigma_rad: 0.01,
                cameras: match division {
                    Division::DivisionA => 4,
                    Division::DivisionB => 2,
                },
                camera_overlap_m: 0.2,
                ..Realism::IDEAL
            },
            seed: 1,
            ball: BallModel::default(),
        }
    }
}

/// The simulator on the wire; dereferences to its [`World`].
#[derive(Debug, Clone)]
pub struct PeerSim {
    cfg: PeerSimConfig,
    world: World,
    vision: Vision,
    frames: Vec<CameraFrame>,
    loss_rng: ChaCha8Rng,
    commands_lost: u64,
}

impl std::ops::Deref for PeerSim {
    type Target = World;
    fn deref(&self) -> &World {
        &self.world
    }
}

impl std::ops::DerefMut for PeerSim {
    fn deref_mut(&mut self) -> &mut World {
        &mut self.world
    }
}

/// The simulator's command for a wire motion (wheel speeds are not modelled: stop).
pub fn vel_command(m: &Motion) -> VelCommand {
    match *m {
        Motion::Local {
            forward,
            left,
            angular,
        } => VelCommand::Local {
            forward,
            left,
            angular,
        },
        Motion::Global { vel, angular } => VelCommand::Global { vel, angular },
        Motion::Wheels(_) => VelCommand::STOP,
    }
}

impl PeerSim {
    /// The simulator with `cfg.robots_per_team` robots per team in kick-off formation and the
    /// ball at the center.
    pub fn new(cfg: PeerSimConfig) -> Self {
        let dynamics = RobotDynamics {
            response_lag: cfg.realism.response_lag_s,
            ..cfg.dynamics
        };
        let world = World::new(Field::of(cfg.division), dynamics, cfg.ball)
            .with_kickoff(cfg.robots_per_team);
        PeerSim {
            cfg,
            world,
            vision: Vision::new(cfg.realism, cfg.seed),
            frames: Vec::new(),
            loss_rng: ChaCha8Rng::seed_from_u64(cfg.seed ^ 0x5eed_1055),
            commands_lost: 0,
        }
    }

    /// The configuration.
    pub fn config(&self) -> &PeerSimConfig {
        &self.cfg
    }

    /// The simulated world.
    pub fn world(&self) -> &World {
        &self.world
    }

    /// Advances the world by `dt` simulated seconds ([`World::step`]).
    pub fn step(&mut self, dt: f64) {
        self.world.step(dt);
    }

    /// Robot commands lost so far (the realism profile's `command_loss`).
    pub fn commands_lost(&self) -> u64 {
        self.commands_lost
    }

    /// Applies robot commands of `team`; unknown ids and lost commands are ignored. Returns
    /// how many applied.
    pub fn apply_commands(&mut self, team: Team, cmds: &[RobotCmd]) -> usize {
        let mut n = 0;
        for c in cmds {
            let Some(m) = c.motion else { continue };
            if self.world.robot_index(team, c.id).is_none() {
                continue;
            }
            if self.cfg.realism.command_lost(&mut self.loss_rng) {
                self.commands_lost += 1;
                continue;
            }
            self.world.command(team, c.id, vel_command(&m));
            n += 1;
        }
        n
    }

    /// Applies a simulator control command (teleports, simulation speed).
    pub fn apply_control(&mut self, c: &SimControl) {
        let w = &mut self.world;
        if let Some(b) = c.ball {
            let pos = b.pos.unwrap_or(w.ball_pos);
            let vel = b.vel.unwrap_or(if b.pos.is_some() {
                DVec2::ZERO
            } else {
                w.ball_vel
            });
            w.set_ball(pos, vel);
        }
        for t in &c.robots {
            let idx = w.robot_index(t.team, t.id).unwrap_or_else(|| {
                let mut r = SimRobot::new(t.team, t.id, DVec2::ZERO, 0.0);
                r.present = false;
                w.add_robot(r)
            });
            let r = &mut w.robots[idx];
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
            w.speed = s;
        }
    }

    /// One wrapper packet per camera for the current state (millimetres on the wire),
    /// `t_capture` = simulated time, as grSim does. `t_sent` is set by the caller.
    pub fn detection_packets(&mut self) -> Vec<proto::SslWrapperPacket> {
        self.vision.capture(&self.world, &mut self.frames);
        self.frames.iter().map(frame_packet).collect()
    }

    /// A wrapper packet with the geometry only.
    pub fn geometry_packet(&self) -> proto::SslWrapperPacket {
        geometry_packet(self.world.field(), &self.cfg.ball)
    }
}

/// A wrapper packet with the geometry of `field` and `ball` only.
pub fn geometry_packet(field: &Field, ball: &BallModel) -> proto::SslWrapperPacket {
    proto::SslWrapperPacket {
        detection: None,
        geometry: Some(geometry_to_proto(field, ball)),
        source: Some(proto::SslSource::Other as i32),
    }
}

/// A simulated camera frame as an SSL-Vision wrapper packet (millimetres), `t_sent` =
/// `t_capture`.
pub fn frame_packet(f: &CameraFrame) -> proto::SslWrapperPacket {
    let mm = |v: f64| (v * 1000.0) as f32;
    let mut frame = proto::SslDetectionFrame {
        frame_number: f.frame_number,
        t_capture: f.t_capture,
        t_sent: f.t_capture,
        t_capture_camera: None,
        camera_id: f.camera_id,
        ..Default::default()
    };
    frame
        .balls
        .extend(f.balls.iter().map(|p| proto::SslDetectionBall {
            confidence: 0.9,
            area: Some(100),
            x: mm(p.x),
            y: mm(p.y),
            z: Some(0.0),
            pixel_x: 0.0,
            pixel_y: 0.0,
        }));
    for r in &f.robots {
        let d = proto::SslDetectionRobot {
            confidence: 0.9,
            robot_id: Some(r.id),
            x: mm(r.pos.x),
            y: mm(r.pos.y),
            orientation: Some(r.orientation as f32),
            pixel_x: 0.0,
            pixel_y: 0.0,
            height: Some(150.0),
        };
        match r.team {
            Team::Blue => frame.robots_blue.push(d),
            Team::Yellow => frame.robots_yellow.push(d),
        }
    }
    proto::SslWrapperPacket {
        detection: Some(frame),
        geometry: None,
        source: Some(proto::SslSource::Other as i32),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::wire::decode_vision;
    use prost::Message;
    use sslplan_world::ROBOT_RADIUS;

    fn ideal(div: Division) -> PeerSim {
        PeerSim::new(PeerSimConfig {
            realism: Realism {
                cameras: 4,
                camera_overlap_m: 0.2,
                ..Realism::IDEAL
            },
            ..PeerSimConfig::new(div)
        })
    }

    #[test]
    fn wire_commands_drive_the_world_and_local_is_the_robot_frame() {
        let mut s = ideal(Division::DivisionB);
        // Yellow robots face pi: forward is -x.
        let k = s.robot_index(Team::Yellow, 0).unwrap();
        let cmd = RobotCmd::moving(
            0,
            Motion::Local {
                forward: 1.0,
                left: 0.0,
                angular: 0.0,
            },
        );
        for _ in 0..100 {
            assert_eq!(s.apply_commands(Team::Yellow, &[cmd]), 1);
            s.step(0.01);
        }
        assert!((s.robots[k].vel - DVec2::new(-1.0, 0.0)).length() < 1e-6);
        assert_eq!(
            s.apply_commands(Team::Yellow, &[RobotCmd::moving(42, Motion::STOP)]),
            0
        );
    }

    #[test]
    fn commands_are_lost_at_the_profile_rate() {
        let mut s = PeerSim::new(PeerSimConfig {
            realism: Realism::REALISTIC,
            ..PeerSimConfig::new(Division::DivisionB)
        });
        let cmd = RobotCmd::moving(0, Motion::STOP);
        let applied: usize = (0..10_000)
            .map(|_| s.apply_commands(Team::Blue, &[cmd]))
            .sum();
        // 3 % of 10,000 lost: 300 +- 17.
        assert_eq!(applied as u64 + s.commands_lost(), 10_000);
        assert!(
            (s.commands_lost() as f64 - 300.0).abs() < 70.0,
            "{}",
            s.commands_lost()
        );
    }

    #[test]
    fn teleports_move_and_add_robots() {
        let mut s = ideal(Division::DivisionB);
        let ctl = SimControl {
            robots: vec![crate::wire::TeleportRobot {
                team: Team::Blue,
                id: 9,
                pos: Some(DVec2::new(1.0, 1.0)),
                orientation: Some(1.0),
                vel: None,
                angular: None,
                present: None,
            }],
            simulation_speed: Some(2.0),
            ..Default::default()
        };
        s.apply_control(&ctl);
        let k = s.robot_index(Team::Blue, 9).unwrap();
        assert!(s.robots[k].present && s.robots[k].pos == DVec2::new(1.0, 1.0));
        assert_eq!(s.speed, 2.0);
    }

    #[test]
    fn vision_packets_decode_to_the_true_state_and_cameras_overlap() {
        let mut s = ideal(Division::DivisionA);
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
        assert!(s.robots.iter().all(|r| r.pos.length() > ROBOT_RADIUS));
        let g = decode_vision(&s.geometry_packet().encode_to_vec()).unwrap();
        assert_eq!(g.geometry.unwrap().field, Field::DIVISION_A);
    }
}
