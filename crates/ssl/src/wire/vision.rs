//! SSL-Vision: detection frames and geometry decoded from the wrapper packet (millimetres on
//! the wire, SI here), and the geometry a simulator publishes.

use super::{finite, mm, robot_id, WireError, MAX_ABS_COORD};
use crate::proto;
use glam::DVec2;
use prost::Message;
use sslplan_world::{BallModel, Field, RobotId, Team};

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
