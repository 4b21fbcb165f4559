//! Whole runs and batches of runs, with the GIL released. Python describes a run with one dict,
//! [`RunArgs`] (the API's `_run_args` makes it), and gets a [`PyRun`] or summaries back.

use crate::behavior::{task_params, PyBehavior};
use crate::errors::{config_err, ConfigError};
use crate::world::PyWorld;
use cleansweep_sim::batch::run_many_until;
use cleansweep_sim::engine::run_until;
use cleansweep_sim::{record, BehaviorSpec, RunConfig};
use numpy::{IntoPyArray, PyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::collections::HashMap;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

/// Ctrl-C while the engine runs. Python's handler only notes the signal; it is raised when the main
/// thread asks. The runs are on other threads, and the main thread, waiting for them, asks every 50 ms;
/// when it has come, the runs are told to stop (they ask every few hundredths of a second,
/// [`cleansweep_sim::engine::ASK_EVERY`]) and the KeyboardInterrupt is raised (so the command line says
/// "interrupted" and removes the unfinished run directory). A sweep's pool, whose threads the main
/// thread does not wait on, stops its runs when [`stop_runs`] is on.
#[derive(Default)]
pub(crate) struct CtrlC {
    raised: Option<PyErr>,
}

/// Set by [`stop_runs`]: every run of this process stops at its next question.
static STOP_RUNS: AtomicBool = AtomicBool::new(false);

/// While `on`, every run of this process, on any thread, stops at its next question and raises
/// KeyboardInterrupt; a sweep's pool turns it on when the sweep is interrupted and off once its
/// threads are done.
#[pyfunction]
pub fn stop_runs(on: bool) {
    STOP_RUNS.store(on, Ordering::Relaxed);
}

/// What a run stopped by [`stop_runs`] raises.
fn stopped() -> PyErr {
    pyo3::exceptions::PyKeyboardInterrupt::new_err("the runs were stopped")
}

impl CtrlC {
    /// Whether to go on: false once a signal's handler has raised, or [`stop_runs`] is on.
    fn go_on(&mut self) -> bool {
        if STOP_RUNS.load(Ordering::Relaxed) {
            self.raised = Some(stopped());
            return false;
        }
        match Python::attach(|py| py.check_signals()) {
            Ok(()) => true,
            Err(e) => {
                self.raised = Some(e);
                false
            }
        }
    }

    /// Wait, on the main thread with the GIL released, until `done()` (a thread doing the work), asking
    /// for Ctrl-C every 50 ms or when woken; when one has come, `stop()` once and wait on. The
    /// exception to raise, if one came.
    pub(crate) fn wait(done: impl Fn() -> bool, stop: impl Fn()) -> Option<PyErr> {
        Self::wait_at_most(done, stop, None)
    }

    /// [`CtrlC::wait`], but once Ctrl-C has come, waiting at most `after` (`None`: until `done()`).
    fn wait_at_most(
        done: impl Fn() -> bool,
        stop: impl Fn(),
        after: Option<Duration>,
    ) -> Option<PyErr> {
        let mut ctrl_c = CtrlC::default();
        let mut since: Option<std::time::Instant> = None;
        while !done() && since.is_none_or(|t| after.is_none_or(|a| t.elapsed() < a)) {
            std::thread::park_timeout(Duration::from_millis(50));
            if since.is_none() && !ctrl_c.go_on() {
                stop();
                since = Some(std::time::Instant::now());
            }
        }
        ctrl_c.raised
    }
}

/// What a run is, as Python passes it: a dict with every one of these keys.
#[derive(FromPyObject)]
#[pyo3(from_item_all)]
pub struct RunArgs {
    pub seed: u64,
    pub agents: usize,
    pub max_steps: u64,
    /// The behavior everyone runs (None: the paper's task with `preset` and `params`).
    pub behavior: Option<PyBehavior>,
    pub preset: String,
    pub params: HashMap<String, f64>,
    /// One behavior per agent (a heterogeneous team), or empty.
    pub team: Vec<PyBehavior>,
    pub starts: Option<Vec<(f64, f64)>>,
    pub comm: HashMap<String, f64>,
    pub record_trace: bool,
    pub record_goals: bool,
    pub record_vectors: bool,
    /// A world from a world file (None: the paper's room from the seed).
    pub world: Option<PyWorld>,
    /// Time units of running on a full charge (None: no battery).
    pub battery: Option<f64>,
    /// Threads that sense and decide within the run (0: every core).
    pub threads: usize,
}

impl RunArgs {
    /// The checked run configuration.
    pub fn config(&self) -> PyResult<RunConfig> {
        let mut cfg = RunConfig::paper(self.seed);
        cfg.agents = self.agents;
        cfg.max_steps = self.max_steps;
        cfg.team = self
            .team
            .iter()
            .map(|b| BehaviorSpec::Graph(b.graph.clone()))
            .collect();
        if let Some(s) = &self.starts {
            if s.len() != self.agents {
                return Err(ConfigError::new_err(format!(
                    "start positions: {} start positions for {} agents (give --start once per agent)",
                    s.len(),
                    self.agents
                )));
            }
        }
        cfg.starts = self.starts.as_ref().map(|v| {
            v.iter()
                .map(|&(x, y)| cleansweep_world::Vec2::new(x, y))
                .collect()
        });
        let mut keys: Vec<(&String, &f64)> = self.comm.iter().collect();
        keys.sort_by(|a, b| a.0.cmp(b.0));
        for (k, v) in keys {
            cfg.comm.set(k, *v).map_err(config_err)?;
        }
        if let Some(w) = &self.world {
            // the file's starts place the first agents; any others are drawn from the seed (WORLDS.md)
            cfg.in_world_file(&w.file, w.world.clone());
        }
        cfg.battery = self.battery;
        cfg.threads = self.threads;
        cfg.record_trace = self.record_trace;
        cfg.record_goals = self.record_goals;
        cfg.record_vectors = self.record_vectors;
        cfg.behavior = match &self.behavior {
            Some(b) => {
                if !self.params.is_empty() {
                    return Err(ConfigError::new_err(
                        "task parameters apply to the built-in task only, not to a given behavior",
                    ));
                }
                BehaviorSpec::Graph(b.graph.clone())
            }
            None => BehaviorSpec::Task(task_params(&self.preset, Some(self.params.clone()))?),
        };
        cfg.check().map_err(config_err)?;
        Ok(cfg)
    }
}

/// One finished run.
#[pyclass(name = "RawRun", module = "cleansweep._core", frozen)]
pub struct PyRun {
    pub run: cleansweep_sim::Run,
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

/// How long a call waits, after Ctrl-C, for its run to stop before it returns without it.
const STOP_WAIT: Duration = Duration::from_secs(1);

/// `work` on a thread of its own (asking `go_on` now and then), while this thread, with the GIL
/// released, looks for Ctrl-C. Once it has come (or [`stop_runs`]), the work is told to stop and the
/// call returns the exception within [`STOP_WAIT`]: a run stops at its next question, but one still
/// preparing a big world (the cleanable cells of a 4096-unit building take seconds) asks none until it
/// is done, so it is left to stop on its own and drop what it made.
fn on_own_thread<T: Send + 'static>(
    py: Python<'_>,
    work: impl FnOnce(&mut dyn FnMut() -> bool) -> T + Send + 'static,
) -> PyResult<T> {
    let stop = std::sync::Arc::new(AtomicBool::new(false));
    let asked = stop.clone();
    let main = std::thread::current();
    let thread = std::thread::spawn(move || {
        let r = work(&mut || !asked.load(Ordering::Relaxed) && !STOP_RUNS.load(Ordering::Relaxed));
        main.unpark();
        r
    });
    let raised = py.detach(|| {
        CtrlC::wait_at_most(
            || thread.is_finished(),
            || stop.store(true, Ordering::Relaxed),
            Some(STOP_WAIT),
        )
    });
    if let Some(e) = raised {
        // (a thread still preparing is let go: it stops at its first question)
        return Err(e);
    }
    thread
        .join()
        .map_err(|_| ConfigError::new_err("the run's thread failed"))
}

/// One run, on a thread of its own with the GIL released (Ctrl-C stops it at once).
#[pyfunction]
pub fn run(py: Python<'_>, args: RunArgs) -> PyResult<PyRun> {
    let cfg = args.config()?;
    let r = on_own_thread(py, move |go_on| run_until(&cfg, go_on))?.map_err(config_err)?;
    r.map(|run| PyRun { run }).ok_or_else(stopped)
}

/// One run streamed into the existing folder `dir` (the trace written as it goes: `trace` is `csv`,
/// `parquet` or `none`; then the other record files); the returned run holds no trace.
#[pyfunction]
#[pyo3(signature = (args, dir, trace = "csv"))]
pub fn run_to_dir(py: Python<'_>, args: RunArgs, dir: PathBuf, trace: &str) -> PyResult<PyRun> {
    let cfg = args.config()?;
    let format = trace_format(trace)?;
    let r = on_own_thread(py, move |go_on| {
        record::run_to_dir_until(&cfg, &dir, format, go_on)
    })?
    .map_err(|e| match e {
        record::RunToDirError::Config(c) => config_err(c),
        record::RunToDirError::Io(io) => pyo3::exceptions::PyOSError::new_err(io.to_string()),
        record::RunToDirError::Stopped => stopped(),
    })?;
    Ok(PyRun { run: r })
}

/// The trace file that `trace` names (`csv`, `parquet` or `none`).
pub(crate) fn trace_format(trace: &str) -> PyResult<record::TraceFile> {
    record::TraceFile::named(trace).ok_or_else(|| {
        ConfigError::new_err(format!(
            "trace format `{trace}`: expected csv, parquet or none"
        ))
    })
}

/// `trace.parquet` read back: a dict of numpy columns (t, agent, x, y, heading, state as indices, vacuum)
/// and `state_names` (`known` first). A file that cannot be read raises ValueError naming it.
#[pyfunction]
pub fn read_trace_parquet<'py>(
    py: Python<'py>,
    path: PathBuf,
    known: Vec<String>,
) -> PyResult<Bound<'py, PyDict>> {
    read_trace(py, || cleansweep_sim::parquet_trace::read(&path, &known))
}

