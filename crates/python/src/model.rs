//! `TeamModel`: the planner crate's team model from keyword arguments. Every field has its
//! Rust name; the nested structs (`opponent`, `ball`, `limits`, `rot_limits`, `planner`) are
//! dicts of their fields. A field not given keeps the Rust default, and the result is checked
//! by [`TeamModel::validate`], the check the CLI runs, with its messages.

use pyo3::exceptions::{PyAttributeError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyMapping};
use pyo3::IntoPyObjectExt;
use sslplan_planner::team::{OpponentModel, TeamModel};
use sslplan_planner::{PlanError, PlannerParams, Sampling};
use sslplan_world::{BallModel, Limits};

/// Where one field of a struct `T` lives, by its kind.
enum Slot<T> {
    Real(fn(&mut T) -> &mut f64),
    Flag(fn(&mut T) -> &mut bool),
    Count(fn(&mut T) -> &mut u32),
    Seed(fn(&mut T) -> &mut u64),
    Sampling(fn(&mut T) -> &mut Sampling),
    /// A nested struct, set from and read as a dict.
    Group {
        set: for<'py> fn(&mut T, &Bound<'py, PyAny>) -> PyResult<()>,
        get: for<'py> fn(&T, Python<'py>) -> PyResult<Bound<'py, PyDict>>,
    },
}

/// One named field of a struct `T`.
struct Field<T> {
    name: &'static str,
    slot: Slot<T>,
}

/// A struct whose fields Python sets by name.
trait Record: Copy + 'static {
    const FIELDS: &'static [Field<Self>];
}

macro_rules! slot {
    (real $n:ident) => {
        Slot::Real(|t| &mut t.$n)
    };
    (flag $n:ident) => {
        Slot::Flag(|t| &mut t.$n)
    };
    (count $n:ident) => {
        Slot::Count(|t| &mut t.$n)
    };
    (seed $n:ident) => {
        Slot::Seed(|t| &mut t.$n)
    };
    (sampling $n:ident) => {
        Slot::Sampling(|t| &mut t.$n)
    };
    (group $n:ident) => {
        Slot::Group {
            set: |t, v| apply(&mut t.$n, v, stringify!($n)),
            get: |t, py| to_dict(&t.$n, py),
        }
    };
}

macro_rules! record {
    ($ty:ty { $($kind:ident $name:ident),* $(,)? }) => {
        impl Record for $ty {
            const FIELDS: &'static [Field<Self>] =
                &[$(Field { name: stringify!($name), slot: slot!($kind $name) }),*];
        }
    };
}

record!(TeamModel {
    real border_margin, flag defense_areas, real defense_area_margin, group opponent,
    real own_planned_margin, real own_standing_margin, real own_margin_per_speed, group ball,
    real ball_radius, real stop_ball_radius, real stop_destination_clearance, real stop_speed,
    real rule_margin, real rule_destination_clearance, flag stopped_free_movement,
    flag priority_map, flag priority_order, flag check_slow_down, group limits, group rot_limits,
    group planner,
});
record!(OpponentModel {
    real radius, real acc, real horizon, real moving_horizon, real full_horizon_speed,
    real speed_margin,
});
record!(BallModel { real acc_slide, real acc_roll, real k_switch });
record!(Limits { real vmax, real amax });
record!(PlannerParams {
    real collision_lookahead, real collision_step, flag swept_collision_check,
    real switch_step, real hysteresis_step, real hysteresis_bonus,
    real previous_collision_grace, flag direct_continuation_grace,
    real committed_collision_time, flag committed_moving_obstacles, real collision_penalty,
    real front_collision_factor, real border_penalty, sampling sampling, real angle_step,
    count num_angles, real distance_offset, real distance_step, count num_distances,
    count global_follow_angles,
    seed random_seed, real reset_position_threshold, real reset_velocity_threshold,
    real slow_down_time, real slow_down_time_static, real slow_down_factor,
    real emergency_brake_time, real emergency_brake_speed, count max_trajectories_per_call,
    count max_grid_cells_per_call,
    real destination_clearance, flag batched_stepping, real moving_brake_closing_speed,
    real moving_brake_margin, real moving_brake_clearance,
});

fn type_name(v: &Bound<'_, PyAny>) -> String {
    v.get_type()
        .name()
        .map_or_else(|_| "?".into(), |n| n.to_string())
}

fn wrong_type(path: &str, expected: &str, v: &Bound<'_, PyAny>) -> PyErr {
    PyTypeError::new_err(format!(
        "TeamModel: {path} must be {expected}, got {}",
        type_name(v)
    ))
}

/// The team model's error, as the CLI words it.
fn invalid(e: PlanError) -> PyErr {
    PyValueError::new_err(format!("invalid team model: {e}"))
}

/// A whole number within `max`; else the planner's out-of-range message naming `name`.
fn whole(v: &Bound<'_, PyAny>, path: &str, name: &'static str, max: u64) -> PyResult<u64> {
    if v.is_instance_of::<PyBool>() {
        return Err(wrong_type(path, "an int", v));
    }
    let i: i128 = v.extract().map_err(|_| wrong_type(path, "an int", v))?;
    u64::try_from(i).ok().filter(|&n| n <= max).ok_or_else(|| {
        invalid(PlanError::InvalidParam {
            name,
            value: i as f64,
        })
    })
}

