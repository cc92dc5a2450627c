//! The built-in simulator, the design paper's benchmark scenarios and their evaluation
//! (section 2.7).

#![warn(missing_docs)]

pub mod bench;
pub mod bounds;
pub mod file;
pub mod scenario;

pub use file::{FileError, ScenarioFile};
pub use scenario::{BallSetup, Motion, RobotSetup, Scenario, ScenarioError, Side};
pub mod contact;
pub mod dynamics;
pub mod realism;
pub mod vision;
pub mod world;
pub use world::World;
pub mod sim;
pub use sim::{RunResult, Sim, SimConfig};
pub mod eval;
pub use eval::{evaluate, Evaluation, Summary};
pub mod figures;
pub mod options;
pub use options::{EvalOptions, OptionsError, ScenarioSource};
pub mod trace;
