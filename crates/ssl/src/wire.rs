//! The protocol boundary: decoding the league's messages into SI types (m, s, rad) and
//! encoding our commands. Vision and referee positions are millimetres on the wire; the
//! simulation protocol and grSim commands are metres and m/s already.
//!
//! Every decoder returns a [`WireError`] on malformed, truncated or implausible input and never
//! panics; the caller counts the rejection and goes on.

use crate::proto;
use glam::DVec2;
use prost::Message;
use sslplan_world::{BallModel, Field, RobotId, Team};

/// Largest robot id the league uses (ids are 0..=15 per team).
pub const MAX_ROBOT_ID: RobotId = 15;
/// Positions further than this from the field center (m) are treated as garbage.
pub const MAX_ABS_COORD: f64 = 100.0;

/// Why a packet was rejected.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum WireError {
    /// The bytes are not a valid protobuf encoding of the expected message.
    #[error("malformed packet: {0}")]
    Malformed(String),
    /// A value is NaN, infinite or out of any plausible range.
    #[error("implausible value in {field}: {value}")]
    Implausible {
        /// Which field.
        field: &'static str,
        /// The value as decoded (SI units).
        value: f64,
    },
    /// A robot id outside 0..=15.
    #[error("robot id {0} out of range 0..=15")]
    RobotId(u32),
    /// The packet decoded but carries nothing this decoder understands.
    #[error("empty or foreign packet")]
    Empty,
}

fn mm(field: &'static str, v: f32) -> Result<f64, WireError> {
    coord(field, f64::from(v) / 1000.0)
}

fn coord(field: &'static str, v: f64) -> Result<f64, WireError> {
    if v.is_finite() && v.abs() <= MAX_ABS_COORD {
        Ok(v)
    } else {
        Err(WireError::Implausible { field, value: v })
    }
}

fn finite(field: &'static str, v: f64) -> Result<f64, WireError> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(WireError::Implausible { field, value: v })
    }
}

fn robot_id(id: u32) -> Result<RobotId, WireError> {
    if id <= MAX_ROBOT_ID {
        Ok(id)
    } else {
        Err(WireError::RobotId(id))
    }
}

// ---------------------------------------------------------------------------------------------
// Vision
// ---------------------------------------------------------------------------------------------

/// One ball seen by one camera (SI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BallDetection {
    /// Position on the ground (m).
    pub pos: DVec2,
    /// Height above the ground if the source reports it (m).
    pub z: Option<f64>,
    /// Detection confidence in [0, 1].
    pub confidence: f64,
}

/// One robot seen by one camera (SI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RobotDetection {
    /// Team (from the list the robot was in).
    pub team: Team,
    /// Robot id, 0..=15.
    pub id: RobotId,
    /// Position (m).
    pub pos: DVec2,
    /// Orientation (rad) if reported.
    pub orientation: Option<f64>,
    /// Detection confidence in [0, 1].
    pub confidence: f64,
}

/// One detection frame of one camera (SI).
#[derive(Debug, Clone, PartialEq)]
pub struct DetectionFrame {
    /// Camera id.
    pub camera_id: u32,
    /// Frame number of that camera.
    pub frame_number: u32,
    /// Capture time (s; Unix time for SSL-Vision, simulated time for some simulators).
    pub t_capture: f64,
    /// Time the frame was sent (s, same clock as `t_capture`).
    pub t_sent: f64,
    /// Balls.
    pub balls: Vec<BallDetection>,
    /// Robots of both teams.
    pub robots: Vec<RobotDetection>,
}

/// Geometry as reported by vision (SI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Geometry {
    /// The field; missing optional sizes keep the Division A values.
    pub field: Field,
    /// The straight two-phase ball model, if reported.
    pub ball_model: Option<BallModel>,
    /// Number of camera calibrations in the packet.
    pub cameras: usize,
}

/// A decoded SSL-Vision wrapper packet.
#[derive(Debug, Clone, PartialEq)]
pub struct VisionPacket {
    /// The detection frame, if any.
    pub detection: Option<DetectionFrame>,
    /// The geometry, if any.
    pub geometry: Option<Geometry>,
}

