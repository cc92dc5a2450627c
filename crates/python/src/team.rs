//! `World`, `TeamModel`, `TeamPlanner`, `Plan`: the planner crate's team planner (one world
//! snapshot in, every requested robot's plan out), bound as it is.

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use sslplan_planner::team::{MoveRequest, TeamModel, TeamPlanner};
use sslplan_planner::Safety;
use sslplan_world::{
    BallSnapshot, Division, Field, GameState, Limits, RobotSnapshot, Team, WorldSnapshot,
};

use crate::convert::{to_json, value_error};
use crate::traj::PlannedTrajectory;

fn from_json<T: serde::de::DeserializeOwned>(
    py: Python<'_>,
    what: &str,
    obj: &Bound<'_, PyAny>,
) -> PyResult<T> {
    serde_json::from_str(&to_json(py, obj)?)
        .map_err(|e| PyValueError::new_err(format!("{what}: {e}")))
}

/// The world snapshot the team planner plans in (m, m/s, rad, s).
#[pyclass(frozen, module = "sslplan", name = "World")]
pub struct PyWorld {
    inner: WorldSnapshot,
}

#[pymethods]
impl PyWorld {
    #[new]
    #[pyo3(signature = (field="division_a".into(), robots=None, ball=None, time=0.0, game="play".into()))]
    fn new(
        py: Python<'_>,
        field: FieldArg,
        robots: Option<Bound<'_, PyAny>>,
        ball: Option<Bound<'_, PyAny>>,
        time: f64,
        game: String,
    ) -> PyResult<Self> {
        let field = match field {
            FieldArg::Name(n) => Field::of(
                serde_json::from_value::<Division>(serde_json::Value::String(n))
                    .map_err(|e| PyValueError::new_err(format!("field: {e}")))?,
            ),
            FieldArg::Dims(d) => from_json(py, "field", d.bind(py))?,
        };
        if !time.is_finite() {
            return Err(PyValueError::new_err(format!(
                "time must be a finite number, got {time}"
            )));
        }
        let mut w = WorldSnapshot::new(time, field);
        if let Some(r) = robots {
            w.robots = from_json::<Vec<RobotSnapshot>>(py, "robots", &r)?;
        }
        if let Some(b) = ball {
            w.ball = Some(from_json::<BallSnapshot>(py, "ball", &b)?);
        }
        w.game = serde_json::from_value::<GameState>(serde_json::Value::String(game))
            .map_err(|e| PyValueError::new_err(format!("game: {e}")))?;
        Ok(PyWorld { inner: w })
    }

    /// The snapshot as plain data: `{"time", "field", "robots", "ball", "game"}`.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let text = serde_json::to_string(&self.inner).map_err(value_error)?;
        crate::convert::from_json(py, &text)
    }

    /// Snapshot time (s).
    #[getter]
    fn time(&self) -> f64 {
        self.inner.time
    }
}

/// `field=` : a division name or a dict of dimensions (m).
#[derive(FromPyObject)]
pub(crate) enum FieldArg {
    Name(String),
    Dims(Py<PyAny>),
}

impl From<&str> for FieldArg {
    fn from(s: &str) -> Self {
        FieldArg::Name(s.to_string())
    }
}

/// Every number that turns a snapshot into obstacles and limits; keyword arguments override
/// the Rust defaults and are validated by Rust.
#[pyclass(frozen, module = "sslplan", name = "TeamModel")]
#[derive(Clone)]
pub struct PyTeamModel {
    inner: TeamModel,
}

#[pymethods]
impl PyTeamModel {
    #[new]
    #[pyo3(signature = (**kw))]
    fn new(kw: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        let mut m = TeamModel::default();
        if let Some(kw) = kw {
            for (k, v) in kw.iter() {
                let key: String = k.extract()?;
                match key.as_str() {
                    "border_margin" => m.border_margin = v.extract()?,
                    "defense_areas" => m.defense_areas = v.extract()?,
                    "defense_area_margin" => m.defense_area_margin = v.extract()?,
                    "own_planned_margin" => m.own_planned_margin = v.extract()?,
                    "own_standing_margin" => m.own_standing_margin = v.extract()?,
                    "own_margin_per_speed" => m.own_margin_per_speed = v.extract()?,
                    "priority_map" => m.priority_map = v.extract()?,
                    "check_slow_down" => m.check_slow_down = v.extract()?,
                    "vmax" => m.limits.vmax = v.extract()?,
                    "amax" => m.limits.amax = v.extract()?,
                    "opponent_acc" => m.opponent.acc = v.extract()?,
                    "opponent_horizon" => m.opponent.horizon = v.extract()?,
                    "opponent_moving_horizon" => m.opponent.moving_horizon = v.extract()?,
                    "opponent_speed_margin" => m.opponent.speed_margin = v.extract()?,
                    other => {
                        return Err(pyo3::exceptions::PyTypeError::new_err(format!(
                            "TeamModel() got an unexpected keyword argument '{other}'"
                        )))
                    }
                }
            }
        }
        m.validate()
            .map_err(|e| PyValueError::new_err(format!("invalid team model: {e}")))?;
        Ok(PyTeamModel { inner: m })
    }

    /// Default speed limit (m/s).
    #[getter]
    fn vmax(&self) -> f64 {
        self.inner.limits.vmax
    }

    /// Default acceleration limit (m/s^2).
    #[getter]
    fn amax(&self) -> f64 {
        self.inner.limits.amax
    }

    /// How far inside the field lines robot centres stay (m).
    #[getter]
    fn border_margin(&self) -> f64 {
        self.inner.border_margin
    }

    /// Margin around our planned robots (m).
    #[getter]
    fn own_planned_margin(&self) -> f64 {
        self.inner.own_planned_margin
    }
}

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
    m.add_class::<PyWorld>()?;
    m.add_class::<PyTeamModel>()?;
    m.add_class::<PyTeamPlanner>()?;
    m.add_class::<PyPlan>()
}
