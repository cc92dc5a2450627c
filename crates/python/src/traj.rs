//! `Trajectory2d`, `Trajectory1d`, `TrajectoryOrientation`: the trajectory crate's
//! time-optimal bang-bang trajectories, sampled one time at a time or on numpy arrays.

use numpy::{AllowTypeChange, PyArray1, PyArray2, PyArrayLike1, PyArrayMethods};
use pyo3::prelude::*;
use sslplan_trajectory::{
    Composed2d, DVec2, Limits, State1d, State2d, Traj1d, Traj2d, TrajError, TrajOrientation,
};

use crate::convert::value_error;

/// A time `t` (s) to sample at: finite, else the trajectory crate's message.
fn check_time(t: f64) -> PyResult<f64> {
    if t.is_finite() {
        Ok(t)
    } else {
        Err(value_error(TrajError::NonFinite {
            name: "t",
            value: t,
        }))
    }
}

/// `(pos, vel, acc)` of a 1D state.
type Tuple1 = (f64, f64, f64);
/// `(pos, vel, acc)` of a 2D state, each `(x, y)`.
type Tuple2 = ((f64, f64), (f64, f64), (f64, f64));

fn tuple2(s: State2d) -> Tuple2 {
    ((s.pos.x, s.pos.y), (s.vel.x, s.vel.y), (s.acc.x, s.acc.y))
}

/// Arrays of shape `(N,)`: position, velocity, acceleration at every time of `ts`.
type Arrays1<'py> = (
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray1<f64>>,
);
/// Arrays of shape `(N, 2)`.
type Arrays2<'py> = (
    Bound<'py, PyArray2<f64>>,
    Bound<'py, PyArray2<f64>>,
    Bound<'py, PyArray2<f64>>,
);

/// The times of `ts` (s), all checked finite first (one pass, then no check per sample).
fn checked_times<'a, 'py>(
    ts: &'a PyArrayLike1<'py, f64, AllowTypeChange>,
) -> PyResult<numpy::ndarray::ArrayView1<'a, f64>> {
    let ts = ts.as_array();
    match ts.iter().find(|t| !t.is_finite()) {
        Some(&t) => Err(value_error(TrajError::NonFinite {
            name: "t",
            value: t,
        })),
        None => Ok(ts),
    }
}

/// Samples a 1D state at every time of `ts` into three `(N,)` arrays.
fn sample_many_1d<'py>(
    py: Python<'py>,
    ts: &PyArrayLike1<'py, f64, AllowTypeChange>,
    state: impl Fn(f64) -> State1d,
) -> PyResult<Arrays1<'py>> {
    let ts = checked_times(ts)?;
    let n = ts.len();
    let (mut p, mut v, mut a) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    for (((&t, p), v), a) in ts.iter().zip(&mut p).zip(&mut v).zip(&mut a) {
        let s = state(t);
        (*p, *v, *a) = (s.pos, s.vel, s.acc);
    }
    Ok((
        PyArray1::from_vec(py, p),
        PyArray1::from_vec(py, v),
        PyArray1::from_vec(py, a),
    ))
}

/// Samples a 2D state at every time of `ts` into three `(N, 2)` arrays.
pub(crate) fn sample_many_2d<'py>(
    py: Python<'py>,
    ts: &PyArrayLike1<'py, f64, AllowTypeChange>,
    state: impl Fn(f64) -> State2d,
) -> PyResult<Arrays2<'py>> {
    let ts = checked_times(ts)?;
    let n = ts.len();
    let (mut p, mut v, mut a) = (vec![0.0; 2 * n], vec![0.0; 2 * n], vec![0.0; 2 * n]);
    let rows = p
        .chunks_exact_mut(2)
        .zip(v.chunks_exact_mut(2))
        .zip(a.chunks_exact_mut(2));
    for (&t, ((p, v), a)) in ts.iter().zip(rows) {
        let s = state(t);
        p.copy_from_slice(&[s.pos.x, s.pos.y]);
        v.copy_from_slice(&[s.vel.x, s.vel.y]);
        a.copy_from_slice(&[s.acc.x, s.acc.y]);
    }
    let shaped = |data: Vec<f64>| PyArray1::from_vec(py, data).reshape([n, 2]);
    Ok((shaped(p)?, shaped(v)?, shaped(a)?))
}

