//! `sslplan._native`: the Python extension module of sslplan (pyo3). The package `sslplan`
//! (`python/sslplan/__init__.py`) re-exports every public name; the type stubs
//! (`_native.pyi`) document them with their units.
//!
//! Every invalid input raises `ValueError` (or `TypeError` for a wrong type) with the message
//! the CLI gives; nothing here panics on input, so no panic reaches the interpreter.

use pyo3::prelude::*;

mod convert;
mod evaluate;
mod model;
mod rate;
mod sim;
mod team;
mod traj;
mod world;

/// The extension module.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    // How the extension was compiled: "release" (what `pip install` builds) or "debug"
    // (unoptimized workspace crates with debug assertions: scripts/test-python.sh's
    // `--profile dev`, slower and not to be benchmarked).
    let build = if cfg!(debug_assertions) {
        "debug"
    } else {
        "release"
    };
    m.add("__build__", build)?;
    traj::register(m)?;
    rate::register(m)?;
    evaluate::register(m)?;
    sim::register(m)?;
    world::register(m)?;
    model::register(m)?;
    team::register(m)?;
    m.add_function(wrap_pyfunction!(convert::json_default, m)?)?;
    Ok(())
}
