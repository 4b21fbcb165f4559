//! Behaviors: compiled from the language, made with the builder, or the paper's task.

use crate::errors::{build_err, BehaviorError, ConfigError};
use cleansweep_behavior::assemblage::{Cmp, Condition, MAX_DEPTH};
use cleansweep_behavior::{Assemblage, Builder, NodeId, TaskParams};
use pyo3::prelude::*;
use pyo3::types::PyTuple;
use std::collections::HashMap;

/// A checked behavior: an assemblage graph ready to run.
#[pyclass(name = "Behavior", module = "cleansweep._core", frozen)]
#[derive(Clone)]
pub struct PyBehavior {
    pub graph: Assemblage,
}

#[pymethods]
impl PyBehavior {
    /// The assemblage as an indented tree.
    fn tree(&self) -> String {
        self.graph.tree()
    }
    /// The top-level coordinator's state names.
    fn states(&self) -> Vec<String> {
        self.graph.top_states()
    }
    /// The assemblage in Graphviz's dot language.
    fn to_dot(&self) -> String {
        self.graph.to_dot()
    }
    fn __repr__(&self) -> String {
        format!(
            "<Behavior {}>",
            self.graph.names[self.graph.root]
                .clone()
                .unwrap_or_else(|| "main".into())
        )
    }
}

fn records(diags: &[cleansweep_lang::Diagnostic], path: &str, src: &str) -> String {
    let rs: Vec<cleansweep_lang::Record> = diags
        .iter()
        .map(|d| cleansweep_lang::diagnostics::record(d, path, src))
        .collect();
    serde_json::to_string(&rs).expect("records serialise")
}

/// Compile behavior text: (behavior or None, diagnostics as JSON records, rendered diagnostics, root name).
#[pyfunction]
pub fn compile_behavior(
    src: &str,
    path: &str,
) -> (Option<PyBehavior>, String, String, Option<String>) {
    let c = cleansweep_lang::compile(src);
    let rendered = cleansweep_lang::render_all(&c.diagnostics, path, src);
    (
        c.graph.map(|graph| PyBehavior { graph }),
        records(&c.diagnostics, path, src),
        rendered,
        c.root,
    )
}

/// Compile with overrides by path: (behavior or None, records, rendered, root, override paths that matched nothing).
#[pyfunction]
pub fn compile_behavior_with(
    src: &str,
    path: &str,
    overrides: Vec<(String, f64)>,
) -> (
    Option<PyBehavior>,
    String,
    String,
    Option<String>,
    Vec<String>,
) {
    let (c, unused) = cleansweep_lang::compile_with(src, &overrides);
    let rendered = cleansweep_lang::render_all(&c.diagnostics, path, src);
    (
        c.graph.map(|graph| PyBehavior { graph }),
        records(&c.diagnostics, path, src),
        rendered,
        c.root,
        unused,
    )
}

/// Every override path a behavior text offers.
#[pyfunction]
pub fn override_paths(src: &str) -> Vec<String> {
    cleansweep_lang::override_paths(src)
}

/// Format behavior text: (formatted text or None, diagnostics as JSON records, rendered diagnostics).
#[pyfunction]
pub fn format_behavior(src: &str, path: &str) -> (Option<String>, String, String) {
    match cleansweep_lang::format(src) {
        Ok(t) => (Some(t), "[]".into(), String::new()),
        Err(d) => (
            None,
            records(&d, path, src),
            cleansweep_lang::render_all(&d, path, src),
        ),
    }
}

/// Every diagnostic code and its meaning.
#[pyfunction]
pub fn diagnostic_codes() -> Vec<(String, String)> {
    cleansweep_lang::diagnostics::CODES
        .iter()
        .map(|(c, m)| (c.to_string(), m.to_string()))
        .collect()
}

/// The assemblage builder (see `cleansweep.Builder` for the Python-friendly face).
#[pyclass(name = "RawBuilder", module = "cleansweep._core")]
pub struct PyBuilder {
    inner: Option<Builder>,
}

impl PyBuilder {
    fn b(&mut self) -> PyResult<&mut Builder> {
        self.inner
            .as_mut()
            .ok_or_else(|| BehaviorError::new_err("this builder has already finished"))
    }
}

fn condition(c: &Bound<'_, PyAny>) -> PyResult<Condition> {
    condition_at(c, 1)
}

/// A condition tuple `depth` levels down (from 1): refused past the graph's [`MAX_DEPTH`] before
/// the tree is built (its conversion, checking and evaluation recurse along it).
fn condition_at(c: &Bound<'_, PyAny>, depth: usize) -> PyResult<Condition> {
    if depth > MAX_DEPTH {
        return Err(BehaviorError::new_err(format!(
            "the condition nests more than {MAX_DEPTH} deep (its `not`s, `and`s and `or`s)"
        )));
    }
    let t = c
        .cast::<PyTuple>()
        .map_err(|_| BehaviorError::new_err("a condition must be a tuple"))?;
    let tag: String = t.get_item(0)?.extract()?;
    let inner = |k: usize| condition_at(&t.get_item(k)?, depth + 1);
    Ok(match tag.as_str() {
        "percept" => Condition::Percept(t.get_item(1)?.extract()?),
        "not" => Condition::not(inner(1)?),
        "and" => Condition::and(inner(1)?, inner(2)?),
        "or" => Condition::or(inner(1)?, inner(2)?),
        "cmp" => {
            let op: String = t.get_item(2)?.extract()?;
            let cmp = match op.as_str() {
                "<" => Cmp::Lt,
                "<=" => Cmp::Le,
                ">" => Cmp::Gt,
                ">=" => Cmp::Ge,
                "==" => Cmp::Eq,
                "!=" => Cmp::Ne,
                other => {
                    return Err(BehaviorError::new_err(format!(
                        "unknown comparison `{other}`"
                    )))
                }
            };
            Condition::Compare(t.get_item(1)?.extract()?, cmp, t.get_item(3)?.extract()?)
        }
        other => {
            return Err(BehaviorError::new_err(format!(
                "unknown condition `{other}`"
            )))
        }
    })
}

