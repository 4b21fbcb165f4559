//! The registry, the task's parameters and the engine's limits, for the CLI and the docs.

use cleansweep_behavior::registry::{OPERATORS, SCHEMAS};
use cleansweep_behavior::task::TASK_PARAMS;
use cleansweep_behavior::TaskParams;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// The registry of schemas and operators, as JSON.
#[pyfunction]
pub fn registry_json() -> String {
    serde_json::json!({ "schemas": SCHEMAS, "operators": OPERATORS }).to_string()
}

/// The vacuuming task's parameters: (name, doc, min, max, whole, paper value, override path in vacuum.sweep).
#[pyfunction]
#[allow(clippy::type_complexity)]
pub fn task_parameters() -> Vec<(String, String, f64, f64, bool, f64, Option<String>)> {
    let paper = TaskParams::paper();
    TASK_PARAMS
        .iter()
        .map(|p| {
            (
                p.name.to_string(),
                p.doc.to_string(),
                p.min,
                p.max,
                p.whole,
                paper.get(p.name).expect("every parameter has a value"),
                p.path.map(str::to_string),
            )
        })
        .collect()
}

/// The engine's limits, for Python's own checks (one source: these constants).
#[pyfunction]
pub fn limits<'py>(py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
    use cleansweep_sim::config::{COMM_KEYS, MAX_AGENTS, MAX_STEPS_LIMIT, MAX_THREADS, WORLDS};
    let d = PyDict::new(py);
    d.set_item("max_agents", MAX_AGENTS)?;
    d.set_item("max_steps", MAX_STEPS_LIMIT)?;
    d.set_item("max_seed", u64::MAX)?;
    d.set_item("max_threads", MAX_THREADS)?;
    d.set_item("comm_keys", COMM_KEYS.to_vec())?;
    d.set_item("worlds", WORLDS.to_vec())?;
    Ok(d)
}

/// The closest of `names` to `wrong` when it is a likely typo: the one "did you mean" of the
/// engine, the language and the command line.
#[pyfunction]
pub fn suggest(wrong: &str, names: Vec<String>) -> Option<String> {
    cleansweep_behavior::registry::suggest(wrong, names.iter().map(String::as_str))
        .map(str::to_string)
}