/// Decodes an `SSL_WrapperPacket` into SI types.
pub fn decode_vision(bytes: &[u8]) -> Result<VisionPacket, WireError> {
    let w =
        proto::SslWrapperPacket::decode(bytes).map_err(|e| WireError::Malformed(e.to_string()))?;
    if w.detection.is_none() && w.geometry.is_none() {
        return Err(WireError::Empty);
    }
    let detection = w.detection.as_ref().map(detection_from_proto).transpose()?;
    let geometry = w.geometry.as_ref().map(geometry_from_proto).transpose()?;
    Ok(VisionPacket {
        detection,
        geometry,
    })
}

fn confidence(c: f32) -> Result<f64, WireError> {
    let c = f64::from(c);
    if c.is_finite() && (0.0..=1.0 + 1e-6).contains(&c) {
        Ok(c.min(1.0))
    } else {
        Err(WireError::Implausible {
            field: "confidence",
            value: c,
        })
    }
}

fn detection_from_proto(d: &proto::SslDetectionFrame) -> Result<DetectionFrame, WireError> {
    let mut balls = Vec::with_capacity(d.balls.len());
    for b in &d.balls {
        balls.push(BallDetection {
            pos: DVec2::new(mm("ball.x", b.x)?, mm("ball.y", b.y)?),
            z: b.z.map(|z| mm("ball.z", z)).transpose()?,
            confidence: confidence(b.confidence)?,
        });
    }
    let mut robots = Vec::with_capacity(d.robots_blue.len() + d.robots_yellow.len());
    for (team, list) in [
        (Team::Blue, &d.robots_blue),
        (Team::Yellow, &d.robots_yellow),
    ] {
        for r in list {
            let id = robot_id(r.robot_id.ok_or(WireError::Implausible {
                field: "robot.robot_id (missing)",
                value: f64::NAN,
            })?)?;
            robots.push(RobotDetection {
                team,
                id,
                pos: DVec2::new(mm("robot.x", r.x)?, mm("robot.y", r.y)?),
                orientation: r
                    .orientation
                    .map(|o| finite("robot.orientation", f64::from(o)))
                    .transpose()?,
                confidence: confidence(r.confidence)?,
            });
        }
    }
    Ok(DetectionFrame {
        camera_id: d.camera_id,
        frame_number: d.frame_number,
        t_capture: finite("t_capture", d.t_capture)?,
        t_sent: finite("t_sent", d.t_sent)?,
        balls,
        robots,
    })
}

fn mm_i(field: &'static str, v: i32) -> Result<f64, WireError> {
    let m = f64::from(v) / 1000.0;
    if m > 0.0 && m <= MAX_ABS_COORD {
        Ok(m)
    } else {
        Err(WireError::Implausible { field, value: m })
    }
}

fn geometry_from_proto(g: &proto::SslGeometryData) -> Result<Geometry, WireError> {
    let f = &g.field;
    let d = Field::DIVISION_A;
    let opt = |name, v: Option<i32>, default: f64| v.map(|v| mm_i(name, v)).unwrap_or(Ok(default));
    let field = Field {
        length: mm_i("field_length", f.field_length)?,
        width: mm_i("field_width", f.field_width)?,
        goal_width: mm_i("goal_width", f.goal_width)?,
        goal_depth: mm_i("goal_depth", f.goal_depth)?,
        boundary_width: mm_i("boundary_width", f.boundary_width)?,
        defense_area_depth: opt(
            "penalty_area_depth",
            f.penalty_area_depth,
            d.defense_area_depth,
        )?,
        defense_area_width: opt(
            "penalty_area_width",
            f.penalty_area_width,
            d.defense_area_width,
        )?,
        center_circle_radius: opt(
            "center_circle_radius",
            f.center_circle_radius,
            d.center_circle_radius,
        )?,
    };
    field.validate().map_err(|_| WireError::Implausible {
        field: "geometry (inconsistent field sizes)",
        value: field.length,
    })?;
    let ball_model = match g
        .models
        .as_ref()
        .and_then(|m| m.straight_two_phase.as_ref())
    {
        // The wire gives accelerations as negative numbers (m/s^2); we keep magnitudes.
        Some(m) => Some(BallModel {
            acc_slide: finite("acc_slide", m.acc_slide)?.abs(),
            acc_roll: finite("acc_roll", m.acc_roll)?.abs(),
            k_switch: finite("k_switch", m.k_switch)?,
        }),
        None => None,
    };
    Ok(Geometry {
        field,
        ball_model,
        cameras: g.calib.len(),
    })
}

