//! PyO3 bindings: the only crate that touches Python.
//!
//! The boundary is coarse on purpose (guide principle 1): Python asks for a whole run or a batch of
//! runs; the loop runs in Rust with the GIL released. Engine errors map onto one exception tree:
//! `CleansweepError` > `BehaviorError`, `ConfigError`, `WorldError`.

use cleansweep_behavior::assemblage::{Cmp, Condition};
use cleansweep_behavior::registry::{OPERATORS, SCHEMAS};
use cleansweep_behavior::task::TASK_PARAMS;
use cleansweep_behavior::{Assemblage, Builder, NodeId, TaskParams};
use cleansweep_sim::batch::run_many;
use cleansweep_sim::{record, BehaviorSpec, ConfigError as SimConfigError, RunConfig};
use numpy::{IntoPyArray, PyArray1};
use pyo3::create_exception;
use pyo3::exceptions::PyException;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};
use std::collections::HashMap;
use std::path::PathBuf;

create_exception!(
    _core,
    CleansweepError,
    PyException,
    "Base of every cleansweep error."
);
create_exception!(
    _core,
    BehaviorError,
    CleansweepError,
    "A behavior (assemblage) is malformed."
);
create_exception!(
    _core,
    ConfigError,
    CleansweepError,
    "A run's configuration is invalid."
);
create_exception!(_core, WorldError, CleansweepError, "A world is invalid.");

fn config_err(e: SimConfigError) -> PyErr {
    match e {
        SimConfigError::Behavior(b) => BehaviorError::new_err(b.to_string()),
        SimConfigError::World(w) => WorldError::new_err(w.to_string()),
        other => ConfigError::new_err(other.to_string()),
    }
}