/// `trace.csv` read back, as [`read_trace_parquet`] reads `trace.parquet`; a bad row raises ValueError
/// naming the file and the line.
#[pyfunction]
pub fn read_trace_csv<'py>(
    py: Python<'py>,
    path: PathBuf,
    known: Vec<String>,
) -> PyResult<Bound<'py, PyDict>> {
    read_trace(py, || cleansweep_sim::csv_trace::read(&path, &known))
}

/// A trace read by `read` without the GIL, as the dict the readers give Python: numpy arrays, and
/// `state_names`.
fn read_trace<'py>(
    py: Python<'py>,
    read: impl FnOnce() -> Result<cleansweep_sim::parquet_trace::TraceColumns, String> + Send,
) -> PyResult<Bound<'py, PyDict>> {
    let c = py
        .detach(read)
        .map_err(pyo3::exceptions::PyValueError::new_err)?;
    trace_columns(py, c)
}

/// A trace's columns as the dict the readers give Python: numpy arrays, and `state_names`.
fn trace_columns(
    py: Python<'_>,
    c: cleansweep_sim::parquet_trace::TraceColumns,
) -> PyResult<Bound<'_, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("t", c.t.into_pyarray(py))?;
    d.set_item("agent", c.agent.into_pyarray(py))?;
    d.set_item("x", c.x.into_pyarray(py))?;
    d.set_item("y", c.y.into_pyarray(py))?;
    d.set_item("heading", c.heading.into_pyarray(py))?;
    d.set_item("state", c.state.into_pyarray(py))?;
    d.set_item("vacuum", c.vacuum.into_pyarray(py))?;
    d.set_item("state_names", c.state_names)?;
    Ok(d)
}