/// Sets field `f` of `t` from `v`; `path` names it in errors (`planner.num_angles`).
fn set<T: Record>(t: &mut T, f: &Field<T>, v: &Bound<'_, PyAny>, path: &str) -> PyResult<()> {
    match f.slot {
        Slot::Real(at) => {
            if v.is_instance_of::<PyBool>() {
                return Err(wrong_type(path, "a number", v));
            }
            *at(t) = v.extract().map_err(|_| wrong_type(path, "a number", v))?;
        }
        Slot::Flag(at) => *at(t) = v.extract().map_err(|_| wrong_type(path, "a bool", v))?,
        Slot::Count(at) => *at(t) = whole(v, path, f.name, u32::MAX.into())? as u32,
        Slot::Seed(at) => *at(t) = whole(v, path, f.name, u64::MAX)?,
        Slot::Sampling(at) => {
            let s: String = v.extract().map_err(|_| wrong_type(path, "a str", v))?;
            *at(t) = match s.as_str() {
                "systematic" => Sampling::Systematic,
                "random" => Sampling::Random,
                _ => {
                    return Err(PyValueError::new_err(format!(
                        "invalid team model: {path} must be systematic or random, got {s:?}"
                    )))
                }
            };
        }
        Slot::Group { set, .. } => set(t, v)?,
    }
    Ok(())
}

/// The Python value of field `f` of `t`.
fn get<'py, T: Record>(t: &T, f: &Field<T>, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
    let mut t = *t;
    match f.slot {
        Slot::Real(at) => (*at(&mut t)).into_bound_py_any(py),
        Slot::Flag(at) => (*at(&mut t)).into_bound_py_any(py),
        Slot::Count(at) => (*at(&mut t)).into_bound_py_any(py),
        Slot::Seed(at) => (*at(&mut t)).into_bound_py_any(py),
        Slot::Sampling(at) => match at(&mut t) {
            Sampling::Systematic => "systematic",
            Sampling::Random => "random",
        }
        .into_bound_py_any(py),
        Slot::Group { get, .. } => Ok(get(&t, py)?.into_any()),
    }
}

/// Sets the fields a mapping names; `group` is its path (`None` for the keyword arguments).
fn set_all<T: Record>(t: &mut T, map: &Bound<'_, PyMapping>, group: Option<&str>) -> PyResult<()> {
    for item in map.items()?.iter() {
        let (k, v): (Bound<'_, PyAny>, Bound<'_, PyAny>) = item.extract()?;
        let key: String = k
            .extract()
            .map_err(|_| PyTypeError::new_err("TeamModel: keys must be strings"))?;
        let path = group.map_or_else(|| key.clone(), |g| format!("{g}.{key}"));
        let Some(field) = T::FIELDS.iter().find(|f| f.name == key) else {
            let names: Vec<&str> = T::FIELDS.iter().map(|f| f.name).collect();
            let whose = group.map_or(String::new(), |g| format!("{g} "));
            return Err(PyValueError::new_err(format!(
                "TeamModel: unknown key {path:?}; the {whose}keys are {}",
                names.join(", ")
            )));
        };
        set(t, field, &v, &path)?;
    }
    Ok(())
}

/// Sets the fields of nested struct `t` (field `group` of the model) from a dict.
fn apply<T: Record>(t: &mut T, v: &Bound<'_, PyAny>, group: &str) -> PyResult<()> {
    let map = v
        .cast::<PyMapping>()
        .map_err(|_| wrong_type(group, "a dict", v))?;
    set_all(t, map, Some(group))
}

/// Every field of `t` as a dict (nested structs as dicts).
fn to_dict<'py, T: Record>(t: &T, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for f in T::FIELDS {
        d.set_item(f.name, get(t, f, py)?)?;
    }
    Ok(d)
}

/// Every number that turns a snapshot into obstacles and limits; see the stubs.
#[pyclass(frozen, eq, module = "sslplan", name = "TeamModel")]
#[derive(Clone, PartialEq)]
pub struct PyTeamModel {
    pub(crate) inner: TeamModel,
}

impl PyTeamModel {
    /// `base` with the fields of `kw` set, validated.
    fn with(mut base: TeamModel, kw: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        if let Some(kw) = kw {
            set_all(&mut base, kw.as_mapping(), None)?;
        }
        base.validate().map_err(invalid)?;
        Ok(PyTeamModel { inner: base })
    }
}

#[pymethods]
impl PyTeamModel {
    #[new]
    #[pyo3(signature = (**kw))]
    fn new(kw: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        Self::with(TeamModel::default(), kw)
    }

    /// A copy with the fields of `kw` changed (nested dicts change only the keys they name).
    #[pyo3(signature = (**kw))]
    fn replace(&self, kw: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        Self::with(self.inner, kw)
    }

    /// Every field as plain data; `TeamModel(**m.to_dict()) == m`.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        to_dict(&self.inner, py)
    }

    /// A field by its name: a number, a bool, a str or (nested structs) a dict.
    fn __getattr__<'py>(&self, py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyAny>> {
        match TeamModel::FIELDS.iter().find(|f| f.name == name) {
            Some(f) => get(&self.inner, f, py),
            None => Err(PyAttributeError::new_err(format!(
                "'TeamModel' object has no attribute '{name}'"
            ))),
        }
    }

    /// The methods and every field (for completion in an interactive session).
    fn __dir__(slf: &Bound<'_, Self>) -> PyResult<Vec<String>> {
        let mut names: Vec<String> = slf.get_type().dir()?.extract()?;
        names.extend(TeamModel::FIELDS.iter().map(|f| f.name.to_string()));
        Ok(names)
    }

    /// The Rust value (`Debug`), every field with its value.
    fn __repr__(&self) -> String {
        format!("{:?}", self.inner)
    }
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyTeamModel>()
}
