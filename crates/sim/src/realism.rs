//! Realism profiles: how far the simulated world is from the ideal one, in one place. A
//! profile sets the vision noise, delays and losses, the cameras and their seams, lost
//! robot commands and the robots' response lag; `ideal` has none of them, `realistic`
//! takes the ER-Force simulator's realistic setting (robotics-erlangen/framework,
//! `config/simulator-realism/Realistic.txt`; the simulation protocol's
//! `RealismConfigErForce`), and `realistic-seam` adds a camera seam (issue 17). Custom
//! profiles are JSON files (see [`Realism::parse_json`]).
//!
//! | field | ideal | realistic | source |
//! |---|---|---|---|
//! | `robot_pos_sigma_m` | 0 | 0.0014 | ER-Force `stddev_robot_p` |
//! | `ball_pos_sigma_m` | 0 | 0.0014 | ER-Force `stddev_ball_p` |
//! | `robot_angle_sigma_rad` | 0 | 0.01 | ER-Force `stddev_robot_phi` |
//! | `vision_delay_s` | 0 | 0.035 | ER-Force `vision_delay` |
//! | `processing_delay_s` | 0 | 0.005 | ER-Force `vision_processing_time` |
//! | `vision_rate_hz` | 100 | 60 | SSL-Vision cameras run at 60 to 75 Hz |
//! | `command_loss` | 0 | 0.03 | ER-Force `robot_command_loss` |
//! | `ball_missing` | 0 | 0.05 | assumed: the ball is missed in some frames |
//! | `cameras` | 1 | 2 | halves of the field, as in Division B |
//! | `camera_overlap_m` | 0 | 1.0 | ER-Force `camera_overlap` |
//! | `camera_offset_m` | 0 | 0 (`realistic-seam`: 0.02) | issue 17: calibration mismatch at the seam |
//! | `response_lag_s` | 0 | 0.02 | assumed: a robot's velocity loop |

use rand::Rng;
use serde::{Deserialize, Serialize};
use thiserror::Error;

/// A realism profile (SI).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Realism {
    /// Gaussian noise of every robot detection's position, per axis (m).
    pub robot_pos_sigma_m: f64,
    /// Gaussian noise of every ball detection's position, per axis (m).
    pub ball_pos_sigma_m: f64,
    /// Gaussian noise of every robot detection's orientation (rad).
    pub robot_angle_sigma_rad: f64,
    /// Time from capture to the frame's arrival at the AI (s).
    pub vision_delay_s: f64,
    /// Processing time of the vision system, added to the delay (s).
    pub processing_delay_s: f64,
    /// Camera frames per second (Hz); every camera captures at once.
    pub vision_rate_hz: f64,
    /// Share of robot commands lost on the way to the robot (0..1).
    pub command_loss: f64,
    /// Share of ball detections missing from a camera frame (0..1).
    pub ball_missing: f64,
    /// Cameras: 1 (whole field), 2 (halves, split at x = 0) or 4 (quadrants).
    pub cameras: u32,
    /// Width of the strip around each split in which neighbouring cameras both see (m).
    pub camera_overlap_m: f64,
    /// Every camera's detections are shifted this far towards the camera (m), so that two
    /// cameras see the same robot this far apart at the seam.
    pub camera_offset_m: f64,
    /// Time constant of a robot's first-order response to a new command (s).
    pub response_lag_s: f64,
}

/// A profile value out of its bounds, or a file that is not a profile.
#[derive(Debug, Error, PartialEq)]
pub enum RealismError {
    /// No profile of this name.
    #[error("unknown realism profile '{0}': use one of {names} or a JSON file", names = NAMES.join(", "))]
    Unknown(String),
    /// A value out of its bounds.
    #[error("realism: {field} must be in [{lo}, {hi}] {unit}, got {value}")]
    OutOfBounds {
        /// Field name.
        field: &'static str,
        /// The value.
        value: f64,
        /// Lowest allowed.
        lo: f64,
        /// Highest allowed.
        hi: f64,
        /// Unit.
        unit: &'static str,
    },
    /// Not 1, 2 or 4 cameras.
    #[error("realism: cameras must be 1, 2 or 4, got {0}")]
    Cameras(u32),
    /// Malformed JSON.
    #[error("realism file {file}: {message}")]
    Json {
        /// Where it came from.
        file: String,
        /// What is wrong.
        message: String,
    },
}