#[pymethods]
impl PyBuilder {
    #[new]
    fn new() -> Self {
        PyBuilder {
            inner: Some(Builder::new()),
        }
    }

    #[pyo3(signature = (name, inputs, params))]
    fn schema(
        &mut self,
        name: &str,
        inputs: Vec<NodeId>,
        params: Vec<(String, f64)>,
    ) -> PyResult<NodeId> {
        let ps: Vec<(&str, f64)> = params.iter().map(|(k, v)| (k.as_str(), *v)).collect();
        self.b()?.schema(name, &inputs, &ps).map_err(build_err)
    }

    fn coordinate(&mut self, op: &str, members: Vec<(NodeId, f64)>) -> PyResult<NodeId> {
        self.b()?.coordinate(op, &members).map_err(build_err)
    }

    fn trivial(&mut self, member: NodeId) -> PyResult<NodeId> {
        self.b()?.trivial(member).map_err(build_err)
    }

    fn fsa(
        &mut self,
        members: Vec<NodeId>,
        states: Vec<(String, NodeId)>,
        start: &str,
        transitions: Vec<(String, String, Bound<'_, PyAny>)>,
    ) -> PyResult<NodeId> {
        let st: Vec<(&str, NodeId)> = states.iter().map(|(n, i)| (n.as_str(), *i)).collect();
        let mut ts = Vec::new();
        for (a, b, c) in &transitions {
            ts.push((a.as_str(), b.as_str(), condition(c)?));
        }
        self.b()?.fsa(&members, &st, start, ts).map_err(build_err)
    }

    /// `[@activation members...]`: modules `(name, member, preconditions, effects)`, goals and the
    /// energies `(state, goal, mean)`; a proposition is a condition tree, or a goal's name (a string).
    fn activation(
        &mut self,
        members: Vec<NodeId>,
        modules: Vec<PyModuleSpec<'_>>,
        goals: Vec<Bound<'_, PyAny>>,
        energies: (f64, f64, f64),
    ) -> PyResult<NodeId> {
        use cleansweep_behavior::assemblage::{Energies, ModuleSpec, Proposition};
        let prop = |c: &Bound<'_, PyAny>| -> PyResult<Proposition> {
            match c.extract::<String>() {
                Ok(goal) => Ok(Proposition::Goal(goal)),
                Err(_) => condition(c).map(Proposition::Sensed),
            }
        };
        let mut specs = Vec::new();
        for (name, node, pre, adds) in &modules {
            specs.push(ModuleSpec {
                name,
                node: *node,
                pre: pre.iter().map(prop).collect::<PyResult<_>>()?,
                adds: adds.iter().map(prop).collect::<PyResult<_>>()?,
            });
        }
        let goals = goals.iter().map(prop).collect::<PyResult<_>>()?;
        let (state, goal, mean) = energies;
        self.b()?
            .activation(&members, specs, goals, Energies { state, goal, mean })
            .map_err(build_err)
    }

    fn name(&mut self, id: NodeId, name: &str) -> PyResult<()> {
        self.b()?.name(id, name).map_err(build_err)
    }

    fn cap_speed(&mut self, id: NodeId, max_speed: f64) -> PyResult<()> {
        self.b()?.cap_speed(id, max_speed).map_err(build_err)
    }

    fn finish(&mut self, root: NodeId) -> PyResult<PyBehavior> {
        let b = self
            .inner
            .take()
            .ok_or_else(|| BehaviorError::new_err("this builder has already finished"))?;
        Ok(PyBehavior {
            graph: b.finish(root).map_err(build_err)?,
        })
    }
}

/// A module of an activation network as Python gives it: name, member, preconditions, effects.
type PyModuleSpec<'py> = (
    String,
    NodeId,
    Vec<Bound<'py, PyAny>>,
    Vec<Bound<'py, PyAny>>,
);

/// The paper's vacuuming task with a preset and overrides, as a behavior.
#[pyfunction]
#[pyo3(signature = (preset = "paper", params = None))]
pub fn vacuum_task(preset: &str, params: Option<HashMap<String, f64>>) -> PyResult<PyBehavior> {
    let t = task_params(preset, params)?;
    Ok(PyBehavior {
        graph: cleansweep_lang::paper_task(&t).map_err(BehaviorError::new_err)?,
    })
}

pub fn task_params(preset: &str, params: Option<HashMap<String, f64>>) -> PyResult<TaskParams> {
    let mut t = TaskParams::preset(preset).ok_or_else(|| {
        ConfigError::new_err(format!(
            "unknown preset `{preset}` (presets: {})",
            TaskParams::preset_names().join(", ")
        ))
    })?;
    let mut keys: Vec<(String, f64)> = params.unwrap_or_default().into_iter().collect();
    keys.sort_by(|a, b| a.0.cmp(&b.0));
    for (k, v) in keys {
        t.set(&k, v).map_err(ConfigError::new_err)?;
    }
    Ok(t)
}
