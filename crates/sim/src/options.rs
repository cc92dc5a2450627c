//! The settings of an evaluation as `sslplan evaluate` takes them, checked and turned into an
//! [`Evaluation`] in one place, so the CLI and the Python package run the same code path and
//! give the same errors.

use crate::eval::{evaluate_observed, Evaluation, Summary};
use crate::file::FileError;
use crate::scenario::{self, Scenario};
use crate::sim::{Noise, RunResult};
use crate::{ScenarioFile, SimConfig};
use sslplan_planner::{PlannerParams, Sampling, TeamModel};
use sslplan_trajectory::Compact;
use std::io::Write;

/// Makes the scenario of one run from its seed.
pub type MakeScenario = Box<dyn Fn(u64) -> Scenario + Sync + Send>;

/// Why an evaluation cannot start or could not finish. The messages name the CLI's flags
/// (the Python package's keyword arguments have the same names without the dashes).
#[derive(Debug, thiserror::Error)]
pub enum OptionsError {
    /// A setting is out of range.
    #[error("{0}")]
    Invalid(String),
    /// The scenario file could not be used.
    #[error(transparent)]
    File(#[from] FileError),
    /// The worker threads could not be started.
    #[error("cannot start the worker threads: {0}")]
    Threads(String),
    /// Writing the trace failed.
    #[error("cannot write the trace: {0}")]
    Trace(#[from] std::io::Error),
}

/// A scenario by name: `random`, `wall`, `rows`, a file path, or scenario-file JSON text.
pub struct ScenarioSource {
    /// The name the summary reports.
    pub name: String,
    /// The scenario of each run's seed.
    pub make: MakeScenario,
}

impl ScenarioSource {
    /// `random` (the paper's 1000 crowded constellations), `wall`, `rows` (16 vs 16) or the
    /// path of a scenario JSON file (read and checked now).
    pub fn load(name: &str) -> Result<ScenarioSource, FileError> {
        let make: MakeScenario = match name {
            "random" => Box::new(scenario::random),
            "wall" => Box::new(|_| scenario::wall()),
            "rows" => Box::new(|seed| scenario::rows(seed, 16)),
            path => {
                let s = ScenarioFile::load(path)?;
                Box::new(move |_| s.clone())
            }
        };
        Ok(ScenarioSource {
            name: name.to_string(),
            make,
        })
    }

    /// A scenario given as the JSON text of a scenario file; `name` names it in the summary
    /// and in errors.
    pub fn parse(name: &str, json: &str) -> Result<ScenarioSource, FileError> {
        let s = ScenarioFile::parse(json, name)?;
        Ok(ScenarioSource {
            name: name.to_string(),
            make: Box::new(move |_| s.clone()),
        })
    }
}

/// Every setting of `sslplan evaluate` but the scenario and the outputs; `Default` is the
/// CLI's defaults.
#[derive(Debug, Clone, PartialEq)]
pub struct EvalOptions {
    /// Number of runs; `None`: 1000 for `random`, 1 otherwise. Run `r` uses seed `seed + r`.
    pub runs: Option<usize>,
    /// Base seed.
    pub seed: u64,
    /// Worker threads; `None`: all cores.
    pub threads: Option<usize>,
    /// Measured position noise per axis (m, standard deviation).
    pub noise_pos: f64,
    /// Measured velocity noise per axis (m/s, standard deviation).
    pub noise_vel: f64,
    /// Execute every plan one tick late.
    pub delay: bool,
    /// Intermediate destinations: `systematic` or `random`.
    pub sampling: String,
    /// Time limit of every run (s); `None`: the scenario's.
    pub time_limit: Option<f64>,
    /// Ignore the planner's safety verdicts.
    pub no_safety: bool,
    /// Use the priority map.
    pub priority_map: bool,
    /// Opponents' motion model acceleration (m/s^2).
    pub opponent_acc: Option<f64>,
    /// Opponents' motion model horizon for a resting opponent (s).
    pub opponent_horizon: Option<f64>,
    /// Opponents' motion model horizon at 1 m/s and faster (s).
    pub opponent_moving_horizon: Option<f64>,
    /// Extra opponent radius per speed (m per m/s).
    pub opponent_speed_margin: Option<f64>,
    /// Margin around planner-controlled own robots (m).
    pub own_margin: Option<f64>,
    /// How far inside the field lines robots' centres stay (m; negative: into the run-off
    /// area); `None`: the team model's.
    pub border_margin: Option<f64>,
}

impl Default for EvalOptions {
    fn default() -> Self {
        EvalOptions {
            runs: None,
            seed: 0,
            threads: None,
            noise_pos: 0.0,
            noise_vel: 0.0,
            delay: false,
            sampling: "systematic".into(),
            time_limit: None,
            no_safety: false,
            priority_map: false,
            opponent_acc: None,
            opponent_horizon: None,
            opponent_moving_horizon: None,
            opponent_speed_margin: None,
            own_margin: None,
            border_margin: None,
        }
    }
}

/// A checked evaluation, ready to run.
pub struct Prepared {
    /// Scenario name.
    pub name: String,
    /// Number of runs.
    pub runs: usize,
    /// Worker threads.
    pub threads: usize,
    /// Base seed.
    pub seed: u64,
    /// Simulator settings.
    pub config: SimConfig,
    make: Box<dyn Fn(u64) -> Scenario + Sync + Send>,
}

fn invalid(msg: String) -> OptionsError {
    OptionsError::Invalid(msg)
}

/// Longest `--time-limit` (s), as for scenario files.
const MAX_TIME_LIMIT_S: f64 = 3600.0;
/// Most worker threads.
const MAX_THREADS: usize = 256;

/// Upper bounds of the numeric flags: far beyond anything physical (SSL-Vision's position
/// noise is a few mm, so 0.1 m is a stress test already; SSL robots accelerate at a few
/// m/s^2), so a unit error or a typo is rejected before anything runs instead of blowing up
/// the planner's work (1 m of noise made single planning calls search 10,000 trajectories).
/// (flag, value, lowest, highest, unit)
fn flag_bounds(o: &EvalOptions) -> [(&'static str, Option<f64>, f64, f64, &'static str); 8] {
    use crate::bounds::MAX_ROBOT_ACC;
    [
        ("--noise-pos", Some(o.noise_pos), 0.0, 0.1, "m"),
        ("--noise-vel", Some(o.noise_vel), 0.0, 1.0, "m/s"),
        (
            "--opponent-acc",
            o.opponent_acc,
            0.0,
            MAX_ROBOT_ACC,
            "m/s^2",
        ),
        ("--opponent-horizon", o.opponent_horizon, 0.0, 5.0, "s"),
        (
            "--opponent-moving-horizon",
            o.opponent_moving_horizon,
            0.0,
            5.0,
            "s",
        ),
        (
            "--opponent-speed-margin",
            o.opponent_speed_margin,
            0.0,
            1.0,
            "m per m/s",
        ),
        ("--own-margin", o.own_margin, 0.0, 0.5, "m"),
        ("--time-limit", o.time_limit, 0.0, MAX_TIME_LIMIT_S, "s"),
    ]
}

/// Checks every numeric flag against [`flag_bounds`] (`--time-limit` must be above 0).
fn check_flags(o: &EvalOptions) -> Result<(), OptionsError> {
    for (name, value, lo, hi, unit) in flag_bounds(o) {
        let Some(v) = value else { continue };
        let above_lo = if name == "--time-limit" {
            v > lo
        } else {
            v >= lo
        };
        if !(v.is_finite() && above_lo && v <= hi) {
            let low = if name == "--time-limit" { "(0" } else { "[0" };
            return Err(invalid(format!(
                "{name} must be a number in {low}, {hi}] {unit}, got {}",
                Compact(v)
            )));
        }
    }
    if let Some(t) = o.threads {
        if t > MAX_THREADS {
            return Err(invalid(format!(
                "--threads must be at most {MAX_THREADS}, got {t}"
            )));
        }
    }
    Ok(())
}

impl EvalOptions {
    /// Checks every setting and the scenario of the first run.
    pub fn prepare(&self, source: ScenarioSource) -> Result<Prepared, OptionsError> {
        let ScenarioSource { name, make } = source;
        let runs = self.runs.unwrap_or(if name == "random" { 1000 } else { 1 });
        if runs == 0 {
            return Err(invalid("--runs must be at least 1".into()));
        }
        let threads = self
            .threads
            .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
        if threads == 0 {
            return Err(invalid("--threads must be at least 1".into()));
        }
        check_flags(self)?;
        let config = self.config()?;
        let time_limit = self.time_limit;
        let make = Box::new(move |seed: u64| {
            let mut s = make(seed);
            if let Some(t) = time_limit {
                s.time_limit_s = t;
            }
            s
        });
        // Check every scenario before anything runs (files are checked on loading).
        make(self.seed)
            .validate()
            .map_err(|e| invalid(format!("scenario {name}: {e}")))?;
        Ok(Prepared {
            name,
            runs,
            threads,
            seed: self.seed,
            config,
            make,
        })
    }

    /// The simulator settings of these options.
    fn config(&self) -> Result<SimConfig, OptionsError> {
        let mut planner = PlannerParams::default();
        planner.sampling = match self.sampling.as_str() {
            "systematic" => Sampling::Systematic,
            "random" => Sampling::Random,
            other => {
                return Err(invalid(format!(
                    "--sampling must be systematic or random, got {other}"
                )))
            }
        };
        let mut team = TeamModel::default();
        team.planner = planner;
        team.priority_map = self.priority_map;
        let o = &mut team.opponent;
        o.acc = self.opponent_acc.unwrap_or(o.acc);
        o.horizon = self.opponent_horizon.unwrap_or(o.horizon);
        o.moving_horizon = self.opponent_moving_horizon.unwrap_or(o.moving_horizon);
        o.speed_margin = self.opponent_speed_margin.unwrap_or(o.speed_margin);
        team.own_planned_margin = self.own_margin.unwrap_or(team.own_planned_margin);
        team.border_margin = self.border_margin.unwrap_or(team.border_margin);
        team.validate()
            .map_err(|e| invalid(format!("invalid team model: {e}")))?;
        Ok(SimConfig {
            team,
            noise: (self.noise_pos > 0.0 || self.noise_vel > 0.0).then_some(Noise {
                pos_sigma: self.noise_pos,
                vel_sigma: self.noise_vel,
            }),
            execution_delay: self.delay,
            apply_safety: !self.no_safety,
            ..SimConfig::default()
        })
    }
}

impl Prepared {
    /// The evaluation to run (borrows the scenario maker).
    pub fn evaluation(&self) -> Evaluation<'_> {
        Evaluation {
            name: self.name.clone(),
            scenario: &*self.make,
            runs: self.runs,
            seed: self.seed,
            config: self.config,
        }
    }

    /// The scenario of run `run` (from seed `seed + run`), with the time limit applied.
    pub fn scenario(&self, run: usize) -> Scenario {
        (self.make)(self.seed.wrapping_add(run as u64))
    }

    /// Runs every run on a pool of [`Prepared::threads`] workers, calling `progress` after
    /// each run and writing traces to `trace` when given.
    pub fn run(
        &self,
        trace: Option<&mut (dyn Write + Send)>,
        progress: &(dyn Fn() + Sync),
    ) -> Result<(Summary, Vec<RunResult>), OptionsError> {
        self.run_observed(trace, progress, None)
    }

    /// [`Prepared::run`], with every tick of every run shown to `observe` as it is
    /// computed (the live view of an evaluation).
    pub fn run_observed(
        &self,
        trace: Option<&mut (dyn Write + Send)>,
        progress: &(dyn Fn() + Sync),
        observe: Option<crate::eval::Observer<'_>>,
    ) -> Result<(Summary, Vec<RunResult>), OptionsError> {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(self.threads)
            .build()
            .map_err(|e| OptionsError::Threads(e.to_string()))?;
        let ev = self.evaluation();
        Ok(pool.install(|| evaluate_observed(&ev, self.threads, trace, progress, observe))?)
    }
}