/// A checked behavior: an assemblage graph ready to run.
#[pyclass(name = "Behavior", module = "cleansweep._core", frozen)]
#[derive(Clone)]
struct PyBehavior {
    graph: Assemblage,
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
fn compile_behavior(src: &str, path: &str) -> (Option<PyBehavior>, String, String, Option<String>) {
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
fn compile_behavior_with(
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
fn override_paths(src: &str) -> Vec<String> {
    cleansweep_lang::override_paths(src)
}

/// Format behavior text: (formatted text or None, diagnostics as JSON records, rendered diagnostics).
#[pyfunction]
fn format_behavior(src: &str, path: &str) -> (Option<String>, String, String) {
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
fn diagnostic_codes() -> Vec<(String, String)> {
    cleansweep_lang::diagnostics::CODES
        .iter()
        .map(|(c, m)| (c.to_string(), m.to_string()))
        .collect()
}

/// The assemblage builder (see `cleansweep.Builder` for the Python-friendly face).
#[pyclass(name = "RawBuilder", module = "cleansweep._core")]
struct PyBuilder {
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
    let t = c
        .cast::<PyTuple>()
        .map_err(|_| BehaviorError::new_err("a condition must be a tuple"))?;
    let tag: String = t.get_item(0)?.extract()?;
    Ok(match tag.as_str() {
        "percept" => Condition::Percept(t.get_item(1)?.extract()?),
        "not" => Condition::not(condition(&t.get_item(1)?)?),
        "and" => Condition::and(condition(&t.get_item(1)?)?, condition(&t.get_item(2)?)?),
        "or" => Condition::or(condition(&t.get_item(1)?)?, condition(&t.get_item(2)?)?),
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

fn build_err(e: cleansweep_behavior::BuildError) -> PyErr {
    BehaviorError::new_err(e.to_string())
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

    fn name(&mut self, id: NodeId, name: &str) -> PyResult<()> {
        self.b()?.name(id, name).map_err(build_err)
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

/// The paper's vacuuming task with a preset and overrides, as a behavior.
#[pyfunction]
#[pyo3(signature = (preset = "paper", params = None))]
fn vacuum_task(preset: &str, params: Option<HashMap<String, f64>>) -> PyResult<PyBehavior> {
    let t = task_params(preset, params)?;
    Ok(PyBehavior {
        graph: cleansweep_lang::paper_task(&t).map_err(BehaviorError::new_err)?,
    })
}

fn task_params(preset: &str, params: Option<HashMap<String, f64>>) -> PyResult<TaskParams> {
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

/// One finished run.
#[pyclass(name = "RawRun", module = "cleansweep._core", frozen)]
struct PyRun {
    run: cleansweep_sim::Run,
}

#[pymethods]
impl PyRun {
    fn summary_json(&self) -> String {
        self.run.summary.to_json()
    }
    fn world_json(&self) -> String {
        record::world_json(&self.run)
    }
    fn state_names(&self) -> Vec<String> {
        self.run.state_names.clone()
    }
    /// The trace as numpy arrays: t, agent, x, y, heading, state (index), vacuum.
    fn trace<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let tr = &self.run.trace;
        let d = PyDict::new(py);
        // one numpy array per trace column
        macro_rules! column {
            ($name:literal, $ty:ty, $f:expr) => {
                d.set_item(
                    $name,
                    tr.iter().map($f).collect::<Vec<$ty>>().into_pyarray(py),
                )?
            };
        }
        column!("t", u32, |r| r.t);
        column!("agent", u32, |r| r.agent);
        column!("x", f64, |r| r.x);
        column!("y", f64, |r| r.y);
        column!("heading", f64, |r| r.heading);
        column!("state", u16, |r| r.state);
        column!("vacuum", bool, |r| r.vacuum);
        Ok(d)
    }
    /// `(t, agent, cell)` rows for every dirt target an agent chose (with `record_goals`).
    fn goals<'py>(&self, py: Python<'py>) -> Bound<'py, PyDict> {
        let g = &self.run.goals;
        let d = PyDict::new(py);
        let _ = d.set_item(
            "t",
            g.iter().map(|r| r.0).collect::<Vec<u32>>().into_pyarray(py),
        );
        let _ = d.set_item(
            "agent",
            g.iter().map(|r| r.1).collect::<Vec<u32>>().into_pyarray(py),
        );
        let _ = d.set_item(
            "cell",
            g.iter().map(|r| r.2).collect::<Vec<u32>>().into_pyarray(py),
        );
        d
    }
    /// Clean cleanable cells at each time unit.
    fn clean_counts<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<u32>> {
        self.run.clean_counts.clone().into_pyarray(py)
    }
    /// Write world.json, trace.csv and summary.json into the existing folder `dir`.
    fn write_records(&self, py: Python<'_>, dir: PathBuf) -> PyResult<()> {
        py.detach(|| record::write_dir(&self.run, &dir))
            .map_err(|e| pyo3::exceptions::PyOSError::new_err(e.to_string()))
    }
}

/// What a run is, besides its seed, as Python passes it.
struct Extra {
    team: Vec<cleansweep_behavior::Assemblage>,
    starts: Option<Vec<(f64, f64)>>,
    comm: HashMap<String, f64>,
    record_goals: bool,
    record_vectors: bool,
}

fn make_config(
    seed: u64,
    agents: usize,
    max_steps: u64,
    behavior: Option<&PyBehavior>,
    preset: &str,
    params: Option<HashMap<String, f64>>,
    extra: &Extra,
) -> PyResult<RunConfig> {
    let mut cfg = RunConfig::paper(seed);
    cfg.agents = agents;
    cfg.max_steps = max_steps;
    cfg.team = extra
        .team
        .iter()
        .cloned()
        .map(BehaviorSpec::Graph)
        .collect();
    cfg.starts = extra.starts.as_ref().map(|v| {
        v.iter()
            .map(|&(x, y)| cleansweep_world::Vec2::new(x, y))
            .collect()
    });
    let mut keys: Vec<(&String, &f64)> = extra.comm.iter().collect();
    keys.sort_by(|a, b| a.0.cmp(b.0));
    for (k, v) in keys {
        cfg.comm.set(k, *v).map_err(config_err)?;
    }
    cfg.record_goals = extra.record_goals;
    cfg.record_vectors = extra.record_vectors;
    cfg.behavior = match behavior {
        Some(b) => {
            if params.as_ref().is_some_and(|p| !p.is_empty()) {
                return Err(ConfigError::new_err(
                    "task parameters apply to the built-in task only, not to a given behavior",
                ));
            }
            BehaviorSpec::Graph(b.graph.clone())
        }
        None => BehaviorSpec::Task(task_params(preset, params)?),
    };
    cfg.check().map_err(config_err)?;
    Ok(cfg)
}

/// Run the paper's room once, with the GIL released.
#[pyfunction]
#[pyo3(signature = (seed, agents, max_steps, behavior = None, preset = "paper", params = None, record_trace = true, team = Vec::new(), starts = None, comm = HashMap::new(), record_goals = false, record_vectors = false))]
#[allow(clippy::too_many_arguments)]
fn run(
    py: Python<'_>,
    seed: u64,
    agents: usize,
    max_steps: u64,
    behavior: Option<PyRef<'_, PyBehavior>>,
    preset: &str,
    params: Option<HashMap<String, f64>>,
    record_trace: bool,
    team: Vec<PyRef<'_, PyBehavior>>,
    starts: Option<Vec<(f64, f64)>>,
    comm: HashMap<String, f64>,
    record_goals: bool,
    record_vectors: bool,
) -> PyResult<PyRun> {
    let extra = Extra {
        team: team.iter().map(|b| b.graph.clone()).collect(),
        starts,
        comm,
        record_goals,
        record_vectors,
    };
    let mut cfg = make_config(
        seed,
        agents,
        max_steps,
        behavior.as_deref(),
        preset,
        params,
        &extra,
    )?;
    cfg.record_trace = record_trace;
    let r = py
        .detach(|| cleansweep_sim::run(&cfg))
        .map_err(config_err)?;
    Ok(PyRun { run: r })
}

/// Run one config per seed on `threads` threads (0: every core); returns summary JSON strings in seed order.
#[pyfunction]
#[pyo3(signature = (seeds, agents, max_steps, behavior = None, preset = "paper", params = None, threads = 0, team = Vec::new(), comm = HashMap::new()))]
#[allow(clippy::too_many_arguments)]
fn run_batch(
    py: Python<'_>,
    seeds: Vec<u64>,
    agents: usize,
    max_steps: u64,
    behavior: Option<PyRef<'_, PyBehavior>>,
    preset: &str,
    params: Option<HashMap<String, f64>>,
    threads: usize,
    team: Vec<PyRef<'_, PyBehavior>>,
    comm: HashMap<String, f64>,
) -> PyResult<Vec<String>> {
    let extra = Extra {
        team: team.iter().map(|b| b.graph.clone()).collect(),
        starts: None,
        comm,
        record_goals: false,
        record_vectors: false,
    };
    let base = make_config(
        0,
        agents,
        max_steps,
        behavior.as_deref(),
        preset,
        params,
        &extra,
    )?;
    let configs: Vec<RunConfig> = seeds
        .iter()
        .map(|&s| RunConfig {
            seed: s,
            ..base.clone()
        })
        .collect();
    let results = py.detach(|| run_many(&configs, threads));
    results
        .into_iter()
        .map(|r| r.map(|s| s.to_json()).map_err(config_err))
        .collect()
}

/// One time unit of a live run, kept raw: the watcher formats it, so the simulation thread only copies.
#[derive(Clone)]
struct RawFrame {
    t: u64,
    pos: Vec<(f64, f64)>,
    heading: Vec<cleansweep_world::Vec2>,
    states: Vec<u16>,
    vacuum: Vec<bool>,
    cleaned: Vec<u32>,
}

impl RawFrame {
    fn of(f: &cleansweep_sim::engine::Frame) -> RawFrame {
        RawFrame {
            t: f.t,
            pos: f.positions.iter().map(|v| (v.x, v.y)).collect(),
            heading: f.headings.to_vec(),
            states: f.states.to_vec(),
            vacuum: f.vacuum.to_vec(),
            cleaned: f.cleaned.to_vec(),
        }
    }
    fn json(&self) -> String {
        let p: Vec<f64> = self
            .pos
            .iter()
            .flat_map(|&(x, y)| [(x * 1e4).round() / 1e4, (y * 1e4).round() / 1e4])
            .collect();
        let h: Vec<f64> = self
            .heading
            .iter()
            .map(|v| (v.angle() * 1e4).round() / 1e4)
            .collect();
        let v: Vec<u8> = self.vacuum.iter().map(|&b| u8::from(b)).collect();
        serde_json::json!({ "t": self.t, "p": p, "h": h, "s": self.states, "v": v, "c": self.cleaned }).to_string()
    }
}

struct LiveShared {
    meta: Option<String>,
    frames: Vec<RawFrame>,
    done: bool,
    run: Option<cleansweep_sim::Run>,
    error: Option<String>,
}

struct LiveObserver(std::sync::Arc<std::sync::Mutex<LiveShared>>);

impl cleansweep_sim::Recorder for LiveObserver {
    fn start(&mut self, run: &cleansweep_sim::RunInfo, first: &cleansweep_sim::Frame) {
        let meta = serde_json::json!({ "states": run.state_names, "cleanable": run.cleanable.rows(), "agents": first.positions.len() }).to_string();
        let f = RawFrame::of(first);
        let mut s = self.0.lock().expect("the live buffer is never poisoned");
        s.meta = Some(meta);
        s.frames.push(f);
    }
    fn wants_cleaned(&self) -> bool {
        true
    }
    fn tick(&mut self, frame: &cleansweep_sim::Frame) {
        let f = RawFrame::of(frame);
        self.0
            .lock()
            .expect("the live buffer is never poisoned")
            .frames
            .push(f);
    }
}

/// A run computed in a background thread and watched as it goes (`cleansweep run --live`).
#[pyclass(name = "LiveRun", module = "cleansweep._core")]
struct PyLive {
    shared: std::sync::Arc<std::sync::Mutex<LiveShared>>,
    thread: Option<std::thread::JoinHandle<()>>,
}

#[pymethods]
impl PyLive {
    /// The run's metadata (state names, cleanable cells, agents) once it has started, as JSON.
    fn meta(&self) -> Option<String> {
        self.shared.lock().expect("not poisoned").meta.clone()
    }
    /// The frames from index `start` on (JSON strings), and whether the run has finished.
    fn frames(&self, py: Python<'_>, start: usize) -> (Vec<String>, bool) {
        // copy out under the lock, format outside it: the simulation thread waits only for the copy
        let (raw, done) = {
            let s = self.shared.lock().expect("not poisoned");
            (
                s.frames
                    .get(start..)
                    .map(|v| v.to_vec())
                    .unwrap_or_default(),
                s.done,
            )
        };
        (py.detach(|| raw.iter().map(RawFrame::json).collect()), done)
    }
    /// Wait for the run to finish and return it.
    fn result(&mut self, py: Python<'_>) -> PyResult<PyRun> {
        if let Some(t) = self.thread.take() {
            py.detach(|| t.join())
                .map_err(|_| ConfigError::new_err("the live run's thread failed"))?;
        }
        let mut s = self.shared.lock().expect("not poisoned");
        if let Some(e) = s.error.take() {
            return Err(ConfigError::new_err(e));
        }
        s.run
            .take()
            .map(|run| PyRun { run })
            .ok_or_else(|| ConfigError::new_err("the live run's result was already taken"))
    }
}

/// Start a run in a background thread, observable as it is computed.
#[pyfunction]
#[pyo3(signature = (seed, agents, max_steps, behavior = None, preset = "paper", params = None, team = Vec::new(), starts = None, comm = HashMap::new()))]
#[allow(clippy::too_many_arguments)]
fn run_live(
    seed: u64,
    agents: usize,
    max_steps: u64,
    behavior: Option<PyRef<'_, PyBehavior>>,
    preset: &str,
    params: Option<HashMap<String, f64>>,
    team: Vec<PyRef<'_, PyBehavior>>,
    starts: Option<Vec<(f64, f64)>>,
    comm: HashMap<String, f64>,
) -> PyResult<PyLive> {
    let extra = Extra {
        team: team.iter().map(|b| b.graph.clone()).collect(),
        starts,
        comm,
        record_goals: false,
        record_vectors: false,
    };
    let cfg = make_config(
        seed,
        agents,
        max_steps,
        behavior.as_deref(),
        preset,
        params,
        &extra,
    )?;
    let shared = std::sync::Arc::new(std::sync::Mutex::new(LiveShared {
        meta: None,
        frames: Vec::new(),
        done: false,
        run: None,
        error: None,
    }));
    let sh = shared.clone();
    let thread = std::thread::spawn(move || {
        let mut obs = LiveObserver(sh.clone());
        let r = cleansweep_sim::engine::run_observed(&cfg, &mut obs);
        let mut s = sh.lock().expect("not poisoned");
        match r {
            Ok(run) => s.run = Some(run),
            Err(e) => s.error = Some(e.to_string()),
        }
        s.done = true;
    });
    Ok(PyLive {
        shared,
        thread: Some(thread),
    })
}

/// The registry of schemas and operators, as JSON.
#[pyfunction]
fn registry_json() -> String {
    serde_json::json!({ "schemas": SCHEMAS, "operators": OPERATORS }).to_string()
}

/// The vacuuming task's parameters: (name, doc, min, max, whole, paper value, override path in vacuum.sweep).
#[pyfunction]
#[allow(clippy::type_complexity)]
fn task_parameters() -> Vec<(String, String, f64, f64, bool, f64, Option<String>)> {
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
fn limits<'py>(py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
    use cleansweep_sim::config::{COMM_KEYS, MAX_AGENTS, MAX_STEPS_LIMIT, WORLDS};
    let d = PyDict::new(py);
    d.set_item("max_agents", MAX_AGENTS)?;
    d.set_item("max_steps", MAX_STEPS_LIMIT)?;
    d.set_item("max_seed", u64::MAX)?;
    d.set_item("comm_keys", COMM_KEYS.to_vec())?;
    d.set_item("worlds", WORLDS.to_vec())?;
    Ok(d)
}

/// The closest of `names` to `wrong` when it is a likely typo: the one "did you mean" of the
/// engine, the language and the command line.
#[pyfunction]
fn suggest(wrong: &str, names: Vec<String>) -> Option<String> {
    cleansweep_behavior::registry::suggest(wrong, names.iter().map(String::as_str))
        .map(str::to_string)
}

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("CleansweepError", py.get_type::<CleansweepError>())?;
    m.add("BehaviorError", py.get_type::<BehaviorError>())?;
    m.add("ConfigError", py.get_type::<ConfigError>())?;
    m.add("WorldError", py.get_type::<WorldError>())?;
    m.add_class::<PyBehavior>()?;
    m.add_class::<PyBuilder>()?;
    m.add_class::<PyRun>()?;
    m.add_function(wrap_pyfunction!(run, m)?)?;
    m.add_function(wrap_pyfunction!(run_batch, m)?)?;
    m.add_function(wrap_pyfunction!(run_live, m)?)?;
    m.add_class::<PyLive>()?;
    m.add_function(wrap_pyfunction!(vacuum_task, m)?)?;
    m.add_function(wrap_pyfunction!(registry_json, m)?)?;
    m.add_function(wrap_pyfunction!(task_parameters, m)?)?;
    m.add_function(wrap_pyfunction!(compile_behavior, m)?)?;
    m.add_function(wrap_pyfunction!(format_behavior, m)?)?;
    m.add_function(wrap_pyfunction!(compile_behavior_with, m)?)?;
    m.add_function(wrap_pyfunction!(override_paths, m)?)?;
    m.add_function(wrap_pyfunction!(diagnostic_codes, m)?)?;
    m.add_function(wrap_pyfunction!(suggest, m)?)?;
    m.add_function(wrap_pyfunction!(limits, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