/// Builds geometry for `field` in wire units (mm), with the field's lines and the center
/// circle, as a simulator publishes it.
pub fn geometry_to_proto(field: &Field, ball: &BallModel) -> proto::SslGeometryData {
    let mmi = |m: f64| (m * 1000.0).round() as i32;
    let mmf = |m: f64| (m * 1000.0) as f32;
    let (hl, hw) = (field.length / 2.0, field.width / 2.0);
    let line = |name: &str, a: (f64, f64), b: (f64, f64), ty: proto::SslFieldShapeType| {
        proto::SslFieldLineSegment {
            name: name.to_string(),
            p1: proto::Vector2f {
                x: mmf(a.0),
                y: mmf(a.1),
            },
            p2: proto::Vector2f {
                x: mmf(b.0),
                y: mmf(b.1),
            },
            thickness: 10.0,
            r#type: Some(ty as i32),
        }
    };
    use proto::SslFieldShapeType as S;
    let field_lines = vec![
        line("TopTouchLine", (-hl, hw), (hl, hw), S::TopTouchLine),
        line("BottomTouchLine", (-hl, -hw), (hl, -hw), S::BottomTouchLine),
        line("LeftGoalLine", (-hl, -hw), (-hl, hw), S::LeftGoalLine),
        line("RightGoalLine", (hl, -hw), (hl, hw), S::RightGoalLine),
        line("HalfwayLine", (0.0, -hw), (0.0, hw), S::HalfwayLine),
        line("CenterLine", (-hl, 0.0), (hl, 0.0), S::CenterLine),
    ];
    let field_arcs = vec![proto::SslFieldCircularArc {
        name: "CenterCircle".into(),
        center: proto::Vector2f { x: 0.0, y: 0.0 },
        radius: mmf(field.center_circle_radius),
        a1: 0.0,
        a2: std::f32::consts::TAU,
        thickness: 10.0,
        r#type: Some(S::CenterCircle as i32),
    }];
    proto::SslGeometryData {
        field: proto::SslGeometryFieldSize {
            field_length: mmi(field.length),
            field_width: mmi(field.width),
            goal_width: mmi(field.goal_width),
            goal_depth: mmi(field.goal_depth),
            boundary_width: mmi(field.boundary_width),
            field_lines,
            field_arcs,
            penalty_area_depth: Some(mmi(field.defense_area_depth)),
            penalty_area_width: Some(mmi(field.defense_area_width)),
            center_circle_radius: Some(mmi(field.center_circle_radius)),
            line_thickness: Some(10),
            goal_center_to_penalty_mark: Some(mmi(field.defense_area_depth + 1.0)),
            goal_height: Some(155),
            ball_radius: Some(mmf(sslplan_world::BALL_RADIUS)),
            max_robot_radius: Some(mmf(sslplan_world::ROBOT_RADIUS)),
            boundary_width_goal_line: None,
            goal_substitution_area_width: None,
        },
        calib: Vec::new(),
        models: Some(proto::SslGeometryModels {
            straight_two_phase: Some(proto::SslBallModelStraightTwoPhase {
                acc_slide: -ball.acc_slide.abs(),
                acc_roll: -ball.acc_roll.abs(),
                k_switch: ball.k_switch,
            }),
            chip_fixed_loss: None,
        }),
    }
}

// ---------------------------------------------------------------------------------------------
// Simulation protocol: robot control
// ---------------------------------------------------------------------------------------------

/// How a robot is told to move (SI: m/s, rad/s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Motion {
    /// In the robot's frame: forward (m/s), left (m/s), angular (rad/s, counter-clockwise).
    Local {
        /// Forward speed (m/s).
        forward: f64,
        /// Speed to the left (m/s).
        left: f64,
        /// Angular velocity (rad/s).
        angular: f64,
    },
    /// In the field frame (m/s, rad/s).
    Global {
        /// Velocity (m/s).
        vel: DVec2,
        /// Angular velocity (rad/s).
        angular: f64,
    },
    /// Wheel speeds (rad/s): front right, back right, back left, front left.
    Wheels([f64; 4]),
}

impl Motion {
    /// Standing still.
    pub const STOP: Motion = Motion::Local {
        forward: 0.0,
        left: 0.0,
        angular: 0.0,
    };

    /// The motion as a field-frame velocity and angular velocity for a robot facing
    /// `orientation` (rad). Wheel speeds are not converted (`None`).
    pub fn to_global(&self, orientation: f64) -> Option<(DVec2, f64)> {
        match *self {
            Motion::Local {
                forward,
                left,
                angular,
            } => Some((
                DVec2::from_angle(orientation).rotate(DVec2::new(forward, left)),
                angular,
            )),
            Motion::Global { vel, angular } => Some((vel, angular)),
            Motion::Wheels(_) => None,
        }
    }

