//! A situation to rate: field, pass origin (the ball), our robots, opponents, parameters.
//! This is the JSON the CLI reads (`sslplan rate --situation FILE`).

use serde::{Deserialize, Serialize};
use sslplan_trajectory::Compact;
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
        let bad = |place: String, why: String| Err(RatingError::Situation { place, why });
        let check_pos = |place: String, p: DVec2| self.check_position(place, p);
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
                    format!(
                        "speed {} m/s is not finite or above {MAX_OPPONENT_SPEED} m/s",
                        Compact(speed)
                    ),
                );
            }
        }
        self.params.validate()
    }

    /// Checks that `p` is a finite position inside the field boundary (run-off area
    /// included), the rule every position of a situation follows; `place` names it in the
    /// error.
    pub fn check_position(&self, place: String, p: DVec2) -> Result<(), RatingError> {
        let boundary = self.field_geometry().boundary();
        let bad = |why: String| Err(RatingError::Situation { place, why });
        if !p.is_finite() {
            return bad(format!("position {p} is not finite"));
        }
        if !boundary.contains(p) {
            let c = Compact;
            return bad(format!(
                "position [{}, {}] m lies outside the field boundary [{}, {}] x [{}, {}] m \
                 (positions are in metres)",
                c(p.x),
                c(p.y),
                c(boundary.min.x),
                c(boundary.max.x),
                c(boundary.min.y),
                c(boundary.max.y)
            ));
        }
        Ok(())
    }

    /// Checks points to be rated (`targets[i]`) by the rule of [`Situation::check_position`]:
    /// a point outside the field is reported, and nothing is to be rated.
    ///
    /// ```
    /// use sslplan_passing::Situation;
    /// use sslplan_world::DVec2;
    /// let s: Situation = serde_json::from_str(
    ///     r#"{"field":"division_b","origin":[0,0],"ours":[],"opponents":[]}"#).unwrap();
    /// assert!(s.validate_targets(&[DVec2::new(1.0, 1.0)]).is_ok());
    /// let e = s.validate_targets(&[DVec2::ZERO, DVec2::new(-100.0, 0.0)]).unwrap_err();
    /// assert!(e.to_string().starts_with("targets[1]: position [-100, 0] m lies outside"));
    /// ```
    pub fn validate_targets(&self, targets: &[DVec2]) -> Result<(), RatingError> {
        targets
            .iter()
            .enumerate()
            .try_for_each(|(i, &p)| self.check_position(format!("targets[{i}]"), p))
    }
}
