//! `evaluate`: `sslplan evaluate` from Python, through the sim crate's [`EvalOptions`] (the
//! CLI's code path), with the same summary as `--json`.

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

use pyo3::prelude::*;
use sslplan_sim::{EvalOptions, ScenarioSource};

use crate::convert::{as_path, dict_json, from_json, value_error};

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

/// A whole number argument: any Python int (a negative or huge one is a `ValueError` naming
/// the flag, not an `OverflowError`).
pub(crate) struct Count(i128);

impl Count {
    const ZERO: Count = Count(0);

    /// The value if it fits the target type and is not negative.
    fn get<T: TryFrom<i128>>(&self, flag: &str) -> PyResult<T> {
        T::try_from(self.0)
            .ok()
            .filter(|_| self.0 >= 0)
            .ok_or_else(|| {
                value_error(format!(
                    "{flag} must be a whole number >= 0, got {}",
                    self.0
                ))
            })
    }
}

impl<'a, 'py> FromPyObject<'a, 'py> for Count {
    type Error = PyErr;

    fn extract(obj: Borrowed<'a, 'py, PyAny>) -> PyResult<Self> {
        if obj.is_instance_of::<pyo3::types::PyBool>() {
            return Err(pyo3::exceptions::PyTypeError::new_err(
                "expected an int, got a bool",
            ));
        }
        let i: i128 = obj.extract().map_err(|e: PyErr| {
            if e.is_instance_of::<pyo3::exceptions::PyOverflowError>(obj.py()) {
                value_error(format!("whole number out of range: {e}"))
            } else {
                e
            }
        })?;
        Ok(Count(i))
    }
}

/// The scenario: a name (`random`, `wall`, `rows`), a file path or a scenario-file dict.
pub(crate) fn scenario_source(py: Python<'_>, obj: &Bound<'_, PyAny>) -> PyResult<ScenarioSource> {
    match as_path(obj)? {
        Some(name) => ScenarioSource::load(&name).map_err(value_error),
        None => {
            let text = dict_json(py, obj, "scenario must be a name, a path or a dict")?;
            ScenarioSource::parse("<dict>", &text).map_err(value_error)
        }
    }
}

/// Runs the paper's evaluation on the built-in simulator; see the stubs for the arguments.
#[pyfunction]
#[pyo3(signature = (
    scenario=ScenarioArg::Name("random".to_string()), runs=None, seed=Count::ZERO,
    threads=None, *, progress=None, noise_pos=0.0, noise_vel=0.0, delay=false,
    sampling="systematic".to_string(), time_limit=None, apply_safety=true, no_safety=false,
    priority_map=false, opponent_acc=None, opponent_horizon=None,
    opponent_moving_horizon=None, opponent_speed_margin=None, own_margin=None,
    border_margin=None
))]
#[allow(clippy::too_many_arguments)]
fn evaluate<'py>(
    py: Python<'py>,
    scenario: ScenarioArg,
    runs: Option<Count>,
    seed: Count,
    threads: Option<Count>,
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
    border_margin: Option<f64>,
) -> PyResult<Bound<'py, PyAny>> {
    // Settings added to `EvalOptions` later keep the CLI's defaults until bound here.
    #[allow(clippy::needless_update)]
    let options = EvalOptions {
        runs: runs.map(|c| c.get("--runs")).transpose()?,
        seed: seed.get("--seed")?,
        threads: threads.map(|c| c.get("--threads")).transpose()?,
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
        border_margin,
        ..EvalOptions::default()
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
