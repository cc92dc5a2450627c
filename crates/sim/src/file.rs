//! User scenario files (JSON). The form, every field but `robots` optional:
//!
//! ```json
//! {"field": "division_a",
//!  "defense_areas": true,
//!  "robots": [{"id": 0, "start": [-5.75, -4.25], "start_vel": [0, 0],
//!              "dest": [-0.25, 4.25], "vmax": 3.0, "amax": 3.0}],
//!  "opponents": [{"pos": [-3, 0], "vel": [0, 0.5]}],
//!  "ball": {"pos": [-2, 1], "vel": [0, 0]},
//!  "time_limit_s": 30}
//! ```
//!
//! `field` is `"division_a"`, `"division_b"` or an object with `length`, `width`,
//! `defense_area_depth`, `defense_area_width`, `goal_width` (m; optional `goal_depth`,
//! `boundary_width`, `center_circle_radius` default to Division A's). `robots` are
//! planner-controlled members of our team and plan against each other as own robots; `id`
//! defaults to the index, `start_vel` to rest, `vmax`/`amax` to 3 m/s and 3 m/s^2.
//! `opponents` move with constant velocity `vel` (default rest), bouncing off the field
//! border; an opponent with a `dest` is planner-controlled instead (its team plans with the
//! other opponents as own robots), which lets a file describe two planning teams. `id` of an
//! opponent defaults to its index. Unknown keys are errors, so typos do not pass silently.

use crate::scenario::{
    BallSetup, Motion, RobotSetup, Scenario, ScenarioError, Side, DEFAULT_LIMITS,
    DEFAULT_TIME_LIMIT_S,
};
use glam::DVec2;
use serde::{Deserialize, Serialize};
use sslplan_trajectory::Limits;
use sslplan_world::Field;
use std::path::Path;

/// A scenario file could not be used; the message names the file, the place and the problem.
#[derive(Debug, thiserror::Error)]
pub enum FileError {
    /// The file could not be read.
    #[error("{path}: cannot read: {source}")]
    Read {
        /// The file.
        path: String,
        /// The cause.
        source: std::io::Error,
    },
    /// The JSON is malformed or does not have the scenario's form.
    #[error("{path}: line {line}, column {column}: {message}")]
    Parse {
        /// The file.
        path: String,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// What is wrong.
        message: String,
    },
    /// The scenario is well-formed but impossible to run.
    #[error("{path}: {source}")]
    Invalid {
        /// The file.
        path: String,
        /// Where and what.
        source: ScenarioError,
    },
}

/// The field entry of a file: a division name or explicit geometry.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum FieldSpec {
    /// `"division_a"` or `"division_b"`.
    Named(NamedField),
    /// Explicit geometry (m).
    Custom(CustomField),
}

/// Named fields.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum NamedField {
    /// Division A, 12 x 9 m.
    DivisionA,
    /// Division B, 9 x 6 m.
    DivisionB,
}

/// Explicit field geometry (m).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CustomField {
    /// Length along x (m).
    pub length: f64,
    /// Width along y (m).
    pub width: f64,
    /// Defense area depth (m).
    pub defense_area_depth: f64,
    /// Defense area width (m).
    pub defense_area_width: f64,
    /// Goal width (m).
    pub goal_width: f64,
    /// Goal depth (m); default Division A's.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub goal_depth: Option<f64>,
    /// Run-off width (m); default Division A's.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub boundary_width: Option<f64>,
    /// Center circle radius (m); default Division A's.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub center_circle_radius: Option<f64>,
}

impl FieldSpec {
    /// The geometry.
    pub fn field(&self) -> Field {
        match self {
            FieldSpec::Named(NamedField::DivisionA) => Field::DIVISION_A,
            FieldSpec::Named(NamedField::DivisionB) => Field::DIVISION_B,
            FieldSpec::Custom(c) => {
                let a = Field::DIVISION_A;
                Field {
                    length: c.length,
                    width: c.width,
                    defense_area_depth: c.defense_area_depth,
                    defense_area_width: c.defense_area_width,
                    goal_width: c.goal_width,
                    goal_depth: c.goal_depth.unwrap_or(a.goal_depth),
                    boundary_width: c.boundary_width.unwrap_or(a.boundary_width),
                    center_circle_radius: c.center_circle_radius.unwrap_or(a.center_circle_radius),
                }
            }
        }
    }

