//! PyO3 bindings: the only crate that touches Python.
//!
//! The boundary is coarse on purpose (guide principle 1): Python asks for a whole run or a batch of
//! runs; the loop runs in Rust with the GIL released. Engine errors map onto one exception tree:
//! `CleansweepError` > `BehaviorError`, `ConfigError`, `WorldError`.
//!
//! - [`errors`]: the exception tree and the mapping onto it.
//! - [`behavior`]: compiling behavior text, the raw builder, the paper's task.
//! - [`run`]: one run described by [`run::RunArgs`], batches, the finished run's records.
//! - [`live`]: a run in a background thread, watched as it goes.
//! - [`registry`]: the registry, the task's parameters, the limits, the one "did you mean".
//! - [`world`]: world files, read with compiler-style diagnostics.
//! - [`env`]: the learning environments' engine side (one episode, many at once).

mod behavior;
mod env;
mod errors;
mod live;
mod registry;
mod run;
mod world;

use pyo3::prelude::*;

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("CleansweepError", py.get_type::<errors::CleansweepError>())?;
    m.add("BehaviorError", py.get_type::<errors::BehaviorError>())?;
    m.add("ConfigError", py.get_type::<errors::ConfigError>())?;
    m.add("WorldError", py.get_type::<errors::WorldError>())?;
    m.add_class::<behavior::PyBehavior>()?;
    m.add_class::<behavior::PyBuilder>()?;
    m.add_class::<run::PyRun>()?;
    m.add_class::<live::PyLive>()?;
    m.add_class::<env::PyEnv>()?;
    m.add_class::<env::PyVecEnv>()?;
    m.add_function(wrap_pyfunction!(run::run, m)?)?;
    m.add_function(wrap_pyfunction!(world::import_map, m)?)?;
    m.add_function(wrap_pyfunction!(world::world_from_json, m)?)?;
    m.add_function(wrap_pyfunction!(world::coverage_plan_length, m)?)?;
    m.add_function(wrap_pyfunction!(run::run_batch, m)?)?;
    m.add_function(wrap_pyfunction!(run::stop_runs, m)?)?;
    m.add_function(wrap_pyfunction!(run::run_to_dir, m)?)?;
    m.add_function(wrap_pyfunction!(run::read_trace_parquet, m)?)?;
    m.add_function(wrap_pyfunction!(run::read_trace_csv, m)?)?;
    m.add_function(wrap_pyfunction!(live::run_live, m)?)?;
    m.add_function(wrap_pyfunction!(behavior::vacuum_task, m)?)?;
    m.add_function(wrap_pyfunction!(behavior::compile_behavior, m)?)?;
    m.add_function(wrap_pyfunction!(behavior::format_behavior, m)?)?;
    m.add_function(wrap_pyfunction!(behavior::compile_behavior_with, m)?)?;
    m.add_function(wrap_pyfunction!(behavior::override_paths, m)?)?;
    m.add_function(wrap_pyfunction!(behavior::diagnostic_codes, m)?)?;
    m.add_function(wrap_pyfunction!(registry::registry_json, m)?)?;
    m.add_function(wrap_pyfunction!(registry::task_parameters, m)?)?;
    m.add_function(wrap_pyfunction!(registry::suggest, m)?)?;
    m.add_function(wrap_pyfunction!(registry::limits, m)?)?;
    m.add_class::<world::PyWorld>()?;
    m.add_function(wrap_pyfunction!(world::compile_world, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