fn limits(vmax: f64, amax: f64) -> PyResult<Limits> {
    Limits::new(vmax, amax).map_err(value_error)
}

/// A time-optimal 2D trajectory with both axes synchronized, from `s0` (m) with velocity `v0`
/// (m/s) to rest at `s1` (m), speed at most `vmax` (m/s), acceleration at most `amax`
/// (m/s^2).
#[pyclass(frozen, module = "sslplan", name = "Trajectory2d")]
pub struct Trajectory2d {
    pub(crate) inner: Traj2d,
}

#[pymethods]
impl Trajectory2d {
    #[new]
    #[pyo3(signature = (s0, v0, s1, vmax, amax))]
    fn new(s0: [f64; 2], v0: [f64; 2], s1: [f64; 2], vmax: f64, amax: f64) -> PyResult<Self> {
        let v = |a: [f64; 2]| DVec2::new(a[0], a[1]);
        let inner = Traj2d::new(v(s0), v(v0), v(s1), limits(vmax, amax)?).map_err(value_error)?;
        Ok(Trajectory2d { inner })
    }

    /// Duration until rest at the target (s).
    #[getter]
    fn total_time(&self) -> f64 {
        self.inner.total_time()
    }

    /// The angle splitting the limits between the axes (rad, in [0, pi/2]): the x axis gets
    /// `cos(alpha)` of them, the y axis `sin(alpha)`.
    #[getter]
    fn alpha(&self) -> f64 {
        self.inner.alpha()
    }

    /// The target position (m).
    #[getter]
    fn target(&self) -> (f64, f64) {
        let t = self.inner.target();
        (t.x, t.y)
    }

    /// `(pos, vel, acc)` at time `t` (s): each an `(x, y)` tuple (m, m/s, m/s^2).
    fn sample(&self, t: f64) -> PyResult<Tuple2> {
        Ok(tuple2(self.inner.state(check_time(t)?)))
    }

    /// `(pos, vel, acc)` at every time of a 1-D array `ts` (s): arrays of shape `(N, 2)`.
    fn sample_many<'py>(
        &self,
        py: Python<'py>,
        ts: PyArrayLike1<'py, f64, AllowTypeChange>,
    ) -> PyResult<Arrays2<'py>> {
        sample_many_2d(py, &ts, |t| self.inner.state(t))
    }

    fn __repr__(&self) -> String {
        format!(
            "Trajectory2d(total_time={}, alpha={}, target={:?})",
            self.inner.total_time(),
            self.inner.alpha(),
            self.target()
        )
    }
}

/// A time-optimal 1D trajectory from `s0` (m) with velocity `v0` (m/s) to rest at `s1` (m).
#[pyclass(frozen, module = "sslplan", name = "Trajectory1d")]
pub struct Trajectory1d {
    inner: Traj1d,
}

#[pymethods]
impl Trajectory1d {
    #[new]
    #[pyo3(signature = (s0, v0, s1, vmax, amax))]
    fn new(s0: f64, v0: f64, s1: f64, vmax: f64, amax: f64) -> PyResult<Self> {
        let inner = Traj1d::new(s0, v0, s1, limits(vmax, amax)?).map_err(value_error)?;
        Ok(Trajectory1d { inner })
    }

    /// Duration until rest at the target (s).
    #[getter]
    fn total_time(&self) -> f64 {
        self.inner.total_time()
    }

    /// `(pos, vel, acc)` at time `t` (s) (m, m/s, m/s^2).
    fn sample(&self, t: f64) -> PyResult<Tuple1> {
        let s = self.inner.state(check_time(t)?);
        Ok((s.pos, s.vel, s.acc))
    }

