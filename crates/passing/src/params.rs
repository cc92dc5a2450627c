//! Tunable parameters of the rating, with the defaults of issue 5 and the design paper.

use serde::{Deserialize, Serialize};

use crate::error::RatingError;

/// How the pass probability `p_pass` is computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PassMode {
    /// The paper's free corridor: the smallest clearance `w` between an opponent and the
    /// segment origin -> target, `p_pass = rel(w, w_min, w_max)`.
    #[default]
    Corridor,
    /// Beyond the paper: the smallest time margin between an opponent reaching the ball's path
    /// and the ball passing there on the two-phase ball model,
    /// `p_pass = rel(margin, margin_min, margin_max)`.
    ReachTime,
}

/// Parameters of the pass target rating (SI units; angles in degrees where the key says so).
///
/// Every field has a default, so JSON may give any subset; unknown keys are an error.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RatingParams {
    /// Redirect angle up to which `p_angle` is 1 (deg). Default 45 (paper, equation 9).
    pub alpha_min_deg: f64,
    /// Largest acceptable redirect angle `alpha_max` (deg). Default 100.
    pub alpha_max_deg: f64,
    /// `d_max` of `p_dist` for the redirect goal score: pass plus shot length (m). Default 12.
    pub d_max_goal: f64,
    /// `d_max` of `p_dist` for the pass score: pass length (m). Default 9.
    pub d_max_pass: f64,
    /// Corridor width at which `p_pass` starts to rise above 0 (m). Default 0.
    pub w_min: f64,
    /// Corridor width at which `p_pass` reaches 1 (m). Default 1.
    pub w_max: f64,
    /// Opponents closer than this to the pass origin are ignored by `p_pass` (m). Default 0.3.
    pub ignore_radius: f64,
    /// Free goal angle at which `p_goal` reaches 1 (rad). Default 0.2 (TIGERs ETDP 2017).
    pub goal_angle_full: f64,
    /// Lower bound of `p_goal` inside `s_rgoal` (equation 12). Default 0.75.
    pub goal_floor: f64,
    /// Lower bound of `p_pass` inside `s_rgoal` (equation 12). Default 0.75.
    pub pass_floor: f64,
    /// How `p_pass` is computed. Default `corridor` (the paper's).
    pub pass_mode: PassMode,
    /// Reach-time mode: speed the ball should still have at the target (m/s). Default 3.5.
    pub receive_speed: f64,
    /// Reach-time mode: opponent acceleration of the motion model (m/s^2). Default 3.
    pub opponent_acc: f64,
    /// Reach-time mode: time margin at which `p_pass` starts to rise above 0 (s). Default 0.
    pub margin_min: f64,
    /// Reach-time mode: time margin at which `p_pass` reaches 1 (s). Default 0.5.
    pub margin_max: f64,
    /// Reach-time mode: points sampled along the ball's path per target. Default 12.
    pub path_samples: u32,
}

impl Default for RatingParams {
    fn default() -> Self {
        RatingParams {
            alpha_min_deg: 45.0,
            alpha_max_deg: 100.0,
            d_max_goal: 12.0,
            d_max_pass: 9.0,
            w_min: 0.0,
            w_max: 1.0,
            ignore_radius: 0.3,
            goal_angle_full: 0.2,
            goal_floor: 0.75,
            pass_floor: 0.75,
            pass_mode: PassMode::Corridor,
            receive_speed: 3.5,
            opponent_acc: 3.0,
            margin_min: 0.0,
            margin_max: 0.5,
            path_samples: 12,
        }
    }
}

impl RatingParams {
    /// Checks every parameter is finite and in range; the error names the first bad key.
    pub fn validate(&self) -> Result<(), RatingError> {
        let bad = |key: &'static str, value: f64, why: &'static str| {
            Err(RatingError::Param { key, value, why })
        };
        let finite = [
            ("alpha_min_deg", self.alpha_min_deg),
            ("alpha_max_deg", self.alpha_max_deg),
            ("d_max_goal", self.d_max_goal),
            ("d_max_pass", self.d_max_pass),
            ("w_min", self.w_min),
            ("w_max", self.w_max),
            ("ignore_radius", self.ignore_radius),
            ("goal_angle_full", self.goal_angle_full),
            ("goal_floor", self.goal_floor),
            ("pass_floor", self.pass_floor),
            ("receive_speed", self.receive_speed),
            ("opponent_acc", self.opponent_acc),
            ("margin_min", self.margin_min),
            ("margin_max", self.margin_max),
        ];
        for (key, value) in finite {
            if !value.is_finite() {
                return bad(key, value, "must be finite");
            }
        }
        if !(0.0..=180.0).contains(&self.alpha_min_deg) {
            return bad("alpha_min_deg", self.alpha_min_deg, "must be in [0, 180]");
        }
        if !(self.alpha_min_deg..=180.0).contains(&self.alpha_max_deg) {
            return bad(
                "alpha_max_deg",
                self.alpha_max_deg,
                "must be in [alpha_min_deg, 180]",
            );
        }
        for (key, value) in [
            ("d_max_goal", self.d_max_goal),
            ("d_max_pass", self.d_max_pass),
            ("goal_angle_full", self.goal_angle_full),
            ("opponent_acc", self.opponent_acc),
        ] {
            if value <= 0.0 {
                return bad(key, value, "must be > 0");
            }
        }
        if self.goal_angle_full >= std::f64::consts::PI {
            return bad("goal_angle_full", self.goal_angle_full, "must be < pi");
        }
        if self.w_max < self.w_min {
            return bad("w_max", self.w_max, "must be >= w_min");
        }
        if self.margin_max < self.margin_min {
            return bad("margin_max", self.margin_max, "must be >= margin_min");
        }
        for (key, value) in [
            ("ignore_radius", self.ignore_radius),
            ("receive_speed", self.receive_speed),
        ] {
            if value < 0.0 {
                return bad(key, value, "must be >= 0");
            }
        }
        for (key, value) in [
            ("goal_floor", self.goal_floor),
            ("pass_floor", self.pass_floor),
        ] {
            if !(0.0..=1.0).contains(&value) {
                return bad(key, value, "must be in [0, 1]");
            }
        }
        if self.path_samples == 0 || self.path_samples > 1000 {
            return bad(
                "path_samples",
                f64::from(self.path_samples),
                "must be in 1..=1000",
            );
        }
        Ok(())
    }
}
