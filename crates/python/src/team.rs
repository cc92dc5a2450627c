//! `TeamPlanner`, `Plan`: the planner crate's team planner (one world snapshot in, every
//! requested robot's plan out), bound as it is.

use pyo3::exceptions::PyValueError;
use pyo3::intern;
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyDict, PyString, PyTuple};
use sslplan_planner::team::{MoveRequest, RobotPlan, TeamPlanner};
use sslplan_planner::{PlanCounters, Safety};
use sslplan_trajectory::Composed2d;
use sslplan_world::cputime::thread_cpu_time;
use sslplan_world::{DVec2, Limits, Team};

use crate::convert::value_error;
use crate::model::PyTeamModel;
use crate::traj::PlannedTrajectory;
use crate::world::PyWorld;

/// One robot's plan; `ok` False means: stop this robot (`error` says why). The Python
/// objects of its parts (trajectory, counters) are made on first access and then kept.
#[pyclass(frozen, module = "sslplan", name = "Plan")]
pub struct PyPlan {
    /// The plan, or why there is none.
    result: Result<Planned, String>,
    /// Planning time of the call (ms, wall clock).
    #[pyo3(get)]
    clock_ms: f64,
    trajectory: PyOnceLock<Py<PlannedTrajectory>>,
    counters: PyOnceLock<Py<PyDict>>,
}

/// What `Plan` reads of a plan.
struct Planned {
    trajectory: Composed2d,
    intermediate_destination: Option<DVec2>,
    safety: Safety,
    penalty: f64,
    counters: PlanCounters,
}

impl PyPlan {
    fn new(p: &RobotPlan) -> Self {
        PyPlan {
            result: match &p.result {
                Ok(r) => Ok(Planned {
                    trajectory: r.trajectory,
                    intermediate_destination: r.intermediate_destination,
                    safety: r.safety,
                    penalty: r.penalty.total,
                    counters: r.counters,
                }),
                Err(e) => Err(e.to_string()),
            },
            clock_ms: p.clock_ms,
            trajectory: PyOnceLock::new(),
            counters: PyOnceLock::new(),
        }
    }

    fn planned(&self) -> Option<&Planned> {
        self.result.as_ref().ok()
    }
}

#[pymethods]
impl PyPlan {
    /// Whether there is a plan.
    #[getter]
    fn ok(&self) -> bool {
        self.result.is_ok()
    }

    /// Why there is none, else `None`.
    #[getter]
    fn error(&self) -> Option<&str> {
        self.result.as_ref().err().map(String::as_str)
    }

    /// The trajectory to drive (`None` without a plan).
    #[getter]
    fn trajectory(&self, py: Python<'_>) -> PyResult<Option<Py<PlannedTrajectory>>> {
        let Some(p) = self.planned() else {
            return Ok(None);
        };
        let t = self.trajectory.get_or_try_init(py, || {
            Py::new(
                py,
                PlannedTrajectory {
                    inner: p.trajectory,
                },
            )
        })?;
        Ok(Some(t.clone_ref(py)))
    }

    /// The intermediate destination (m), `None` for the direct trajectory.
    #[getter]
    fn intermediate_destination(&self) -> Option<(f64, f64)> {
        let d = self.planned()?.intermediate_destination?;
        Some((d.x, d.y))
    }

