//! `TeamPlanner`, `Plan`: the planner crate's team planner (one world snapshot in, every
//! requested robot's plan out), bound as it is.

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use sslplan_planner::team::{MoveRequest, TeamPlanner};
use sslplan_planner::Safety;
use sslplan_world::{Limits, Team};

use crate::convert::value_error;
use crate::model::PyTeamModel;
use crate::traj::PlannedTrajectory;
use crate::world::PyWorld;

/// One robot's plan; `ok` False means: stop this robot (`error` says why).
#[pyclass(frozen, module = "sslplan", name = "Plan")]
pub struct PyPlan {
    /// Whether there is a plan.
    #[pyo3(get)]
    ok: bool,
    /// Why there is none, else `None`.
    #[pyo3(get)]
    error: Option<String>,
    /// The trajectory to drive (`None` without a plan).
    #[pyo3(get)]
    trajectory: Option<Py<PlannedTrajectory>>,
    /// The intermediate destination (m), `None` for the direct trajectory.
    #[pyo3(get)]
    intermediate_destination: Option<(f64, f64)>,
    /// `"free"`, `"reduce_speed"` or `"emergency_brake"`.
    #[pyo3(get)]
    safety: Option<&'static str>,
    /// Time to the collision of the verdict (s), `None` when free.
    #[pyo3(get)]
    time_to_collision: Option<f64>,
    /// The penalty of the chosen trajectory (its total).
    #[pyo3(get)]
    penalty: Option<f64>,
    /// Counters: `trajectories_generated`, `candidates`, `collision_checks`, `steps`.
    #[pyo3(get)]
    counters: Option<Py<PyDict>>,
    /// Planning time of the call (ms, wall clock).
    #[pyo3(get)]
    clock_ms: f64,
}

/// Plans every requested robot of one team; see the stubs.
#[pyclass(module = "sslplan", name = "TeamPlanner")]
pub struct PyTeamPlanner {
    inner: TeamPlanner,
    last_call_ms: f64,
}

#[pymethods]
impl PyTeamPlanner {
    #[new]
    #[pyo3(signature = (team, model=None))]
    fn new(team: &str, model: Option<PyRef<'_, PyTeamModel>>) -> PyResult<Self> {
        let team: Team = serde_json::from_value(serde_json::Value::String(team.into()))
            .map_err(|e| PyValueError::new_err(format!("team: {e}")))?;
        let model = model.map(|m| m.inner).unwrap_or_default();
        let inner = TeamPlanner::new(team, model).map_err(value_error)?;
        Ok(PyTeamPlanner {
            inner,
            last_call_ms: 0.0,
        })
    }

    /// Wall clock of the Rust planning call inside the last `plan` (ms): the Python call's
    /// time minus this is the binding's overhead.
    #[getter]
    fn last_call_ms(&self) -> f64 {
        self.last_call_ms
    }

    /// Plans: `requests` maps robot id to a destination `(x, y)` (m) or a dict
    /// `{"dest", "orientation" (rad), "vmax", "amax", "priority"}`. Releases the GIL.
    fn plan<'py>(
        &mut self,
        py: Python<'py>,
        world: &Bound<'py, PyWorld>,
        requests: &Bound<'py, PyDict>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let mut reqs = Vec::with_capacity(requests.len());
        for (k, v) in requests.iter() {
            reqs.push(request(k.extract()?, &v)?);
        }
        let snapshot = &world.get().inner;
        let planner = &mut self.inner;
        let (plans, ms) = py.detach(|| {
            let start = std::time::Instant::now();
            let plans = planner.plan(snapshot, &reqs).to_vec();
            (plans, start.elapsed().as_secs_f64() * 1e3)
        });
        self.last_call_ms = ms;
        let out = PyDict::new(py);
        for p in plans {
            out.set_item(p.id, Py::new(py, plan(py, &p)?)?)?;
        }
        Ok(out)
    }
}

fn request(id: u32, v: &Bound<'_, PyAny>) -> PyResult<MoveRequest> {
    let dict = v.cast::<PyDict>().ok();
    let dest: [f64; 2] = match dict {
        Some(d) => d
            .get_item("dest")?
            .ok_or_else(|| PyValueError::new_err(format!("request {id}: missing \"dest\"")))?
            .extract()?,
        None => v.extract()?,
    };
    let mut r = MoveRequest::new(id, sslplan_world::DVec2::new(dest[0], dest[1]));
    if let Some(d) = dict {
        for (k, val) in d.iter() {
            let key: String = k.extract()?;
            match key.as_str() {
                "dest" => {}
                "orientation" => r = r.with_orientation(val.extract()?),
                "priority" => r = r.with_priority(val.extract()?),
                "vmax" | "amax" => {}
                other => {
                    return Err(PyValueError::new_err(format!(
                        "request {id}: unknown key {other:?}"
                    )))
                }
            }
        }
        let lim =
            |k: &str| -> PyResult<Option<f64>> { d.get_item(k)?.map(|v| v.extract()).transpose() };
        if let (Some(vmax), Some(amax)) = (lim("vmax")?, lim("amax")?) {
            r = r.with_limits(Limits::new(vmax, amax).map_err(value_error)?);
        }
    }
    Ok(r)
}

fn plan(py: Python<'_>, p: &sslplan_planner::team::RobotPlan) -> PyResult<PyPlan> {
    Ok(match &p.result {
        Ok(r) => {
            let (safety, ttc) = match r.safety {
                Safety::Free => ("free", None),
                Safety::ReduceSpeed {
                    time_to_collision, ..
                } => ("reduce_speed", Some(time_to_collision)),
                Safety::EmergencyBrake {
                    time_to_collision, ..
                } => ("emergency_brake", Some(time_to_collision)),
            };
            let c = PyDict::new(py);
            c.set_item("trajectories_generated", r.counters.trajectories_generated)?;
            c.set_item("candidates", r.counters.candidates)?;
            c.set_item("collision_checks", r.counters.collision_checks)?;
            c.set_item("steps", r.counters.steps)?;
            PyPlan {
                ok: true,
                error: None,
                trajectory: Some(Py::new(
                    py,
                    PlannedTrajectory {
                        inner: r.trajectory,
                    },
                )?),
                intermediate_destination: r.intermediate_destination.map(|d| (d.x, d.y)),
                safety: Some(safety),
                time_to_collision: ttc,
                penalty: Some(r.penalty.total),
                counters: Some(c.unbind()),
                clock_ms: p.clock_ms,
            }
        }
        Err(e) => PyPlan {
            ok: false,
            error: Some(e.to_string()),
            trajectory: None,
            intermediate_destination: None,
            safety: None,
            time_to_collision: None,
            penalty: None,
            counters: None,
            clock_ms: p.clock_ms,
        },
    })
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyTeamPlanner>()?;
    m.add_class::<PyPlan>()
}