    /// The entry describing `field`: a name when it is a division's, else explicit.
    pub fn from_field(field: &Field) -> FieldSpec {
        if *field == Field::DIVISION_A {
            FieldSpec::Named(NamedField::DivisionA)
        } else if *field == Field::DIVISION_B {
            FieldSpec::Named(NamedField::DivisionB)
        } else {
            FieldSpec::Custom(CustomField {
                length: field.length,
                width: field.width,
                defense_area_depth: field.defense_area_depth,
                defense_area_width: field.defense_area_width,
                goal_width: field.goal_width,
                goal_depth: Some(field.goal_depth),
                boundary_width: Some(field.boundary_width),
                center_circle_radius: Some(field.center_circle_radius),
            })
        }
    }
}

/// A planner-controlled robot of our team in a file.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotEntry {
    /// Robot id; default its index in `robots`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub id: Option<u32>,
    /// Start position (m).
    pub start: [f64; 2],
    /// Start velocity (m/s); default rest.
    #[serde(default)]
    pub start_vel: [f64; 2],
    /// Destination (m).
    pub dest: [f64; 2],
    /// Maximum speed (m/s); default 3.
    #[serde(default = "default_v")]
    pub vmax: f64,
    /// Maximum acceleration (m/s^2); default 3.
    #[serde(default = "default_a")]
    pub amax: f64,
}

fn default_v() -> f64 {
    DEFAULT_LIMITS.vmax
}
fn default_a() -> f64 {
    DEFAULT_LIMITS.amax
}
fn default_true() -> bool {
    true
}
fn default_time_limit() -> f64 {
    DEFAULT_TIME_LIMIT_S
}

/// An opponent in a file: constant velocity, or planner-controlled when `dest` is given.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OpponentEntry {
    /// Robot id; default its index in `opponents`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub id: Option<u32>,
    /// Start position (m).
    pub pos: [f64; 2],
    /// Velocity (m/s); default rest.
    #[serde(default)]
    pub vel: [f64; 2],
    /// A destination makes the opponent planner-controlled (extension).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dest: Option<[f64; 2]>,
    /// Maximum speed when planner-controlled (m/s); default 3.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub vmax: Option<f64>,
    /// Maximum acceleration when planner-controlled (m/s^2); default 3.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub amax: Option<f64>,
}

/// The ball in a file.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BallEntry {
    /// Position (m).
    pub pos: [f64; 2],
    /// Velocity (m/s); default rest.
    #[serde(default)]
    pub vel: [f64; 2],
}

/// A scenario file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScenarioFile {
    /// The field; default Division A.
    #[serde(default = "default_field")]
    pub field: FieldSpec,
    /// Whether defense areas are obstacles; default true.
    #[serde(default = "default_true")]
    pub defense_areas: bool,
    /// Planner-controlled robots of our team.
    pub robots: Vec<RobotEntry>,
    /// Opponents.
    #[serde(default)]
    pub opponents: Vec<OpponentEntry>,
    /// The ball; default none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ball: Option<BallEntry>,
    /// Time limit (s); default 30.
    #[serde(default = "default_time_limit")]
    pub time_limit_s: f64,
}

fn default_field() -> FieldSpec {
    FieldSpec::Named(NamedField::DivisionA)
}

fn v(a: [f64; 2]) -> DVec2 {
    DVec2::new(a[0], a[1])
}
fn arr(p: DVec2) -> [f64; 2] {
    [p.x, p.y]
}

impl ScenarioFile {
    /// Parses the JSON text of a scenario file; `path` only names it in errors. The scenario
    /// is validated ([`Scenario::validate`]) before it is returned.
    pub fn parse(text: &str, path: &str) -> Result<Scenario, FileError> {
        let file: ScenarioFile = serde_json::from_str(text).map_err(|e| FileError::Parse {
            path: path.to_string(),
            line: e.line(),
            column: e.column(),
            message: json_message(&e),
        })?;
        let n_robots = file.robots.len();
        let scenario = file.to_scenario();
        scenario.validate().map_err(|mut e| {
            e.place = rename_place(&e.place, n_robots);
            FileError::Invalid {
                path: path.to_string(),
                source: e,
            }
        })?;
        Ok(scenario)
    }

