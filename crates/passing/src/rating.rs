//! The "one score, one strategy" rating of one pass target (paper, section 3.2): the
//! probabilities, `s_rgoal` (equation 12), `s_pass` (equation 13) and the choice of the best
//! target (equation 8).

use serde::{Deserialize, Serialize};
use sslplan_world::{BallModel, DVec2, Field, BALL_RADIUS, ROBOT_RADIUS};

use crate::corridor::{self, PassOpponent, ReachModel};
use crate::error::RatingError;
use crate::params::{PassMode, RatingParams};
use crate::rel::rel;
use crate::score_chance::{self, GoalLine};
use crate::situation::{Situation, MAX_OPPONENTS};

/// Radius of an opponent as an obstacle to the ball: robot plus ball radius (m).
pub const BLOCK_RADIUS: f64 = ROBOT_RADIUS + BALL_RADIUS;

/// Every probability and score of one pass target, each in `[0, 1]`.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Rating {
    /// `p_angle = 1 - rel(alpha, alpha_min, alpha_max)` (equation 9).
    pub p_angle: f64,
    /// `p_dist` of the redirect goal score, over pass plus shot length (equation 10).
    pub p_dist_goal: f64,
    /// `p_dist` of the pass score, over the pass length (equation 10).
    pub p_dist_pass: f64,
    /// `p_pass`, the chance that the pass is not intercepted.
    pub p_pass: f64,
    /// `p_goal`, the score chance of a shot from the target (TIGERs ETDP 2017).
    pub p_goal: f64,
    /// The redirect goal score `s_rgoal` (equation 12).
    pub s_rgoal: f64,
    /// The pass score `s_pass` (equation 13).
    pub s_pass: f64,
}

/// The strategy equation (8) picks.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Strategy {
    /// Pass to a robot that redirects the ball into the goal (`s_rgoal`).
    RedirectGoal,
    /// Pass to a robot that receives and keeps the ball (`s_pass`).
    Pass,
}

/// Equation (8): the index of the best rating and its strategy. With `G` the ratings with
/// `s_rgoal > 0`, the best is the largest `s_rgoal` in `G`, or the largest `s_pass` when `G`
/// is empty. Ties keep the first; `None` for an empty slice.
pub fn select_best(ratings: &[Rating]) -> Option<(usize, Strategy)> {
    let argmax = |key: fn(&Rating) -> f64| {
        ratings
            .iter()
            .enumerate()
            .fold(None::<(usize, f64)>, |best, (i, r)| match best {
                Some((_, b)) if b >= key(r) => best,
                _ => Some((i, key(r))),
            })
            .map(|(i, _)| i)
    };
    if ratings.iter().any(|r| r.s_rgoal > 0.0) {
        argmax(|r| r.s_rgoal).map(|i| (i, Strategy::RedirectGoal))
    } else {
        argmax(|r| r.s_pass).map(|i| (i, Strategy::Pass))
    }
}

/// A situation prepared for rating many targets: per-opponent data is computed once, each
/// [`Rater::rate`] call then allocates nothing.
#[derive(Debug, Clone)]
pub struct Rater {
    params: RatingParams,
    field: Field,
    origin: DVec2,
    goal_center: DVec2,
    goal: GoalLine,
    /// All opponent centers (shot blockers for `p_goal`).
    blockers: Vec<DVec2>,
    /// Opponents that can intercept the pass (not within `ignore_radius` of the origin).
    interceptors: Vec<PassOpponent>,
    reach: ReachModel,
    alpha_min: f64,
    alpha_max: f64,
    cos_alpha_min: f64,
    cos_alpha_max: f64,
    cos_full: f64,
    sin_full: f64,
}

impl Rater {
    /// Prepares a validated situation (see [`Situation::validate`]).
    pub fn new(situation: &Situation) -> Result<Rater, RatingError> {
        situation.validate()?;
        let opponents: Vec<(DVec2, DVec2)> =
            situation.opponents.iter().map(|o| (o.pos, o.vel)).collect();
        Rater::from_parts(
            situation.field_geometry(),
            situation.origin,
            &opponents,
            situation.params,
        )
    }

