//! A situation to rate: field, pass origin (the ball), our robots, opponents, parameters.
//! This is the JSON the CLI reads (`sslplan rate --situation FILE`).

use serde::{Deserialize, Serialize};
use sslplan_world::{DVec2, Division, Field, RobotId};

use crate::error::RatingError;
use crate::params::RatingParams;

/// Most opponents a situation may hold (the league plays 11; the paper's stress test 16).
pub const MAX_OPPONENTS: usize = 32;
/// Most of our robots a situation may hold.
pub const MAX_OURS: usize = 32;
/// Fastest plausible opponent speed (m/s); faster is rejected as a unit error.
pub const MAX_OPPONENT_SPEED: f64 = 20.0;

/// One of our robots, a potential pass receiver.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OurRobot {
    /// Robot id as SSL-Vision reports it.
    pub id: RobotId,
    /// Position (m).
    pub pos: DVec2,
}

/// An opponent robot.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Opponent {
    /// Position (m).
    pub pos: DVec2,
    /// Velocity (m/s); only the reach-time pass mode uses it. Default zero.
    #[serde(default)]
    pub vel: DVec2,
}

/// The situation: we attack the opponent goal at positive x.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Situation {
    /// Which field (`"division_a"` or `"division_b"`).
    pub field: Division,
    /// The pass origin, normally the ball (m).
    pub origin: DVec2,
    /// Our robots (potential receivers; one standing at the origin is the passer).
    #[serde(default)]
    pub ours: Vec<OurRobot>,
    /// The opponents.
    #[serde(default)]
    pub opponents: Vec<Opponent>,
    /// Rating parameters; each key given overrides its default.
    #[serde(default)]
    pub params: RatingParams,
}

impl Situation {
    /// The field geometry of [`Situation::field`].
    pub fn field_geometry(&self) -> Field {
        Field::of(self.field)
    }

    /// Checks that every position lies inside the field boundary, velocities are plausible,
    /// robot ids are unique and parameters are in range. The error names the place.
    pub fn validate(&self) -> Result<(), RatingError> {
        let boundary = self.field_geometry().boundary();
        let bad = |place: String, why: String| Err(RatingError::Situation { place, why });
        let check_pos = |place: String, p: DVec2| {
            if !p.is_finite() {
                return bad(place, format!("position {p} is not finite"));
            }
            if !boundary.contains(p) {
                return bad(
                    place,
                    format!(
                        "position [{}, {}] m lies outside the field boundary \
                         [{}, {}] x [{}, {}] m (positions are in metres)",
                        p.x, p.y, boundary.min.x, boundary.max.x, boundary.min.y, boundary.max.y
                    ),
                );
            }
            Ok(())
        };
        check_pos("origin".into(), self.origin)?;
        if self.ours.len() > MAX_OURS {
            return bad(
                "ours".into(),
                format!("{} robots, at most {MAX_OURS}", self.ours.len()),
            );
        }
        if self.opponents.len() > MAX_OPPONENTS {
            return bad(
                "opponents".into(),
                format!("{} robots, at most {MAX_OPPONENTS}", self.opponents.len()),
            );
        }
        for (i, r) in self.ours.iter().enumerate() {
            check_pos(format!("ours[{i}].pos"), r.pos)?;
            if let Some(j) = self.ours[..i].iter().position(|o| o.id == r.id) {
                return bad(
                    format!("ours[{i}].id"),
                    format!("id {} already used by ours[{j}]", r.id),
                );
            }
        }
        for (i, o) in self.opponents.iter().enumerate() {
            check_pos(format!("opponents[{i}].pos"), o.pos)?;
            let speed = o.vel.length();
            if !(speed.is_finite() && speed <= MAX_OPPONENT_SPEED) {
                return bad(
                    format!("opponents[{i}].vel"),
                    format!("speed {speed} m/s is not finite or above {MAX_OPPONENT_SPEED} m/s"),
                );
            }
        }
        self.params.validate()
    }
}
