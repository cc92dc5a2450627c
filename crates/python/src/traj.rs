//! `Trajectory2d`, `Trajectory1d`, `TrajectoryOrientation`: the trajectory crate's
//! time-optimal bang-bang trajectories, sampled one time at a time or on numpy arrays.

use numpy::{AllowTypeChange, PyArrayDyn, PyArrayLike1, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::IntoPyObjectExt;
use sslplan_trajectory::{
    Composed2d, DVec2, Limits, Sampler1d, Sampler2d, SamplerComposed2d, State1d, State2d, Traj1d,
    Traj2d, TrajError, TrajOrientation,
};
use std::borrow::Cow;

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

/// A sampled state as Python gets it from `sample`: a tuple.
pub(crate) trait Sample: Copy {
    /// `(pos, vel, acc)`: floats in 1D, `(x, y)` tuples in 2D.
    type Tuple: for<'py> IntoPyObject<'py>;
    fn tuple(self) -> Self::Tuple;
}

impl Sample for State1d {
    type Tuple = (f64, f64, f64);
    fn tuple(self) -> Self::Tuple {
        (self.pos, self.vel, self.acc)
    }
}

impl Sample for State2d {
    type Tuple = ((f64, f64), (f64, f64), (f64, f64));
    fn tuple(self) -> Self::Tuple {
        let xy = |v: DVec2| (v.x, v.y);
        (xy(self.pos), xy(self.vel), xy(self.acc))
    }
}

/// Position, velocity and acceleration arrays: shape `(N,)` in 1D, `(N, 2)` in 2D.
type Arrays<'py> = (
    Bound<'py, PyArrayDyn<f64>>,
    Bound<'py, PyArrayDyn<f64>>,
    Bound<'py, PyArrayDyn<f64>>,
);

/// A trajectory sampled at many times into flat rows of `DIM` numbers.
pub(crate) trait SampleMany {
    /// Numbers per position (1 or 2): the arrays have shape `(N,)` or `(N, DIM)`.
    const DIM: usize;
    /// The state at every time of `ts` (s) into `DIM` numbers per sample of `pos`, `vel`,
    /// `acc` (each `DIM * ts.len()` long).
    fn fill(&self, ts: &[f64], pos: &mut [f64], vel: &mut [f64], acc: &mut [f64]);
}

impl SampleMany for Traj2d {
    const DIM: usize = 2;
    fn fill(&self, ts: &[f64], pos: &mut [f64], vel: &mut [f64], acc: &mut [f64]) {
        Sampler2d::new(self).sample_into(ts, pos, vel, acc);
    }
}

impl SampleMany for Traj1d {
    const DIM: usize = 1;
    fn fill(&self, ts: &[f64], pos: &mut [f64], vel: &mut [f64], acc: &mut [f64]) {
        Sampler1d::new(self).sample_into(ts, pos, vel, acc);
    }
}

impl SampleMany for TrajOrientation {
    const DIM: usize = 1;
    fn fill(&self, ts: &[f64], pos: &mut [f64], vel: &mut [f64], acc: &mut [f64]) {
        Sampler1d::orientation(self).sample_into(ts, pos, vel, acc);
    }
}

impl SampleMany for Composed2d {
    const DIM: usize = 2;
    fn fill(&self, ts: &[f64], pos: &mut [f64], vel: &mut [f64], acc: &mut [f64]) {
        SamplerComposed2d::new(self).sample_into(ts, pos, vel, acc);
    }
}

/// The state at every time of `ts` (s), all times checked finite first (one pass, then no
/// check per sample).
pub(crate) fn sample_many<'py, T: SampleMany>(
    py: Python<'py>,
    ts: &PyArrayLike1<'py, f64, AllowTypeChange>,
    traj: &T,
) -> PyResult<Arrays<'py>> {
    // A strided view (`ts[::2]`) is copied once; a contiguous one is read in place.
    let ts: Cow<'_, [f64]> = match ts.as_slice() {
        Ok(s) => Cow::Borrowed(s),
        Err(_) => Cow::Owned(ts.as_array().to_vec()),
    };
    // One pass without early exit (vectorized), then the first bad time for the message.
    if !ts.iter().fold(true, |ok, t| ok & t.is_finite()) {
        if let Some(&t) = ts.iter().find(|t| !t.is_finite()) {
            check_time(t)?;
        }
    }
    let (n, d) = (ts.len(), T::DIM);
    let shape: &[usize] = if d == 1 { &[n] } else { &[n, d] };
    // numpy allocates (large arrays get huge pages: far fewer page faults than a fresh
    // Rust buffer) and every element is written below before Python sees the arrays.
    // SAFETY: `new` leaves the elements uninitialized; `fill` writes each of them.
    let new = || unsafe { PyArrayDyn::<f64>::new(py, shape, false) };
    let (p, v, a) = (new(), new(), new());
    {
        // SAFETY: the arrays are fresh and C-contiguous; no other reference exists yet.
        let slices = unsafe { (p.as_slice_mut(), v.as_slice_mut(), a.as_slice_mut()) };
        let (Ok(ps), Ok(vs), Ok(acs)) = slices else {
            return Err(pyo3::exceptions::PyRuntimeError::new_err(
                "numpy gave a non-contiguous array",
            ));
        };
        traj.fill(&ts, ps, vs, acs);
    }
    Ok((p, v, a))
}