    /// Reads, parses and validates a scenario file.
    pub fn load(path: impl AsRef<Path>) -> Result<Scenario, FileError> {
        let path = path.as_ref();
        let name = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|source| FileError::Read {
            path: name.clone(),
            source,
        })?;
        Self::parse(&text, &name)
    }

    /// The scenario this file describes (not validated).
    pub fn to_scenario(&self) -> Scenario {
        let mut robots = Vec::with_capacity(self.robots.len() + self.opponents.len());
        for (i, r) in self.robots.iter().enumerate() {
            robots.push(RobotSetup {
                id: r.id.unwrap_or(i as u32),
                side: Side::Own,
                start: v(r.start),
                start_vel: v(r.start_vel),
                motion: Motion::Planned {
                    dest: v(r.dest),
                    limits: Limits {
                        vmax: r.vmax,
                        amax: r.amax,
                    },
                },
            });
        }
        for (i, o) in self.opponents.iter().enumerate() {
            let motion = match o.dest {
                Some(d) => Motion::Planned {
                    dest: v(d),
                    limits: Limits {
                        vmax: o.vmax.unwrap_or(DEFAULT_LIMITS.vmax),
                        amax: o.amax.unwrap_or(DEFAULT_LIMITS.amax),
                    },
                },
                None => Motion::ConstantVelocity,
            };
            robots.push(RobotSetup {
                id: o.id.unwrap_or(i as u32),
                side: Side::Opponent,
                start: v(o.pos),
                start_vel: v(o.vel),
                motion,
            });
        }
        Scenario {
            field: self.field.field(),
            defense_areas: self.defense_areas,
            robots,
            ball: self.ball.map(|b| BallSetup {
                pos: v(b.pos),
                vel: v(b.vel),
            }),
            time_limit_s: self.time_limit_s,
        }
    }

    /// The file describing a scenario. Planner-controlled robots of our team become
    /// `robots`, everything of the other team `opponents`; own robots that are not
    /// planner-controlled cannot be expressed and are returned as an error naming them.
    pub fn from_scenario(s: &Scenario) -> Result<ScenarioFile, ScenarioError> {
        let mut robots = Vec::new();
        let mut opponents = Vec::new();
        for (i, r) in s.robots.iter().enumerate() {
            match (r.side, r.motion) {
                (Side::Own, Motion::Planned { dest, limits }) => robots.push(RobotEntry {
                    id: Some(r.id),
                    start: arr(r.start),
                    start_vel: arr(r.start_vel),
                    dest: arr(dest),
                    vmax: limits.vmax,
                    amax: limits.amax,
                }),
                (Side::Opponent, Motion::Planned { dest, limits }) => {
                    opponents.push(OpponentEntry {
                        id: Some(r.id),
                        pos: arr(r.start),
                        vel: arr(r.start_vel),
                        dest: Some(arr(dest)),
                        vmax: Some(limits.vmax),
                        amax: Some(limits.amax),
                    })
                }
                (Side::Opponent, Motion::ConstantVelocity) => opponents.push(OpponentEntry {
                    id: Some(r.id),
                    pos: arr(r.start),
                    vel: arr(r.start_vel),
                    dest: None,
                    vmax: None,
                    amax: None,
                }),
                (Side::Own, Motion::ConstantVelocity) => {
                    return Err(ScenarioError {
                        place: format!("robots[{i}]"),
                        message: "an own robot without a planner has no file form".into(),
                    })
                }
            }
        }
        Ok(ScenarioFile {
            field: FieldSpec::from_field(&s.field),
            defense_areas: s.defense_areas,
            robots,
            opponents,
            ball: s.ball.map(|b| BallEntry {
                pos: arr(b.pos),
                vel: arr(b.vel),
            }),
            time_limit_s: s.time_limit_s,
        })
    }
}

/// The message of a JSON error without the " at line L column C" that serde_json appends
/// (the error carries both as numbers, so callers print the place once, their way).
pub fn json_message(e: &serde_json::Error) -> String {
    let msg = e.to_string();
    match msg.rfind(" at line ") {
        Some(i) => msg[..i].to_string(),
        None => msg,
    }
}