    /// The motion in the robot frame (forward, left, angular) for a robot facing
    /// `orientation` (rad). Wheel speeds are not converted (`None`).
    pub fn to_local(&self, orientation: f64) -> Option<(f64, f64, f64)> {
        let (v, w) = self.to_global(orientation)?;
        let l = DVec2::from_angle(-orientation).rotate(v);
        Some((l.x, l.y, w))
    }
}

/// One robot's command (SI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RobotCmd {
    /// Robot id.
    pub id: RobotId,
    /// Motion, if any (a command without one leaves the robot's motion to the simulator).
    pub motion: Option<Motion>,
    /// Kick speed (m/s), 0 for no kick.
    pub kick_speed: f64,
    /// Kick angle (degrees on the wire of the simulation protocol; 0 = straight).
    pub kick_angle: f64,
    /// Dribbler speed (rpm).
    pub dribbler_speed: f64,
}

impl RobotCmd {
    /// A command that only moves the robot.
    pub fn moving(id: RobotId, motion: Motion) -> Self {
        RobotCmd {
            id,
            motion: Some(motion),
            kick_speed: 0.0,
            kick_angle: 0.0,
            dribbler_speed: 0.0,
        }
    }
}

fn motion_to_proto(m: &Motion) -> proto::RobotMoveCommand {
    use proto::robot_move_command::Command as C;
    let c = match *m {
        Motion::Local {
            forward,
            left,
            angular,
        } => C::LocalVelocity(proto::MoveLocalVelocity {
            forward: forward as f32,
            left: left as f32,
            angular: angular as f32,
        }),
        Motion::Global { vel, angular } => C::GlobalVelocity(proto::MoveGlobalVelocity {
            x: vel.x as f32,
            y: vel.y as f32,
            angular: angular as f32,
        }),
        Motion::Wheels(w) => C::WheelVelocity(proto::MoveWheelVelocity {
            front_right: w[0] as f32,
            back_right: w[1] as f32,
            back_left: w[2] as f32,
            front_left: w[3] as f32,
        }),
    };
    proto::RobotMoveCommand { command: Some(c) }
}

/// Encodes robot commands as a simulation-protocol `RobotControl` into `buf` (cleared first).
pub fn encode_robot_control(cmds: &[RobotCmd], buf: &mut Vec<u8>) {
    let msg = proto::RobotControl {
        robot_commands: cmds
            .iter()
            .map(|c| proto::RobotCommand {
                id: c.id,
                move_command: c.motion.as_ref().map(motion_to_proto),
                kick_speed: (c.kick_speed != 0.0).then_some(c.kick_speed as f32),
                kick_angle: (c.kick_angle != 0.0).then_some(c.kick_angle as f32),
                dribbler_speed: (c.dribbler_speed != 0.0).then_some(c.dribbler_speed as f32),
            })
            .collect(),
    };
    buf.clear();
    // Encoding into a Vec cannot run out of capacity.
    let _ = msg.encode(buf);
}

fn f(field: &'static str, v: f32) -> Result<f64, WireError> {
    finite(field, f64::from(v))
}

/// Decodes a simulation-protocol `RobotControl` (the simulator's side).
pub fn decode_robot_control(bytes: &[u8]) -> Result<Vec<RobotCmd>, WireError> {
    use proto::robot_move_command::Command as C;
    let m = proto::RobotControl::decode(bytes).map_err(|e| WireError::Malformed(e.to_string()))?;
    let mut out = Vec::with_capacity(m.robot_commands.len());
    for c in &m.robot_commands {
        let motion = match c.move_command.as_ref().and_then(|m| m.command.as_ref()) {
            None => None,
            Some(C::LocalVelocity(l)) => Some(Motion::Local {
                forward: f("forward", l.forward)?,
                left: f("left", l.left)?,
                angular: f("angular", l.angular)?,
            }),
            Some(C::GlobalVelocity(g)) => Some(Motion::Global {
                vel: DVec2::new(f("x", g.x)?, f("y", g.y)?),
                angular: f("angular", g.angular)?,
            }),
            Some(C::WheelVelocity(w)) => Some(Motion::Wheels([
                f("front_right", w.front_right)?,
                f("back_right", w.back_right)?,
                f("back_left", w.back_left)?,
                f("front_left", w.front_left)?,
            ])),
        };
        out.push(RobotCmd {
            id: robot_id(c.id)?,
            motion,
            kick_speed: f("kick_speed", c.kick_speed.unwrap_or(0.0))?,
            kick_angle: f("kick_angle", c.kick_angle.unwrap_or(0.0))?,
            dribbler_speed: f("dribbler_speed", c.dribbler_speed.unwrap_or(0.0))?,
        });
    }
    Ok(out)
}