/// The run `args` for each seed on `threads` threads (0: every core); summary JSON strings in seed order.
#[pyfunction]
pub fn run_batch(
    py: Python<'_>,
    seeds: Vec<u64>,
    threads: usize,
    args: RunArgs,
) -> PyResult<Vec<String>> {
    let base = args.config()?;
    let configs: Vec<RunConfig> = seeds
        .iter()
        .map(|&s| RunConfig {
            seed: s,
            ..base.clone()
        })
        .collect();
    // the runs go on threads of their own; this (the main) thread looks for Ctrl-C meanwhile, and
    // is woken at once when they are done
    let stop = AtomicBool::new(false);
    let (results, raised) = py.detach(|| {
        let main = std::thread::current();
        std::thread::scope(|s| {
            let runs = s.spawn(|| {
                let r = run_many_until(&configs, threads, &stop);
                main.unpark();
                r
            });
            let raised = CtrlC::wait(
                || runs.is_finished(),
                || stop.store(true, Ordering::Relaxed),
            );
            (runs.join().expect("the runs do not panic"), raised)
        })
    });
    let Some(results) = results else {
        return Err(raised.expect("a batch stops early only on a signal"));
    };
    results
        .into_iter()
        .map(|r| r.map(|s| s.to_json()).map_err(config_err))
        .collect()
}