/// Scenario places count robots of both arrays together; files have two arrays.
fn rename_place(place: &str, n_robots: usize) -> String {
    let Some(rest) = place.strip_prefix("robots[") else {
        return place.to_string();
    };
    let Some(end) = rest.find(']') else {
        return place.to_string();
    };
    let Ok(i) = rest[..end].parse::<usize>() else {
        return place.to_string();
    };
    let tail = &rest[end + 1..];
    if i < n_robots {
        place.to_string()
    } else {
        let tail = match tail {
            ".start" => ".pos",
            ".start_vel" => ".vel",
            t => t,
        };
        format!("opponents[{}]{tail}", i - n_robots)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const EXAMPLE: &str = r#"{"field":"division_a","defense_areas":true,
        "robots":[{"id":0,"start":[-5.75,-4.25],"start_vel":[0,0],"dest":[-0.25,4.25],"vmax":3.0,"amax":3.0}],
        "opponents":[{"pos":[-3,0],"vel":[0,0.5]}],
        "ball":{"pos":[-2,1],"vel":[0,0]},"time_limit_s":30}"#;

    #[test]
    fn the_issue_form_is_accepted() {
        let s = ScenarioFile::parse(EXAMPLE, "x.json").unwrap();
        assert_eq!(s.robots.len(), 2);
        assert_eq!(s.robots[0].dest(), Some(DVec2::new(-0.25, 4.25)));
        assert_eq!(s.robots[1].side, Side::Opponent);
        assert_eq!(s.robots[1].start_vel, DVec2::new(0.0, 0.5));
        assert_eq!(s.field, Field::DIVISION_A);
    }

    #[test]
    fn defaults_fill_optional_fields() {
        let s =
            ScenarioFile::parse(r#"{"robots":[{"start":[0,0],"dest":[1,1]}]}"#, "m.json").unwrap();
        assert_eq!(s.time_limit_s, 30.0);
        assert!(s.defense_areas);
        assert!(s.ball.is_none());
        assert_eq!(
            s.robots[0].motion,
            Motion::Planned {
                dest: DVec2::new(1.0, 1.0),
                limits: DEFAULT_LIMITS
            }
        );
    }

    #[test]
    fn custom_field_is_read() {
        let t = r#"{"field":{"length":8,"width":6,"defense_area_depth":1,"defense_area_width":2,"goal_width":1},
                    "robots":[{"start":[0,0],"dest":[1,1]}]}"#;
        let s = ScenarioFile::parse(t, "f.json").unwrap();
        assert_eq!(s.field.length, 8.0);
        assert_eq!(s.field.boundary_width, Field::DIVISION_A.boundary_width);
    }

    #[test]
    fn errors_name_file_place_and_problem() {
        let e = ScenarioFile::parse(
            "{\"robots\": [\n {\"start\": [0,0], \"dst\": [1,1]}]}",
            "a.json",
        )
        .unwrap_err()
        .to_string();
        assert!(e.starts_with("a.json: line 2"), "{e}");
        assert!(e.contains("dst"), "{e}");
        let e = ScenarioFile::parse("{\"robots\": [", "b.json")
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("b.json: line 1"), "{e}");
        let t = r#"{"robots":[{"start":[0,0],"dest":[1,1]}],"opponents":[{"pos":[9,0]}]}"#;
        let e = ScenarioFile::parse(t, "c.json").unwrap_err().to_string();
        assert!(e.contains("c.json: opponents[0].pos"), "{e}");
        let t = r#"{"robots":[{"start":[0,0],"dest":[1,1],"vmax":0}]}"#;
        let e = ScenarioFile::parse(t, "d.json").unwrap_err().to_string();
        assert!(e.contains("robots[0].limits"), "{e}");
        let e = ScenarioFile::load("/nonexistent/s.json")
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("/nonexistent/s.json: cannot read"), "{e}");
    }

    #[test]
    fn a_file_round_trips() {
        let s = ScenarioFile::parse(EXAMPLE, "x.json").unwrap();
        let f = ScenarioFile::from_scenario(&s).unwrap();
        let text = serde_json::to_string_pretty(&f).unwrap();
        let back = ScenarioFile::parse(&text, "y.json").unwrap();
        assert_eq!(back, s);
        let rows = crate::scenario::rows(3, 16);
        let text = serde_json::to_string(&ScenarioFile::from_scenario(&rows).unwrap()).unwrap();
        assert_eq!(ScenarioFile::parse(&text, "r.json").unwrap(), rows);
    }
}