// ---------------------------------------------------------------------------------------------
// Simulation protocol: simulator control
// ---------------------------------------------------------------------------------------------

/// Teleport a robot (SI; `None` keeps the current value).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TeleportRobot {
    /// Team.
    pub team: Team,
    /// Robot id.
    pub id: RobotId,
    /// New position (m).
    pub pos: Option<DVec2>,
    /// New orientation (rad).
    pub orientation: Option<f64>,
    /// New velocity (m/s).
    pub vel: Option<DVec2>,
    /// New angular velocity (rad/s).
    pub angular: Option<f64>,
    /// Whether the robot is on the field (`Some(false)` removes it).
    pub present: Option<bool>,
}

/// Teleport the ball (SI; `None` keeps the current value).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TeleportBall {
    /// New position (m).
    pub pos: Option<DVec2>,
    /// New velocity (m/s).
    pub vel: Option<DVec2>,
}

/// A decoded `SimulatorCommand` (SI). Configuration parts are not modelled.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SimControl {
    /// Ball teleport.
    pub ball: Option<TeleportBall>,
    /// Robot teleports.
    pub robots: Vec<TeleportRobot>,
    /// Simulation speed factor (1 = real time).
    pub simulation_speed: Option<f64>,
}

fn pair(field: &'static str, x: Option<f32>, y: Option<f32>) -> Result<Option<DVec2>, WireError> {
    match (x, y) {
        (Some(x), Some(y)) => Ok(Some(DVec2::new(
            coord(field, f64::from(x))?,
            coord(field, f64::from(y))?,
        ))),
        (None, None) => Ok(None),
        _ => Err(WireError::Implausible {
            field,
            value: f64::NAN,
        }),
    }
}

/// Decodes a simulation-protocol `SimulatorCommand`.
pub fn decode_simulator_command(bytes: &[u8]) -> Result<SimControl, WireError> {
    let m =
        proto::SimulatorCommand::decode(bytes).map_err(|e| WireError::Malformed(e.to_string()))?;
    let Some(c) = m.control else {
        return Ok(SimControl::default());
    };
    let ball = match c.teleport_ball {
        Some(b) => Some(TeleportBall {
            pos: pair("teleport_ball.pos", b.x, b.y)?,
            vel: pair("teleport_ball.vel", b.vx, b.vy)?,
        }),
        None => None,
    };
    let mut robots = Vec::with_capacity(c.teleport_robot.len());
    for r in &c.teleport_robot {
        let team = match proto::Team::try_from(r.id.team.unwrap_or(0)) {
            Ok(proto::Team::Blue) => Team::Blue,
            Ok(proto::Team::Yellow) => Team::Yellow,
            _ => {
                return Err(WireError::Implausible {
                    field: "teleport_robot.id.team",
                    value: f64::from(r.id.team.unwrap_or(0)),
                })
            }
        };
        robots.push(TeleportRobot {
            team,
            id: robot_id(r.id.id.unwrap_or(u32::MAX))?,
            pos: pair("teleport_robot.pos", r.x, r.y)?,
            orientation: r
                .orientation
                .map(|o| f("teleport_robot.orientation", o))
                .transpose()?,
            vel: pair("teleport_robot.vel", r.v_x, r.v_y)?,
            angular: r
                .v_angular
                .map(|o| f("teleport_robot.v_angular", o))
                .transpose()?,
            present: r.present,
        });
    }
    let simulation_speed = match c.simulation_speed {
        Some(s) if (0.0..=100.0).contains(&s) => Some(f64::from(s)),
        Some(s) => {
            return Err(WireError::Implausible {
                field: "simulation_speed",
                value: f64::from(s),
            })
        }
        None => None,
    };
    Ok(SimControl {
        ball,
        robots,
        simulation_speed,
    })
}

