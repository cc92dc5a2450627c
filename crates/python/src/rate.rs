//! `rate`: the pass target rating of `sslplan rate` (design paper, section 3) with numpy
//! arrays out.

use numpy::{AllowTypeChange, PyArray1, PyArrayLike2, PyArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use sslplan_passing::grid::Score;
use sslplan_passing::{best_pass_target, pass_targets, Grid, Rater, Rating, Situation, Strategy};
use sslplan_world::DVec2;

use crate::convert::{as_path, dict_json};

/// The best pass target (equation 8).
#[pyclass(frozen, module = "sslplan", name = "BestTarget")]
pub struct BestTarget {
    /// Where the ball is to be received (m).
    #[pyo3(get)]
    pos: (f64, f64),
    /// The receiving robot.
    #[pyo3(get)]
    robot_id: u32,
    /// `"redirect_goal"` or `"pass"`.
    #[pyo3(get)]
    strategy: &'static str,
    /// Its redirect goal score.
    #[pyo3(get)]
    s_rgoal: f64,
    /// Its pass score.
    #[pyo3(get)]
    s_pass: f64,
}

#[pymethods]
impl BestTarget {
    fn __repr__(&self) -> String {
        format!(
            "BestTarget(pos={:?}, robot_id={}, strategy={:?})",
            self.pos, self.robot_id, self.strategy
        )
    }
}

/// Every score of every rated point: on the grid, arrays of shape `(ny, nx)` with cell
/// `[iy, ix]` at `(x[ix], y[iy])`; for given targets, shape `(N,)`.
#[pyclass(frozen, module = "sslplan", name = "Rating")]
pub struct PyRating {
    /// `p_angle` (equation 9).
    #[pyo3(get)]
    p_angle: Py<PyAny>,
    /// `p_dist` over pass plus shot (equation 10).
    #[pyo3(get)]
    p_dist_goal: Py<PyAny>,
    /// `p_dist` over the pass (equation 10).
    #[pyo3(get)]
    p_dist_pass: Py<PyAny>,
    /// `p_pass`, the pass is not intercepted.
    #[pyo3(get)]
    p_pass: Py<PyAny>,
    /// `p_goal`, the score chance.
    #[pyo3(get)]
    p_goal: Py<PyAny>,
    /// `s_rgoal` (equation 12).
    #[pyo3(get)]
    s_rgoal: Py<PyAny>,
    /// `s_pass` (equation 13).
    #[pyo3(get)]
    s_pass: Py<PyAny>,
    /// Cell centre x coordinates (m, shape `(nx,)`); `None` for given targets.
    #[pyo3(get)]
    x: Option<Py<PyAny>>,
    /// Cell centre y coordinates (m, shape `(ny,)`); `None` for given targets.
    #[pyo3(get)]
    y: Option<Py<PyAny>>,
    /// The rated points (m, shape `(N, 2)`, grid cells row by row).
    #[pyo3(get)]
    points: Py<PyAny>,
    /// The best pass target among the receivers' candidates, `None` without a receiver.
    #[pyo3(get)]
    best: Option<Py<BestTarget>>,
}

#[pymethods]
impl PyRating {
    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        let shape = self.s_pass.bind(py).getattr("shape")?.repr()?.to_string();
        Ok(format!("Rating(shape={shape})"))
    }
}

/// The situation from a dict (the JSON form of `sslplan rate --situation`) or a file path.
fn situation(py: Python<'_>, obj: &Bound<'_, PyAny>) -> PyResult<(Situation, String)> {
    let (text, place) = match as_path(obj)? {
        Some(path) => (
            std::fs::read_to_string(&path).map_err(|e| {
                PyValueError::new_err(format!("cannot read situation file {path}: {e}"))
            })?,
            path,
        ),
        None => (
            dict_json(py, obj, "situation must be a dict or a path")?,
            "situation".to_string(),
        ),
    };
    let s: Situation = serde_json::from_str(&text)
        .map_err(|e| PyValueError::new_err(format!("{place}: invalid situation: {e}")))?;
    s.validate()
        .map_err(|e| PyValueError::new_err(format!("{place}: invalid situation: {e}")))?;
    Ok((s, place))
}

/// The rated points and their ratings: the grid's cells or the given targets.
struct Rated {
    points: Vec<DVec2>,
    ratings: Vec<Rating>,
    grid: Option<Grid>,
}

