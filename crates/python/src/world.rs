//! `World`: the team planner's world snapshot from plain Python data, robots as dicts or as
//! numpy arrays of one row per robot, read back the same two ways.

use numpy::ndarray::ArrayView2;
use numpy::{PyArray1, PyArray2, PyArrayDyn, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};
use sslplan_world::{
    BallSnapshot, DVec2, Division, Field, GameState, RobotSnapshot, Team, WorldSnapshot,
};

use crate::convert::{to_json, value_error};

/// The columns of a robot array, in order; an array may stop after `y` (3 columns) or any
/// later column, the rest are 0.
pub const COLUMNS: [&str; 7] = ["id", "x", "y", "vx", "vy", "orientation", "angular_vel"];
/// Fewest columns of a robot array: id, x, y.
const MIN_COLUMNS: usize = 3;

fn from_json<T: serde::de::DeserializeOwned>(
    py: Python<'_>,
    what: &str,
    obj: &Bound<'_, PyAny>,
) -> PyResult<T> {
    serde_json::from_str(&to_json(py, obj)?)
        .map_err(|e| PyValueError::new_err(format!("{what}: {e}")))
}

/// A shape as Python writes it: `(4, 2)`, `(6,)`, `()`.
fn python_shape(shape: &[usize]) -> String {
    match shape {
        [n] => format!("({n},)"),
        _ => {
            let dims: Vec<String> = shape.iter().map(|d| d.to_string()).collect();
            format!("({})", dims.join(", "))
        }
    }
}

/// `obj` as a 2-D float64 array view of robot rows, or the error naming `what`.
fn robot_rows<'py>(
    py: Python<'py>,
    what: &str,
    obj: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let kw = PyDict::new(py);
    kw.set_item("dtype", "float64")?;
    let arr = py
        .import("numpy")?
        .call_method("asarray", (obj,), Some(&kw))
        .map_err(|e| {
            let msg = format!("{what}: {}", e.value(py));
            if e.is_instance_of::<PyTypeError>(py) {
                PyTypeError::new_err(msg)
            } else {
                PyValueError::new_err(msg)
            }
        })?;
    let arr = arr.cast_into::<PyArrayDyn<f64>>()?;
    let shape = arr.shape();
    if shape.len() != 2 || !(MIN_COLUMNS..=COLUMNS.len()).contains(&shape[1]) {
        return Err(PyValueError::new_err(format!(
            "{what} must be an array of shape (N, {MIN_COLUMNS}) to (N, {}), one row per robot \
             with the columns {}; got shape {}",
            COLUMNS.len(),
            COLUMNS.join(", "),
            python_shape(shape)
        )));
    }
    Ok(arr)
}

/// The robots of `team` from rows `[id, x, y, vx, vy, orientation, angular_vel]` (m, m/s,
/// rad, rad/s), missing trailing columns 0; `what` names the array in errors.
fn robots_of(team: Team, what: &str, rows: ArrayView2<'_, f64>) -> PyResult<Vec<RobotSnapshot>> {
    let mut out = Vec::with_capacity(rows.nrows());
    for (i, row) in rows.outer_iter().enumerate() {
        let mut r = [0.0; COLUMNS.len()];
        for (j, (&v, slot)) in row.iter().zip(&mut r).enumerate() {
            if !v.is_finite() {
                return Err(PyValueError::new_err(format!(
                    "{what}[{i}, {j}] ({}) must be finite, got {v}",
                    COLUMNS[j]
                )));
            }
            *slot = v;
        }
        let id = r[0];
        if !(id.fract() == 0.0 && (0.0..=u32::MAX as f64).contains(&id)) {
            return Err(PyValueError::new_err(format!(
                "{what}[{i}, 0] (id) must be a whole number in [0, {}], got {id}",
                u32::MAX
            )));
        }
        out.push(RobotSnapshot {
            team,
            id: id as u32,
            pos: DVec2::new(r[1], r[2]),
            vel: DVec2::new(r[3], r[4]),
            orientation: r[5],
            angular_vel: r[6],
        });
    }
    Ok(out)
}

/// The world snapshot the team planner plans in (m, m/s, rad, s).
#[pyclass(frozen, module = "sslplan", name = "World")]
pub struct PyWorld {
    pub(crate) inner: WorldSnapshot,
}

#[pymethods]
impl PyWorld {
    #[new]
    #[pyo3(signature = (
        field=FieldArg::Name("division_a".into()), robots=None, ball=None, time=0.0,
        game="play".into(), *, blue=None, yellow=None
    ))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        field: FieldArg,
        robots: Option<Bound<'_, PyAny>>,
        ball: Option<Bound<'_, PyAny>>,
        time: f64,
        game: String,
        blue: Option<Bound<'_, PyAny>>,
        yellow: Option<Bound<'_, PyAny>>,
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
        for (team, what, arr) in [(Team::Blue, "blue", blue), (Team::Yellow, "yellow", yellow)] {
            if let Some(arr) = arr {
                let arr = robot_rows(py, what, &arr)?;
                let view = arr.readonly();
                let rows = view.as_array().into_dimensionality().map_err(value_error)?;
                w.robots.extend(robots_of(team, what, rows)?);
            }
        }
        if let Some(b) = ball {
            w.ball = Some(from_json::<BallSnapshot>(py, "ball", &b)?);
        }
        w.game = serde_json::from_value::<GameState>(serde_json::Value::String(game))
            .map_err(|e| PyValueError::new_err(format!("game: {e}")))?;
        Ok(PyWorld { inner: w })
    }

    /// The columns of the robot arrays (`blue=`, `yellow=`, `.blue`, `.yellow`).
    #[classattr]
    #[pyo3(name = "COLUMNS")]
    fn columns(py: Python<'_>) -> PyResult<Bound<'_, PyTuple>> {
        PyTuple::new(py, COLUMNS)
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

    /// The blue robots: an `(N, 7)` array, columns [`COLUMNS`].
    #[getter]
    fn blue<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        self.rows(py, Team::Blue)
    }

    /// The yellow robots: an `(N, 7)` array, columns [`COLUMNS`].
    #[getter]
    fn yellow<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        self.rows(py, Team::Yellow)
    }
}

impl PyWorld {
    /// The robots of `team` in snapshot order, one row each.
    fn rows<'py>(&self, py: Python<'py>, team: Team) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let data: Vec<f64> = self
            .inner
            .robots
            .iter()
            .filter(|r| r.team == team)
            .flat_map(|r| {
                let (p, v) = (r.pos, r.vel);
                [
                    r.id as f64,
                    p.x,
                    p.y,
                    v.x,
                    v.y,
                    r.orientation,
                    r.angular_vel,
                ]
            })
            .collect();
        let n = data.len() / COLUMNS.len();
        PyArray1::from_vec(py, data).reshape([n, COLUMNS.len()])
    }
}

/// `field=` : a division name or a dict of dimensions (m).
#[derive(FromPyObject)]
pub(crate) enum FieldArg {
    Name(String),
    Dims(Py<PyAny>),
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyWorld>()
}