/// The methods every trajectory class has: `total_time`, `sample` and `sample_many` on the
/// `inner` trajectory (whose `state(t)` gives a [`Sample`]), with the class's docs and its
/// own methods (`extra`) in one `#[pymethods]` block.
macro_rules! trajectory_methods {
    ($class:ident, sample: $sample_doc:literal, many: $many_doc:literal, { $($extra:tt)* }) => {
        #[pymethods]
        impl $class {
            /// Duration until rest at the target (s).
            #[getter]
            fn total_time(&self) -> f64 {
                self.inner.total_time()
            }

            #[doc = $sample_doc]
            fn sample<'py>(&self, py: Python<'py>, t: f64) -> PyResult<Bound<'py, PyAny>> {
                self.inner.state(check_time(t)?).tuple().into_bound_py_any(py)
            }

            #[doc = $many_doc]
            fn sample_many<'py>(
                &self,
                py: Python<'py>,
                ts: PyArrayLike1<'py, f64, AllowTypeChange>,
            ) -> PyResult<Arrays<'py>> {
                sample_many(py, &ts, &self.inner)
            }

            $($extra)*
        }
    };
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

trajectory_methods!(
    Trajectory2d,
    sample: "`(pos, vel, acc)` at time `t` (s): each an `(x, y)` tuple (m, m/s, m/s^2).",
    many: "`(pos, vel, acc)` at every time of a 1-D array `ts` (s): arrays of shape `(N, 2)`.",
    {
    #[new]
    #[pyo3(signature = (s0, v0, s1, vmax, amax))]
    fn new(s0: [f64; 2], v0: [f64; 2], s1: [f64; 2], vmax: f64, amax: f64) -> PyResult<Self> {
        let v = |a: [f64; 2]| DVec2::new(a[0], a[1]);
        let inner = Traj2d::new(v(s0), v(v0), v(s1), limits(vmax, amax)?).map_err(value_error)?;
        Ok(Trajectory2d { inner })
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

    fn __repr__(&self) -> String {
        format!(
            "Trajectory2d(total_time={}, alpha={}, target={:?})",
            self.inner.total_time(),
            self.inner.alpha(),
            self.target()
        )
    }
    }
);

/// A time-optimal 1D trajectory from `s0` (m) with velocity `v0` (m/s) to rest at `s1` (m).
#[pyclass(frozen, module = "sslplan", name = "Trajectory1d")]
pub struct Trajectory1d {
    inner: Traj1d,
}

trajectory_methods!(
    Trajectory1d,
    sample: "`(pos, vel, acc)` at time `t` (s) (m, m/s, m/s^2).",
    many: "`(pos, vel, acc)` at every time of a 1-D array `ts` (s): arrays of shape `(N,)`.",
    {
        #[new]
        #[pyo3(signature = (s0, v0, s1, vmax, amax))]
        fn new(s0: f64, v0: f64, s1: f64, vmax: f64, amax: f64) -> PyResult<Self> {
            let inner = Traj1d::new(s0, v0, s1, limits(vmax, amax)?).map_err(value_error)?;
            Ok(Trajectory1d { inner })
        }

        fn __repr__(&self) -> String {
            format!("Trajectory1d(total_time={})", self.inner.total_time())
        }
    }
);

/// A time-optimal trajectory of the orientation from `s0` (rad) with angular velocity `v0`
/// (rad/s) to rest at `s1` (rad), turning the short way round; angles are reported wrapped
/// to (-pi, pi].
#[pyclass(frozen, module = "sslplan", name = "TrajectoryOrientation")]
pub struct TrajectoryOrientation {
    inner: TrajOrientation,
}

trajectory_methods!(
    TrajectoryOrientation,
    sample: "`(angle, angular velocity, angular acceleration)` at time `t` (s) (rad, rad/s, \
             rad/s^2).",
    many: "The same at every time of a 1-D array `ts` (s): arrays of shape `(N,)`.",
    {
        #[new]
        #[pyo3(signature = (s0, v0, s1, vmax, amax))]
        fn new(s0: f64, v0: f64, s1: f64, vmax: f64, amax: f64) -> PyResult<Self> {
            let inner =
                TrajOrientation::new(s0, v0, s1, limits(vmax, amax)?).map_err(value_error)?;
            Ok(TrajectoryOrientation { inner })
        }

        fn __repr__(&self) -> String {
            format!(
                "TrajectoryOrientation(total_time={})",
                self.inner.total_time()
            )
        }
    }
);

/// A planned trajectory: a first trajectory (to an intermediate destination) followed from
/// `t_switch` on by a second one to the destination, or a single trajectory.
#[pyclass(frozen, module = "sslplan", name = "PlannedTrajectory")]
pub struct PlannedTrajectory {
    pub(crate) inner: Composed2d,
}

trajectory_methods!(
    PlannedTrajectory,
    sample: "`(pos, vel, acc)` at time `t` (s): each an `(x, y)` tuple (m, m/s, m/s^2).",
    many: "`(pos, vel, acc)` at every time of a 1-D array `ts` (s): arrays of shape `(N, 2)`.",
    {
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

    fn __repr__(&self) -> String {
        format!(
            "PlannedTrajectory(total_time={}, t_switch={})",
            self.inner.total_time(),
            self.inner.t_switch()
        )
    }
    }
);

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Trajectory2d>()?;
    m.add_class::<Trajectory1d>()?;
    m.add_class::<TrajectoryOrientation>()?;
    m.add_class::<PlannedTrajectory>()?;
    Ok(())
}