fn rate_all(rater: &Rater, grid: Grid, targets: Option<Vec<DVec2>>) -> Rated {
    match targets {
        Some(points) => {
            let ratings = points.iter().map(|&p| rater.rate(p)).collect();
            Rated {
                points,
                ratings,
                grid: None,
            }
        }
        None => Rated {
            points: (0..grid.len()).map(|i| grid.center_of(i)).collect(),
            ratings: grid.rate(rater),
            grid: Some(grid),
        },
    }
}

/// Rates pass targets of a situation; see the stubs for the arguments.
#[pyfunction]
#[pyo3(signature = (situation, targets=None, grid=0.05))]
fn rate(
    py: Python<'_>,
    situation: &Bound<'_, PyAny>,
    targets: Option<PyArrayLike2<'_, f64, AllowTypeChange>>,
    grid: f64,
) -> PyResult<PyRating> {
    let (sit, place) = self::situation(py, situation)?;
    let targets = match targets {
        Some(t) => {
            let a = t.as_array();
            if a.ncols() != 2 {
                return Err(PyValueError::new_err(format!(
                    "targets must have shape (N, 2), got {:?}",
                    a.shape()
                )));
            }
            let points: Vec<DVec2> = a
                .rows()
                .into_iter()
                .map(|r| DVec2::new(r[0], r[1]))
                .collect();
            if let Some(i) = points.iter().position(|p| !p.is_finite()) {
                return Err(PyValueError::new_err(format!(
                    "targets[{i}]: position {} is not finite",
                    points[i]
                )));
            }
            Some(points)
        }
        None => None,
    };
    let cells = Grid::over(&sit.field_geometry(), grid)
        .map_err(|e| PyValueError::new_err(format!("--grid {grid}: {e}")))?;
    let rater = Rater::new(&sit)
        .map_err(|e| PyValueError::new_err(format!("{place}: invalid situation: {e}")))?;
    let (rated, best) = py.detach(|| {
        let receivers = pass_targets(&rater, &sit.ours);
        (
            rate_all(&rater, cells, targets),
            best_pass_target(&receivers),
        )
    });
    rating(py, rated, best)
}

fn rating(
    py: Python<'_>,
    rated: Rated,
    best: Option<(sslplan_passing::PassTarget, Strategy)>,
) -> PyResult<PyRating> {
    let score = |s: Score| -> PyResult<Py<PyAny>> {
        let v: Vec<f64> = rated.ratings.iter().map(|r| s.of(r)).collect();
        let a = PyArray1::from_vec(py, v);
        Ok(match rated.grid {
            Some(g) => a.reshape([g.ny, g.nx])?.into_any().unbind(),
            None => a.into_any().unbind(),
        })
    };
    let flat: Vec<f64> = rated.points.iter().flat_map(|p| [p.x, p.y]).collect();
    let n = rated.points.len();
    let axis = |n: usize, f: &dyn Fn(usize) -> f64| {
        PyArray1::from_vec(py, (0..n).map(f).collect())
            .into_any()
            .unbind()
    };
    let best = match best {
        Some((t, strategy)) => Some(Py::new(
            py,
            BestTarget {
                pos: (t.pos.x, t.pos.y),
                robot_id: t.robot_id,
                strategy: match strategy {
                    Strategy::RedirectGoal => "redirect_goal",
                    Strategy::Pass => "pass",
                },
                s_rgoal: t.rating.s_rgoal,
                s_pass: t.rating.s_pass,
            },
        )?),
        None => None,
    };
    Ok(PyRating {
        p_angle: score(Score::PAngle)?,
        p_dist_goal: score(Score::PDistGoal)?,
        p_dist_pass: score(Score::PDistPass)?,
        p_pass: score(Score::PPass)?,
        p_goal: score(Score::PGoal)?,
        s_rgoal: score(Score::SRgoal)?,
        s_pass: score(Score::SPass)?,
        x: rated.grid.map(|g| axis(g.nx, &|i| g.center(i, 0).x)),
        y: rated.grid.map(|g| axis(g.ny, &|i| g.center(0, i).y)),
        points: PyArray1::from_vec(py, flat)
            .reshape([n, 2])?
            .into_any()
            .unbind(),
        best,
    })
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyRating>()?;
    m.add_class::<BestTarget>()?;
    m.add_function(wrap_pyfunction!(rate, m)?)?;
    Ok(())
}
