//! sslplan-passing: the pass target rating of the design paper (TIGERs Mannheim ETDP 2019,
//! section 3, "one score, one strategy"): the redirect goal score `s_rgoal` (equation 12), the
//! pass score `s_pass` (equation 13), the choice of the best pass target (equation 8), pass
//! target candidates around our robots (TIGERs ETDP 2017), and field-wide heatmaps.
//!
//! SI units: m, s, rad (degrees only in parameter keys ending in `_deg`). We attack the goal
//! at positive x.
//!
//! ```
//! use sslplan_passing::{Rater, Situation};
//! let situation: Situation = serde_json::from_str(
//!     r#"{"field":"division_a","origin":[0,0],"ours":[{"id":1,"pos":[5,3]}],
//!         "opponents":[{"pos":[2,-1],"vel":[0,0]}]}"#,
//! ).unwrap();
//! let rater = Rater::new(&situation).unwrap();
//! // 77 deg redirect angle at (5, 3), 9 m pass plus shot, a free corridor
//! let r = rater.rate(sslplan_world::DVec2::new(5.0, 3.0));
//! assert!(r.s_rgoal > 0.0 && r.s_pass > 0.0);
//! ```

#![warn(missing_docs)]

mod corridor;
pub mod error;
pub mod grid;
pub mod heatmap;
pub mod params;
pub mod rating;
pub mod rel;
pub mod score_chance;
pub mod situation;
pub mod targets;

pub use error::RatingError;
pub use grid::{Grid, Score};
pub use params::{PassMode, RatingParams};
pub use rating::{select_best, Rater, Rating, Strategy, BLOCK_RADIUS};
pub use rel::rel;
pub use score_chance::{free_goal_angle, p_goal, GoalLine};
pub use situation::{Opponent, OurRobot, Situation, MAX_OPPONENTS};
pub use sslplan_world::RobotId;
pub use targets::{best_pass_target, pass_targets, PassTarget};