/// Encodes a simulator command (teleports, speed) as the simulation protocol's
/// `SimulatorCommand`.
pub fn encode_simulator_command(c: &SimControl) -> Vec<u8> {
    let team = |t: Team| match t {
        Team::Blue => proto::Team::Blue as i32,
        Team::Yellow => proto::Team::Yellow as i32,
    };
    let msg = proto::SimulatorCommand {
        control: Some(proto::SimulatorControl {
            teleport_ball: c.ball.map(|b| proto::TeleportBall {
                x: b.pos.map(|p| p.x as f32),
                y: b.pos.map(|p| p.y as f32),
                vx: b.vel.map(|v| v.x as f32),
                vy: b.vel.map(|v| v.y as f32),
                ..Default::default()
            }),
            teleport_robot: c
                .robots
                .iter()
                .map(|r| proto::TeleportRobot {
                    id: proto::RobotId {
                        id: Some(r.id),
                        team: Some(team(r.team)),
                    },
                    x: r.pos.map(|p| p.x as f32),
                    y: r.pos.map(|p| p.y as f32),
                    orientation: r.orientation.map(|o| o as f32),
                    v_x: r.vel.map(|v| v.x as f32),
                    v_y: r.vel.map(|v| v.y as f32),
                    v_angular: r.angular.map(|w| w as f32),
                    present: r.present,
                    by_force: None,
                })
                .collect(),
            simulation_speed: c.simulation_speed.map(|s| s as f32),
        }),
        config: None,
    };
    msg.encode_to_vec()
}

// ---------------------------------------------------------------------------------------------
// grSim legacy commands
// ---------------------------------------------------------------------------------------------

/// One robot's command for grSim's legacy protocol, in the robot frame (m/s, rad/s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GrSimCmd {
    /// Robot id.
    pub id: RobotId,
    /// Forward speed (m/s), grSim's `veltangent`.
    pub forward: f64,
    /// Speed to the left (m/s), grSim's `velnormal`.
    pub left: f64,
    /// Angular velocity (rad/s).
    pub angular: f64,
    /// Flat kick speed (m/s).
    pub kick_speed: f64,
    /// Dribbler on.
    pub spinner: bool,
}

/// Encodes a `grSim_Packet` with commands for one team into `buf` (cleared first).
pub fn encode_grsim_commands(team: Team, timestamp: f64, cmds: &[GrSimCmd], buf: &mut Vec<u8>) {
    let msg = proto::GrSimPacket {
        commands: Some(proto::GrSimCommands {
            timestamp,
            isteamyellow: team == Team::Yellow,
            robot_commands: cmds
                .iter()
                .map(|c| proto::GrSimRobotCommand {
                    id: c.id,
                    kickspeedx: c.kick_speed as f32,
                    kickspeedz: 0.0,
                    veltangent: c.forward as f32,
                    velnormal: c.left as f32,
                    velangular: c.angular as f32,
                    spinner: c.spinner,
                    wheelsspeed: false,
                    wheel1: None,
                    wheel2: None,
                    wheel3: None,
                    wheel4: None,
                })
                .collect(),
        }),
        replacement: None,
    };
    buf.clear();
    let _ = msg.encode(buf);
}

/// Decodes a `grSim_Packet`'s commands: the team and each robot's motion (robot frame).
pub fn decode_grsim_commands(bytes: &[u8]) -> Result<(Team, Vec<RobotCmd>), WireError> {
    let p = proto::GrSimPacket::decode(bytes).map_err(|e| WireError::Malformed(e.to_string()))?;
    let c = p.commands.ok_or(WireError::Empty)?;
    let team = if c.isteamyellow {
        Team::Yellow
    } else {
        Team::Blue
    };
    let mut out = Vec::with_capacity(c.robot_commands.len());
    for r in &c.robot_commands {
        out.push(RobotCmd {
            id: robot_id(r.id)?,
            motion: Some(Motion::Local {
                forward: f("veltangent", r.veltangent)?,
                left: f("velnormal", r.velnormal)?,
                angular: f("velangular", r.velangular)?,
            }),
            kick_speed: f("kickspeedx", r.kickspeedx)?,
            kick_angle: 0.0,
            dribbler_speed: if r.spinner { 1.0 } else { 0.0 },
        });
    }
    Ok((team, out))
}

mod referee;
mod replies;
pub use referee::{decode_referee, stage_name, RefCommand, RefereeState};
pub use replies::{decode_grsim_status, decode_robot_control_response, SimReply, MAX_CODE_LEN};

#[cfg(test)]
mod tests;
