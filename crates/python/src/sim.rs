//! `Sim`: the built-in simulator stepped from Python, for decision making (or a learning
//! agent) on top of the planner.

use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use sslplan_sim::{EvalOptions, Side};
use sslplan_world::DVec2;

use crate::convert::value_error;
use crate::evaluate::ScenarioArg;

/// The evaluation flags `Sim` takes as keywords (those of `evaluate` that shape a run).
fn options(seed: u64, flags: Option<&Bound<'_, PyDict>>) -> PyResult<EvalOptions> {
    let mut o = EvalOptions {
        seed,
        runs: Some(1),
        threads: Some(1),
        ..EvalOptions::default()
    };
    let Some(flags) = flags else { return Ok(o) };
    for (k, v) in flags.iter() {
        let key: String = k.extract()?;
        match key.as_str() {
            "noise_pos" => o.noise_pos = v.extract()?,
            "noise_vel" => o.noise_vel = v.extract()?,
            "delay" => o.delay = v.extract()?,
            "sampling" => o.sampling = v.extract()?,
            "time_limit" => o.time_limit = v.extract()?,
            "apply_safety" => o.no_safety = !v.extract::<bool>()?,
            "no_safety" => o.no_safety = v.extract()?,
            "priority_map" => o.priority_map = v.extract()?,
            "opponent_acc" => o.opponent_acc = v.extract()?,
            "opponent_horizon" => o.opponent_horizon = v.extract()?,
            "opponent_moving_horizon" => o.opponent_moving_horizon = v.extract()?,
            "opponent_speed_margin" => o.opponent_speed_margin = v.extract()?,
            "own_margin" => o.own_margin = v.extract()?,
            "border_margin" => o.border_margin = v.extract()?,
            other => {
                return Err(PyTypeError::new_err(format!(
                    "Sim() got an unexpected keyword argument '{other}'"
                )))
            }
        }
    }
    Ok(o)
}

fn side(team: &str) -> PyResult<Side> {
    match team {
        "own" => Ok(Side::Own),
        "opponent" => Ok(Side::Opponent),
        other => Err(PyValueError::new_err(format!(
            "team must be \"own\" or \"opponent\", got {other:?}"
        ))),
    }
}

/// A running simulation of one scenario at 100 Hz; see the stubs.
#[pyclass(module = "sslplan", name = "Sim")]
pub struct PySim {
    inner: sslplan_sim::Sim,
}

#[pymethods]
impl PySim {
    #[new]
    #[pyo3(signature = (scenario=ScenarioArg::Name("random".to_string()), seed=0, **flags))]
    fn new(
        py: Python<'_>,
        scenario: ScenarioArg,
        seed: u64,
        flags: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Self> {
        let prepared = options(seed, flags)?
            .prepare(scenario.source(py)?)
            .map_err(value_error)?;
        let scenario = prepared.scenario(0);
        Ok(PySim {
            inner: sslplan_sim::Sim::new(&scenario, prepared.config, seed),
        })
    }

    /// Advances `ticks` ticks of 10 ms (every team plans, robots move), stopping early once
    /// the run is finished; returns whether it is. The GIL is released meanwhile.
    #[pyo3(signature = (ticks=1))]
    fn step(&mut self, py: Python<'_>, ticks: u32) -> bool {
        let sim = &mut self.inner;
        py.detach(|| {
            for _ in 0..ticks {
                if sim.finished() {
                    break;
                }
                sim.step();
            }
            sim.finished()
        })
    }

    /// Simulated time (s).
    #[getter]
    fn time(&self) -> f64 {
        self.inner.time()
    }

    /// Whether every planner-controlled robot reached or the time limit passed.
    #[getter]
    fn finished(&self) -> bool {
        self.inner.finished()
    }

    /// Whether every planner-controlled robot is at its destination.
    #[getter]
    fn all_reached(&self) -> bool {
        self.inner.all_reached()
    }

    /// The world now: `{"time": s, "robots": [{"team", "id", "pos", "vel", "planned"}],
    /// "ball": {"pos"} or None}` (m, m/s).
    fn world<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let robots = PyList::empty(py);
        for b in self.inner.bodies() {
            let r = PyDict::new(py);
            r.set_item("team", b.side.as_str())?;
            r.set_item("id", b.id)?;
            r.set_item("pos", (b.pos.x, b.pos.y))?;
            r.set_item("vel", (b.vel.x, b.vel.y))?;
            r.set_item("planned", b.planned)?;
            robots.append(r)?;
        }
        let w = PyDict::new(py);
        w.set_item("time", self.inner.time())?;
        w.set_item("robots", robots)?;
        match self.inner.ball_pos() {
            Some(p) => {
                let ball = PyDict::new(py);
                ball.set_item("pos", (p.x, p.y))?;
                w.set_item("ball", ball)?;
            }
            None => w.set_item("ball", py.None())?,
        }
        Ok(w)
    }

    /// Sends planner-controlled robot `id` of `team` (`"own"` or `"opponent"`) to `dest`
    /// (m, inside the field boundary) from the next tick on.
    #[pyo3(signature = (id, dest, team="own"))]
    fn set_destination(&mut self, id: u32, dest: [f64; 2], team: &str) -> PyResult<()> {
        let d = DVec2::new(dest[0], dest[1]);
        let boundary = self.inner.scenario().field.boundary();
        if !(d.is_finite() && boundary.contains(d)) {
            return Err(PyValueError::new_err(format!(
                "dest [{}, {}] m must be finite and inside the field boundary [{}, {}] x [{}, {}] m",
                d.x, d.y, boundary.min.x, boundary.max.x, boundary.min.y, boundary.max.y
            )));
        }
        if self.inner.set_destination(side(team)?, id, d) {
            Ok(())
        } else {
            Err(PyValueError::new_err(format!(
                "no planner-controlled robot {id} in team {team}"
            )))
        }
    }

    /// Contacts so far (overlaps of two robots, at least one planner-controlled).
    #[getter]
    fn contacts(&self) -> u32 {
        self.inner.events().contacts
    }

    /// Every event count so far: `contacts`, `bot_crashes` (contacts faster than 1.5 m/s),
    /// `defense_area_entries`, `field_exits`.
    fn events<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let e = self.inner.events();
        let d = PyDict::new(py);
        d.set_item("contacts", e.contacts)?;
        d.set_item("bot_crashes", e.bot_crashes)?;
        d.set_item("defense_area_entries", e.defense_area_entries)?;
        d.set_item("field_exits", e.field_exits)?;
        Ok(d)
    }
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PySim>()
}