/// The named profiles.
pub const NAMES: [&str; 3] = ["ideal", "realistic", "realistic-seam"];

impl Realism {
    /// No noise, no delay, no loss, one camera, 100 Hz.
    pub const IDEAL: Realism = Realism {
        robot_pos_sigma_m: 0.0,
        ball_pos_sigma_m: 0.0,
        robot_angle_sigma_rad: 0.0,
        vision_delay_s: 0.0,
        processing_delay_s: 0.0,
        vision_rate_hz: 100.0,
        command_loss: 0.0,
        ball_missing: 0.0,
        cameras: 1,
        camera_overlap_m: 0.0,
        camera_offset_m: 0.0,
        response_lag_s: 0.0,
    };

    /// The ER-Force simulator's realistic setting and what a real field adds (module doc).
    pub const REALISTIC: Realism = Realism {
        robot_pos_sigma_m: 0.0014,
        ball_pos_sigma_m: 0.0014,
        robot_angle_sigma_rad: 0.01,
        vision_delay_s: 0.035,
        processing_delay_s: 0.005,
        vision_rate_hz: 60.0,
        command_loss: 0.03,
        ball_missing: 0.05,
        cameras: 2,
        camera_overlap_m: 1.0,
        camera_offset_m: 0.0,
        response_lag_s: 0.02,
    };

    /// [`Realism::REALISTIC`] with a camera seam: each camera's detections 2 cm towards
    /// the camera, so a robot in the 1 m overlap around x = 0 is seen twice, 4 cm apart.
    pub const REALISTIC_SEAM: Realism = Realism {
        camera_offset_m: 0.02,
        ..Realism::REALISTIC
    };

    /// The profile named `name` (see [`NAMES`]).
    pub fn named(name: &str) -> Result<Realism, RealismError> {
        match name {
            "ideal" => Ok(Realism::IDEAL),
            "realistic" => Ok(Realism::REALISTIC),
            "realistic-seam" => Ok(Realism::REALISTIC_SEAM),
            _ => Err(RealismError::Unknown(name.to_string())),
        }
    }

    /// A profile from JSON: an object with `base` (a profile name, default `ideal`) and any
    /// fields to override, e.g. `{"base": "realistic", "command_loss": 0.1}`; validated.
    pub fn parse_json(json: &str, file: &str) -> Result<Realism, RealismError> {
        let err = |message: String| RealismError::Json {
            file: file.to_string(),
            message,
        };
        let mut v: serde_json::Value =
            serde_json::from_str(json).map_err(|e| err(e.to_string()))?;
        let obj = v
            .as_object_mut()
            .ok_or_else(|| err("expected a JSON object".into()))?;
        let base = match obj.remove("base") {
            None => Realism::IDEAL,
            Some(serde_json::Value::String(s)) => Realism::named(&s)?,
            Some(_) => return Err(err("base must be a profile name".into())),
        };
        let mut merged = serde_json::to_value(base).map_err(|e| err(e.to_string()))?;
        if let Some(m) = merged.as_object_mut() {
            for (k, x) in std::mem::take(obj) {
                m.insert(k, x);
            }
        }
        let r: Realism = serde_json::from_value(merged).map_err(|e| err(e.to_string()))?;
        r.validate()?;
        Ok(r)
    }

    /// A profile by name, or from the JSON file at that path when it ends in `.json`.
    pub fn load(name_or_file: &str) -> Result<Realism, RealismError> {
        if !name_or_file.ends_with(".json") {
            return Realism::named(name_or_file);
        }
        let text = std::fs::read_to_string(name_or_file).map_err(|e| RealismError::Json {
            file: name_or_file.to_string(),
            message: e.to_string(),
        })?;
        Realism::parse_json(&text, name_or_file)
    }

