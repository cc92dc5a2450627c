//! `evaluate`: `sslplan evaluate` from Python, through the sim crate's [`EvalOptions`] (the
//! CLI's code path), with the same summary as `--json`.

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

use pyo3::prelude::*;
use sslplan_sim::{EvalOptions, ScenarioSource};

use crate::convert::{as_path, from_json, to_json, value_error};

/// The `scenario` argument: a `str` (name or path) or any other object (a path-like or a
/// scenario-file dict).
#[derive(FromPyObject)]
pub(crate) enum ScenarioArg {
    /// A name or a path.
    Name(String),
    /// A path-like or a dict.
    Other(Py<PyAny>),
}

impl ScenarioArg {
    pub(crate) fn source(&self, py: Python<'_>) -> PyResult<ScenarioSource> {
        match self {
            ScenarioArg::Name(name) => ScenarioSource::load(name).map_err(value_error),
            ScenarioArg::Other(obj) => scenario_source(py, obj.bind(py)),
        }
    }
}

/// The scenario: a name (`random`, `wall`, `rows`), a file path or a scenario-file dict.
pub(crate) fn scenario_source(py: Python<'_>, obj: &Bound<'_, PyAny>) -> PyResult<ScenarioSource> {
    match as_path(obj)? {
        Some(name) => ScenarioSource::load(&name).map_err(value_error),
        None => ScenarioSource::parse("<dict>", &to_json(py, obj)?).map_err(value_error),
    }
}

/// Runs the paper's evaluation on the built-in simulator; see the stubs for the arguments.
#[pyfunction]
#[pyo3(signature = (
    scenario=ScenarioArg::Name("random".to_string()), runs=None, seed=0,
    threads=None, *, progress=None, noise_pos=0.0, noise_vel=0.0, delay=false,
    sampling="systematic".to_string(), time_limit=None, apply_safety=true, no_safety=false,
    priority_map=false, opponent_acc=None, opponent_horizon=None,
    opponent_moving_horizon=None, opponent_speed_margin=None, own_margin=None
))]
#[allow(clippy::too_many_arguments)]
fn evaluate<'py>(
    py: Python<'py>,
    scenario: ScenarioArg,
    runs: Option<usize>,
    seed: u64,
    threads: Option<usize>,
    progress: Option<Py<PyAny>>,
    noise_pos: f64,
    noise_vel: f64,
    delay: bool,
    sampling: String,
    time_limit: Option<f64>,
    apply_safety: bool,
    no_safety: bool,
    priority_map: bool,
    opponent_acc: Option<f64>,
    opponent_horizon: Option<f64>,
    opponent_moving_horizon: Option<f64>,
    opponent_speed_margin: Option<f64>,
    own_margin: Option<f64>,
) -> PyResult<Bound<'py, PyAny>> {
    let options = EvalOptions {
        runs,
        seed,
        threads,
        noise_pos,
        noise_vel,
        delay,
        sampling,
        time_limit,
        no_safety: no_safety || !apply_safety,
        priority_map,
        opponent_acc,
        opponent_horizon,
        opponent_moving_horizon,
        opponent_speed_margin,
        own_margin,
    };
    let prepared = options.prepare(scenario.source(py)?).map_err(value_error)?;
    let total = prepared.runs;
    let done = AtomicUsize::new(0);
    let failed: Mutex<Option<PyErr>> = Mutex::new(None);
    let tick = || {
        let n = done.fetch_add(1, Ordering::Relaxed) + 1;
        if let Some(cb) = &progress {
            Python::attach(|py| {
                let mut failed = failed.lock().unwrap_or_else(|e| e.into_inner());
                if failed.is_none() {
                    if let Err(e) = cb.call1(py, (n, total)) {
                        *failed = Some(e);
                    }
                }
            });
        }
    };
    let result = py.detach(|| prepared.run(None, &tick));
    if let Some(e) = failed.into_inner().unwrap_or_else(|e| e.into_inner()) {
        return Err(e);
    }
    let (summary, _) = result.map_err(value_error)?;
    let text = serde_json::to_string(&summary).map_err(value_error)?;
    from_json(py, &text)
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(evaluate, m)?)?;
    Ok(())
}