    /// `"free"`, `"reduce_speed"` or `"emergency_brake"`.
    #[getter]
    fn safety<'py>(&self, py: Python<'py>) -> Option<&Bound<'py, PyString>> {
        Some(match self.planned()?.safety {
            Safety::Free => intern!(py, "free"),
            Safety::ReduceSpeed { .. } => intern!(py, "reduce_speed"),
            Safety::EmergencyBrake { .. } => intern!(py, "emergency_brake"),
        })
    }

    /// Time to the collision of the verdict (s), `None` when free.
    #[getter]
    fn time_to_collision(&self) -> Option<f64> {
        match self.planned()?.safety {
            Safety::Free => None,
            Safety::ReduceSpeed {
                time_to_collision, ..
            }
            | Safety::EmergencyBrake {
                time_to_collision, ..
            } => Some(time_to_collision),
        }
    }

    /// The penalty of the chosen trajectory (its total).
    #[getter]
    fn penalty(&self) -> Option<f64> {
        Some(self.planned()?.penalty)
    }

    /// Counters: `trajectories_generated`, `candidates`, `candidates_pruned`,
    /// `collision_checks`, `steps`, `grid_cells_expanded` (ints) and the work caps' flags
    /// `work_cap_hit`, `grid_cap_hit` (bools).
    #[getter]
    fn counters(&self, py: Python<'_>) -> PyResult<Option<Py<PyDict>>> {
        let Some(p) = self.planned() else {
            return Ok(None);
        };
        let d = self.counters.get_or_try_init(py, || {
            let c = &p.counters;
            let d = PyDict::new(py);
            d.set_item(
                intern!(py, "trajectories_generated"),
                c.trajectories_generated,
            )?;
            d.set_item(intern!(py, "candidates"), c.candidates)?;
            d.set_item(intern!(py, "collision_checks"), c.collision_checks)?;
            d.set_item(intern!(py, "steps"), c.steps)?;
            d.set_item(intern!(py, "candidates_pruned"), c.candidates_pruned)?;
            d.set_item(intern!(py, "grid_cells_expanded"), c.grid_cells_expanded)?;
            d.set_item(intern!(py, "work_cap_hit"), c.work_cap_hit)?;
            d.set_item(intern!(py, "grid_cap_hit"), c.grid_cap_hit)?;
            PyResult::Ok(d.unbind())
        })?;
        Ok(Some(d.clone_ref(py)))
    }
}

/// Plans every requested robot of one team; see the stubs.
#[pyclass(module = "sslplan", name = "TeamPlanner")]
pub struct PyTeamPlanner {
    inner: TeamPlanner,
    last_call_ms: f64,
    last_call_cpu_ms: f64,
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
            last_call_cpu_ms: 0.0,
        })
    }

    /// Wall clock of the Rust planning call inside the last `plan` (ms): the Python call's
    /// time minus this is the binding's overhead.
    #[getter]
    fn last_call_ms(&self) -> f64 {
        self.last_call_ms
    }

    /// CPU time of the calling thread inside the Rust planning call of the last `plan` (ms;
    /// the robots themselves are planned on worker threads): the Python call's thread CPU
    /// time minus this is the binding's overhead, whatever the machine's load. 0 without a
    /// thread CPU clock.
    #[getter]
    fn last_call_cpu_ms(&self) -> f64 {
        self.last_call_cpu_ms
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
        (self.last_call_ms, self.last_call_cpu_ms) = py.detach(|| {
            let (start, cpu) = (std::time::Instant::now(), thread_cpu_time());
            planner.plan(snapshot, &reqs);
            let cpu_ms = match (cpu, thread_cpu_time()) {
                (Some(a), Some(b)) => (b - a) * 1e3,
                _ => 0.0,
            };
            (start.elapsed().as_secs_f64() * 1e3, cpu_ms)
        });
        let out = PyDict::new(py);
        for p in self.inner.plans() {
            out.set_item(p.id, Py::new(py, PyPlan::new(p))?)?;
        }
        Ok(out)
    }
}

fn request(id: u32, v: &Bound<'_, PyAny>) -> PyResult<MoveRequest> {
    // The common request, an `(x, y)` tuple of floats, read without the sequence protocol.
    if let Ok(t) = v.cast::<PyTuple>() {
        if t.len() == 2 {
            let (x, y) = (t.get_borrowed_item(0)?, t.get_borrowed_item(1)?);
            return Ok(MoveRequest::new(id, DVec2::new(x.extract()?, y.extract()?)));
        }
    }
    let dict = v.cast::<PyDict>().ok();
    let dest: [f64; 2] = match dict {
        Some(d) => d
            .get_item("dest")?
            .ok_or_else(|| PyValueError::new_err(format!("request {id}: missing \"dest\"")))?
            .extract()?,
        None => v.extract()?,
    };
    let mut r = MoveRequest::new(id, DVec2::new(dest[0], dest[1]));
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

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyTeamPlanner>()?;
    m.add_class::<PyPlan>()
}
