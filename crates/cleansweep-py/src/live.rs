//! Live runs (`cleansweep run --live`): the run computed in a background thread, each time unit
//! copied raw into a buffer that the viewer's server reads; the simulation never waits for it.

use crate::errors::ConfigError;
use crate::run::{PyRun, RunArgs};
use pyo3::prelude::*;

/// One time unit of a live run, kept raw: the watcher formats it, so the simulation thread only copies.
#[derive(Clone)]
struct RawFrame {
    t: u64,
    pos: Vec<(f64, f64)>,
    heading: Vec<cleansweep_world::Vec2>,
    states: Vec<u16>,
    vacuum: Vec<bool>,
    cleaned: Vec<u32>,
    /// The people and pets, then the clutter present: `(x, y, r)`.
    discs: Vec<(f64, f64, f64)>,
    actors: usize,
    battery: Vec<f64>,
}

impl RawFrame {
    fn of(f: &cleansweep_sim::Frame) -> RawFrame {
        RawFrame {
            t: f.t,
            pos: f.positions.iter().map(|v| (v.x, v.y)).collect(),
            heading: f.headings.to_vec(),
            states: f.states.to_vec(),
            vacuum: f.vacuum.to_vec(),
            cleaned: f.cleaned.to_vec(),
            discs: f.discs.iter().map(|d| (d.c.x, d.c.y, d.r)).collect(),
            actors: f.actors,
            battery: f.battery.to_vec(),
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
        let r4 = |x: f64| (x * 1e4).round() / 1e4;
        let (actors, clutter) = self.discs.split_at(self.actors.min(self.discs.len()));
        let a: Vec<f64> = actors
            .iter()
            .flat_map(|&(x, y, _)| [r4(x), r4(y)])
            .collect();
        let k: Vec<[f64; 3]> = clutter.iter().map(|&(x, y, r)| [r4(x), r4(y), r]).collect();
        let b: Vec<f64> = self
            .battery
            .iter()
            .map(|&c| (c * 1e3).round() / 1e3)
            .collect();
        serde_json::json!({ "t": self.t, "p": p, "h": h, "s": self.states, "v": v, "c": self.cleaned, "a": a, "k": k, "b": b }).to_string()
    }
}

/// The most robot positions (robots times time units) a live run keeps for its pages by default: about
/// 2 GB here (39 bytes a position, measured with 2,000 robots) and 1.4 GB in the browser. Beyond it the
/// run goes on (and is saved whole at its end), but its frames are no longer kept: a swarm's would fill
/// the memory, and the page's, long before its end. Only the newest is, with the cells cleaned since,
/// so that a page goes on showing the run as it is now.
pub const LIVE_HELD_ROWS: usize = 50_000_000;

struct LiveShared {
    meta: Option<String>,
    frames: Vec<RawFrame>,
    /// Robot positions held in `frames`, and the most it may hold.
    held: usize,
    most: usize,
    /// The first time unit not kept, once the frames reached `most`.
    full_at: Option<u64>,
    /// Once full: the newest frame, and every cell cleaned from `full_at` on, in the order cleaned.
    newest: Option<RawFrame>,
    cleaned_since_full: Vec<u32>,
    done: bool,
    run: Option<cleansweep_sim::Run>,
    error: Option<String>,
}

struct LiveObserver(std::sync::Arc<std::sync::Mutex<LiveShared>>);

impl cleansweep_sim::Recorder for LiveObserver {
    fn start(&mut self, run: &cleansweep_sim::RunInfo, first: &cleansweep_sim::Frame) {
        // the people and pets as world.json lists them (people first)
        let cast = run.world.cast();
        let actors: Vec<serde_json::Value> = cast
            .people
            .iter()
            .map(|p| serde_json::json!({ "name": p.name, "kind": "person", "radius": p.radius, "max_speed": p.speed }))
            .chain(cast.pets.iter().map(|p| serde_json::json!({ "name": p.name, "kind": "pet", "species": p.species.name(), "radius": p.radius, "max_speed": p.speed })))
            .collect();
        let meta = serde_json::json!({ "states": run.state_names, "cleanable": run.cleanable.rows(), "agents": first.positions.len(), "actors": actors }).to_string();
        let f = RawFrame::of(first);
        let mut s = self.0.lock().expect("the live buffer is never poisoned");
        s.meta = Some(meta);
        s.keep(f);
    }
    fn wants_cleaned(&self) -> bool {
        true
    }
    fn tick(&mut self, frame: &cleansweep_sim::Frame) {
        // copied outside the lock, so that the server's reads wait only for the push (once the frames are
        // full, the copy is the newest frame's: it replaces the one before)
        let f = RawFrame::of(frame);
        self.0.lock().expect("not poisoned").keep(f);
    }
}

impl LiveShared {
    /// Keep frame `f`, unless the frames held would pass the most: then none is kept from it on but the
    /// newest, and the cells cleaned.
    fn keep(&mut self, f: RawFrame) {
        let rows = f.pos.len().max(1);
        if self.full_at.is_some() || self.held + rows > self.most {
            self.full_at.get_or_insert(f.t);
            self.cleaned_since_full.extend_from_slice(&f.cleaned);
            self.newest = Some(f);
            return;
        }
        self.held += rows;
        self.frames.push(f);
    }
}

/// A run computed in a background thread and watched as it goes (`cleansweep run --live`).
#[pyclass(name = "LiveRun", module = "cleansweep._core")]
pub struct PyLive {
    shared: std::sync::Arc<std::sync::Mutex<LiveShared>>,
    /// The run's thread, until [`PyLive::result`] joins it. (Behind a lock, so that every method takes
    /// `&self`: the server's thread asks for frames while the main thread waits in `result`, and a
    /// `&mut self` method would hold the object's borrow for the whole run.)
    thread: std::sync::Mutex<Option<std::thread::JoinHandle<()>>>,
    /// Set when the waiting side was interrupted: the run stops at its next question.
    stop: std::sync::Arc<std::sync::atomic::AtomicBool>,
}

#[pymethods]
impl PyLive {
    /// The run's metadata (state names, cleanable cells, agents) once it has started, as JSON.
    fn meta(&self) -> Option<String> {
        self.shared.lock().expect("not poisoned").meta.clone()
    }
    /// At most `most` frames from index `start` on (JSON strings); whether the run has finished; and, once
    /// the frames kept reached their most, the first time unit not kept.
    #[pyo3(signature = (start, most = usize::MAX))]
    fn frames(
        &self,
        py: Python<'_>,
        start: usize,
        most: usize,
    ) -> (Vec<String>, bool, Option<u64>) {
        // copy out under the lock, format outside it: the simulation thread waits only for the copy
        let (raw, done, full_at) = {
            let s = self.shared.lock().expect("not poisoned");
            let end = start.saturating_add(most).min(s.frames.len());
            (
                s.frames
                    .get(start..end)
                    .map(|v| v.to_vec())
                    .unwrap_or_default(),
                s.done,
                s.full_at,
            )
        };
        (
            py.detach(|| raw.iter().map(RawFrame::json).collect()),
            done,
            full_at,
        )
    }
    /// Once the frames kept are full: the newest frame if it is later than time unit `after`, as JSON
    /// whose cells cleaned are those cleaned since the first `cells_seen` of the cells cleaned from the
    /// first time unit not kept on; with its time and the count of those cells.
    #[pyo3(signature = (after = None, cells_seen = 0))]
    fn newest(
        &self,
        py: Python<'_>,
        after: Option<u64>,
        cells_seen: usize,
    ) -> Option<(String, u64, usize)> {
        let (raw, cells) = {
            let s = self.shared.lock().expect("not poisoned");
            let f = s
                .newest
                .as_ref()
                .filter(|f| after.is_none_or(|a| f.t > a))?;
            let all = &s.cleaned_since_full;
            let mut raw = f.clone();
            raw.cleaned = all[cells_seen.min(all.len())..].to_vec();
            (raw, all.len())
        };
        let t = raw.t;
        Some((py.detach(|| raw.json()), t, cells))
    }
    /// Stop the run at its next question and wait for its thread to end (when nothing will watch it: the
    /// page's server could not start).
    fn stop(&self, py: Python<'_>) {
        self.stop.store(true, std::sync::atomic::Ordering::Relaxed);
        let thread = self.thread.lock().expect("not poisoned").take();
        if let Some(t) = thread {
            // (a thread that failed has said so in the shared state; nothing more to tell here)
            let _ = py.detach(|| t.join());
        }
    }
    /// Wait for the run to finish and return it. Ctrl-C while waiting stops the run and raises.
    fn result(&self, py: Python<'_>) -> PyResult<PyRun> {
        let thread = self.thread.lock().expect("not poisoned").take();
        if let Some(t) = thread {
            let stop = &self.stop;
            let (raised, joined) = py.detach(|| {
                // Python raises a signal's exception only on this thread
                let raised = crate::run::CtrlC::wait(
                    || t.is_finished(),
                    || stop.store(true, std::sync::atomic::Ordering::Relaxed),
                );
                (raised, t.join())
            });
            if let Some(e) = raised {
                return Err(e);
            }
            joined.map_err(|_| ConfigError::new_err("the live run's thread failed"))?;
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

/// Start a run in a background thread, observable as it is computed; its pages are kept at most
/// `held_rows` robot positions (then the run goes on unwatched). With `dir` (an existing folder), the run is
/// written there as it goes, as `run_to_dir` writes it (its trace streamed to the file `trace` names, none
/// kept in memory); without, the run keeps its trace in memory.
#[pyfunction]
#[pyo3(signature = (args, held_rows = LIVE_HELD_ROWS, dir = None, trace = "csv"))]
pub fn run_live(
    args: RunArgs,
    held_rows: usize,
    dir: Option<std::path::PathBuf>,
    trace: &str,
) -> PyResult<PyLive> {
    let cfg = args.config()?;
    let format = crate::run::trace_format(trace)?;
    let shared = std::sync::Arc::new(std::sync::Mutex::new(LiveShared {
        meta: None,
        frames: Vec::new(),
        held: 0,
        most: held_rows,
        full_at: None,
        newest: None,
        cleaned_since_full: Vec::new(),
        done: false,
        run: None,
        error: None,
    }));
    let sh = shared.clone();
    let stop = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
    let asked = stop.clone();
    let thread = std::thread::spawn(move || {
        let mut obs = LiveObserver(sh.clone());
        let mut go_on = || !asked.load(std::sync::atomic::Ordering::Relaxed);
        let r: Result<Option<cleansweep_sim::Run>, String> = match &dir {
            None => cleansweep_sim::engine::run_observed_until(&cfg, &mut obs, &mut go_on)
                .map_err(|e| e.to_string()),
            Some(d) => {
                use cleansweep_sim::record::RunToDirError;
                match cleansweep_sim::record::run_to_dir_observed_until(
                    &cfg,
                    d,
                    format,
                    Some(&mut obs),
                    &mut go_on,
                ) {
                    Ok(run) => Ok(Some(run)),
                    Err(RunToDirError::Stopped) => Ok(None),
                    Err(RunToDirError::Config(e)) => Err(e.to_string()),
                    Err(RunToDirError::Io(e)) => {
                        Err(format!("cannot write the run into {}: {e}", d.display()))
                    }
                }
            }
        };
        let mut s = sh.lock().expect("not poisoned");
        match r {
            Ok(Some(run)) => s.run = Some(run),
            Ok(None) => s.error = Some("the live run was stopped".into()),
            Err(e) => s.error = Some(e),
        }
        s.done = true;
    });
    Ok(PyLive {
        shared,
        thread: std::sync::Mutex::new(Some(thread)),
        stop,
    })
}