    /// `(pos, vel, acc)` at every time of a 1-D array `ts` (s): arrays of shape `(N,)`.
    fn sample_many<'py>(
        &self,
        py: Python<'py>,
        ts: PyArrayLike1<'py, f64, AllowTypeChange>,
    ) -> PyResult<Arrays1<'py>> {
        sample_many_1d(py, &ts, |t| self.inner.state(t))
    }

    fn __repr__(&self) -> String {
        format!("Trajectory1d(total_time={})", self.inner.total_time())
    }
}

/// A time-optimal trajectory of the orientation from `s0` (rad) with angular velocity `v0`
/// (rad/s) to rest at `s1` (rad), turning the short way round; angles are reported wrapped
/// to (-pi, pi].
#[pyclass(frozen, module = "sslplan", name = "TrajectoryOrientation")]
pub struct TrajectoryOrientation {
    inner: TrajOrientation,
}

#[pymethods]
impl TrajectoryOrientation {
    #[new]
    #[pyo3(signature = (s0, v0, s1, vmax, amax))]
    fn new(s0: f64, v0: f64, s1: f64, vmax: f64, amax: f64) -> PyResult<Self> {
        let inner = TrajOrientation::new(s0, v0, s1, limits(vmax, amax)?).map_err(value_error)?;
        Ok(TrajectoryOrientation { inner })
    }

    /// Duration until rest at the target (s).
    #[getter]
    fn total_time(&self) -> f64 {
        self.inner.total_time()
    }

    /// `(angle, angular velocity, angular acceleration)` at time `t` (s) (rad, rad/s,
    /// rad/s^2).
    fn sample(&self, t: f64) -> PyResult<Tuple1> {
        let s = self.inner.state(check_time(t)?);
        Ok((s.pos, s.vel, s.acc))
    }

    /// The same at every time of a 1-D array `ts` (s): arrays of shape `(N,)`.
    fn sample_many<'py>(
        &self,
        py: Python<'py>,
        ts: PyArrayLike1<'py, f64, AllowTypeChange>,
    ) -> PyResult<Arrays1<'py>> {
        sample_many_1d(py, &ts, |t| self.inner.state(t))
    }

    fn __repr__(&self) -> String {
        format!(
            "TrajectoryOrientation(total_time={})",
            self.inner.total_time()
        )
    }
}

/// A planned trajectory: a first trajectory (to an intermediate destination) followed from
/// `t_switch` on by a second one to the destination, or a single trajectory.
#[pyclass(frozen, module = "sslplan", name = "PlannedTrajectory")]
pub struct PlannedTrajectory {
    pub(crate) inner: Composed2d,
}

#[pymethods]
impl PlannedTrajectory {
    /// Duration until rest at the destination (s).
    #[getter]
    fn total_time(&self) -> f64 {
        self.inner.total_time()
    }

    /// When the second trajectory takes over (s; the total time for a single one).
    #[getter]
    fn t_switch(&self) -> f64 {
        self.inner.t_switch()
    }

    /// The destination (m).
    #[getter]
    fn target(&self) -> (f64, f64) {
        let t = self.inner.target();
        (t.x, t.y)
    }

    /// `(pos, vel, acc)` at time `t` (s): each an `(x, y)` tuple (m, m/s, m/s^2).
    fn sample(&self, t: f64) -> PyResult<Tuple2> {
        Ok(tuple2(self.inner.state(check_time(t)?)))
    }

    /// `(pos, vel, acc)` at every time of a 1-D array `ts` (s): arrays of shape `(N, 2)`.
    fn sample_many<'py>(
        &self,
        py: Python<'py>,
        ts: PyArrayLike1<'py, f64, AllowTypeChange>,
    ) -> PyResult<Arrays2<'py>> {
        sample_many_2d(py, &ts, |t| self.inner.state(t))
    }

    fn __repr__(&self) -> String {
        format!(
            "PlannedTrajectory(total_time={}, t_switch={})",
            self.inner.total_time(),
            self.inner.t_switch()
        )
    }
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Trajectory2d>()?;
    m.add_class::<Trajectory1d>()?;
    m.add_class::<TrajectoryOrientation>()?;
    m.add_class::<PlannedTrajectory>()?;
    Ok(())
}