    /// Prepares a rating from its parts: the field, the pass origin (m), the opponents as
    /// `(position m, velocity m/s)` and the parameters. Checks parameters and finiteness.
    pub fn from_parts(
        field: Field,
        origin: DVec2,
        opponents: &[(DVec2, DVec2)],
        params: RatingParams,
    ) -> Result<Rater, RatingError> {
        params.validate()?;
        field.validate().map_err(|why| RatingError::Situation {
            place: "field".into(),
            why,
        })?;
        let bad = |place: String, why: &str| RatingError::Situation {
            place,
            why: why.into(),
        };
        if !origin.is_finite() {
            return Err(bad("origin".into(), "not finite"));
        }
        if opponents.len() > MAX_OPPONENTS {
            return Err(bad("opponents".into(), "more than MAX_OPPONENTS (32)"));
        }
        let mut blockers = Vec::with_capacity(opponents.len());
        let mut interceptors = Vec::with_capacity(opponents.len());
        for (i, &(pos, vel)) in opponents.iter().enumerate() {
            if !pos.is_finite() || !vel.is_finite() {
                return Err(bad(format!("opponents[{i}]"), "not finite"));
            }
            blockers.push(pos);
            let q = pos - origin;
            if q.length_squared() >= params.ignore_radius * params.ignore_radius {
                interceptors.push(PassOpponent {
                    pos,
                    q,
                    q2: q.length_squared(),
                    speed: vel.length(),
                });
            }
        }
        let alpha_min = params.alpha_min_deg.to_radians();
        let alpha_max = params.alpha_max_deg.to_radians();
        let (sin_full, cos_full) = params.goal_angle_full.sin_cos();
        Ok(Rater {
            params,
            field,
            origin,
            goal_center: field.opponent_goal_center(),
            goal: GoalLine::opponent_goal(&field),
            blockers,
            interceptors,
            reach: ReachModel {
                ball: BallModel::default(),
                receive_speed: params.receive_speed,
                opponent_acc: params.opponent_acc,
                samples: params.path_samples,
            },
            alpha_min,
            alpha_max,
            cos_alpha_min: alpha_min.cos(),
            cos_alpha_max: alpha_max.cos(),
            cos_full,
            sin_full,
        })
    }

    /// Uses `ball` as the ball model of the reach-time mode (default: [`BallModel::default`]).
    pub fn with_ball_model(mut self, ball: BallModel) -> Rater {
        self.reach.ball = ball;
        self
    }

    /// The parameters.
    pub fn params(&self) -> &RatingParams {
        &self.params
    }

    /// The field.
    pub fn field(&self) -> &Field {
        &self.field
    }

    /// The pass origin (m).
    pub fn origin(&self) -> DVec2 {
        self.origin
    }

    /// The redirect angle `alpha` (rad) at `target` between the directions back to the
    /// origin and to the opponent goal center; 0 when the target coincides with either.
    pub fn redirect_angle(&self, target: DVec2) -> f64 {
        let a = self.origin - target;
        let b = self.goal_center - target;
        let den = a.length() * b.length();
        if den <= 1e-12 {
            return 0.0;
        }
        (a.dot(b) / den).clamp(-1.0, 1.0).acos()
    }

    /// Rates one target (m). A non-finite target gets all zeros.
    #[inline]
    pub fn rate(&self, target: DVec2) -> Rating {
        if !target.is_finite() {
            return Rating::default();
        }
        let p = &self.params;
        let to_origin = self.origin - target;
        let to_goal = self.goal_center - target;
        let d_pass = to_origin.length();
        let d_shot = to_goal.length();

        // equation (9), acos only between the bounds
        let den = d_pass * d_shot;
        let p_angle = if den <= 1e-12 {
            1.0
        } else {
            let cos_alpha = to_origin.dot(to_goal) / den;
            if cos_alpha >= self.cos_alpha_min {
                1.0
            } else if cos_alpha <= self.cos_alpha_max {
                0.0
            } else {
                1.0 - rel(
                    cos_alpha.clamp(-1.0, 1.0).acos(),
                    self.alpha_min,
                    self.alpha_max,
                )
            }
        };
        // equation (10), for both scores
        let p_dist_goal = 1.0 - rel(d_pass + d_shot, 0.0, p.d_max_goal);
        let p_dist_pass = 1.0 - rel(d_pass, 0.0, p.d_max_pass);

        let p_pass = match p.pass_mode {
            PassMode::Corridor => {
                let w =
                    corridor::corridor_width(self.origin, target, &self.interceptors, BLOCK_RADIUS);
                corridor::p_pass_corridor(w, p.w_min, p.w_max)
            }
            PassMode::ReachTime => {
                let m = corridor::reach_margin(
                    self.origin,
                    target,
                    &self.interceptors,
                    BLOCK_RADIUS,
                    &self.reach,
                    p.margin_max,
                );
                rel(m, p.margin_min, p.margin_max)
            }
        };
        let p_goal = score_chance::p_goal_fast(
            target,
            &self.goal,
            &self.blockers,
            BLOCK_RADIUS,
            p.goal_angle_full,
            self.cos_full,
            self.sin_full,
        );
        // equation (12)
        let s_rgoal = p_angle * p_dist_goal * p_goal.max(p.goal_floor) * p_pass.max(p.pass_floor);
        // equation (13)
        let s_pass = p_pass * p_dist_pass;
        Rating {
            p_angle,
            p_dist_goal,
            p_dist_pass,
            p_pass,
            p_goal,
            s_rgoal,
            s_pass,
        }
    }
}