    /// Checks every value against plausible bounds.
    pub fn validate(&self) -> Result<(), RealismError> {
        let checks: [(&'static str, f64, f64, f64, &'static str); 11] = [
            ("robot_pos_sigma_m", self.robot_pos_sigma_m, 0.0, 0.1, "m"),
            ("ball_pos_sigma_m", self.ball_pos_sigma_m, 0.0, 0.1, "m"),
            (
                "robot_angle_sigma_rad",
                self.robot_angle_sigma_rad,
                0.0,
                1.0,
                "rad",
            ),
            ("vision_delay_s", self.vision_delay_s, 0.0, 1.0, "s"),
            ("processing_delay_s", self.processing_delay_s, 0.0, 1.0, "s"),
            ("vision_rate_hz", self.vision_rate_hz, 10.0, 1000.0, "Hz"),
            ("command_loss", self.command_loss, 0.0, 1.0, ""),
            ("ball_missing", self.ball_missing, 0.0, 1.0, ""),
            ("camera_overlap_m", self.camera_overlap_m, 0.0, 5.0, "m"),
            ("camera_offset_m", self.camera_offset_m, 0.0, 0.5, "m"),
            ("response_lag_s", self.response_lag_s, 0.0, 1.0, "s"),
        ];
        for (field, value, lo, hi, unit) in checks {
            if !(value.is_finite() && value >= lo && value <= hi) {
                return Err(RealismError::OutOfBounds {
                    field,
                    value,
                    lo,
                    hi,
                    unit,
                });
            }
        }
        if !matches!(self.cameras, 1 | 2 | 4) {
            return Err(RealismError::Cameras(self.cameras));
        }
        Ok(())
    }

    /// Time from capture to arrival at the AI (s).
    pub fn total_delay_s(&self) -> f64 {
        self.vision_delay_s + self.processing_delay_s
    }

    /// Whether the next robot command is lost (a draw from `rng` when loss is on).
    pub fn command_lost(&self, rng: &mut impl Rng) -> bool {
        self.command_loss > 0.0 && rng.random::<f64>() < self.command_loss
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn named_profiles_are_valid_and_ideal_has_nothing() {
        for n in NAMES {
            Realism::named(n).unwrap().validate().unwrap();
        }
        let i = Realism::IDEAL;
        assert_eq!(
            i.total_delay_s() + i.command_loss + i.robot_pos_sigma_m,
            0.0
        );
        assert!((Realism::REALISTIC.total_delay_s() - 0.040).abs() < 1e-12);
        assert!(matches!(Realism::named("x"), Err(RealismError::Unknown(_))));
    }

    #[test]
    fn json_overrides_a_base_and_bad_values_are_rejected() {
        let r = Realism::parse_json(r#"{"base": "realistic", "command_loss": 0.1}"#, "f").unwrap();
        assert_eq!(r.command_loss, 0.1);
        assert_eq!(r.vision_delay_s, 0.035);
        let r = Realism::parse_json(r#"{"cameras": 4}"#, "f").unwrap();
        assert_eq!((r.cameras, r.robot_pos_sigma_m), (4, 0.0));
        let e = Realism::parse_json(r#"{"command_loss": 1.5}"#, "f").unwrap_err();
        assert!(
            e.to_string().contains("command_loss must be in [0, 1]"),
            "{e}"
        );
        let e = Realism::parse_json(r#"{"cameras": 3}"#, "f").unwrap_err();
        assert_eq!(e, RealismError::Cameras(3));
        let e = Realism::parse_json(r#"{"noise": 1}"#, "f").unwrap_err();
        assert!(e.to_string().contains("unknown field"), "{e}");
        assert!(Realism::parse_json("[1]", "f").is_err());
        assert!(Realism::parse_json("{", "f").is_err());
    }

    #[test]
    fn command_loss_draws_at_its_rate() {
        use rand::SeedableRng;
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
        let n = 100_000;
        let lost = (0..n)
            .filter(|_| Realism::REALISTIC.command_lost(&mut rng))
            .count();
        // 3 % of 100,000: standard deviation sqrt(n p (1 - p)) = 54.
        assert!((lost as f64 - 3000.0).abs() < 300.0, "{lost}");
        assert!(!Realism::IDEAL.command_lost(&mut rng));
    }
}
