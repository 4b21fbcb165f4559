//! Recorders: the sinks the loop writes each time unit to, as it goes.
//!
//! The trace in memory (for the Python API), a streaming `trace.csv` writer (for the run directory: a
//! run's memory does not grow with its trace), the goal and vector logs, and the live viewer's observer
//! are all [`Recorder`]s. The loop hands each a [`Frame`] after every time unit and never waits on one.

use crate::run::TraceRow;
use cleansweep_world::cleanable::Cleanable;
use cleansweep_world::{Vec2, World};
use std::io::{self, BufWriter, Write};

/// What a recorder learns once, before the first time unit.
pub struct RunInfo<'a> {
    pub world: &'a World,
    pub cleanable: &'a Cleanable,
    /// The team's state names: [`Frame::states`] index these.
    pub state_names: &'a [String],
    /// The labels of [`Frame::vectors`].
    pub vector_labels: &'a [String],
}

/// What a recorder sees after each time unit (and once for `t = 0`, the start).
pub struct Frame<'a> {
    pub t: u64,
    pub positions: &'a [Vec2],
    /// Unit vectors of the headings (the angle is computed only by recorders that want it).
    pub headings: &'a [Vec2],
    /// Per agent, the state that drove the motion from `t - 1` to `t`.
    pub states: &'a [u16],
    /// Per agent, whether the vacuum was on during that motion.
    pub vacuum: &'a [bool],
    /// The cells cleaned in this time unit (only when a recorder asked for them).
    pub cleaned: &'a [u32],
    /// With vector recording: `(agent, label, vx, vy)` for each motor schema that acted, then the
    /// agent's command (label 0, `sum`, clipped to the maximum speed).
    pub vectors: &'a [(u32, u16, f64, f64)],
    /// With goal recording: `(agent, cell)` for each new dirt target chosen in this time unit.
    pub goals: &'a [(u32, u32)],
    /// In a household: the people and pets (the first `actors` discs, in world.json's `actors` order),
    /// then the clutter present now; empty otherwise.
    pub discs: &'a [cleansweep_world::actors::Disc],
    pub actors: usize,
    /// With a battery: each agent's charge as a share of a full one.
    pub battery: &'a [f64],
}

/// A sink for the run as it is computed. Calls must be cheap: the loop does not wait.
pub trait Recorder: Send {
    /// Before the first time unit, with the start as frame `t = 0`.
    fn start(&mut self, _run: &RunInfo, _first: &Frame) {}
    /// After each time unit.
    fn tick(&mut self, frame: &Frame);
    /// Whether this recorder reads [`Frame::cleaned`] (the engine logs cleaned cells only if one does).
    fn wants_cleaned(&self) -> bool {
        false
    }
}

/// A recorder lent to a run: the caller keeps it (and what it gathered) when the run is finished.
impl<R: Recorder + ?Sized> Recorder for &mut R {
    fn start(&mut self, run: &RunInfo, first: &Frame) {
        (**self).start(run, first)
    }
    fn tick(&mut self, frame: &Frame) {
        (**self).tick(frame)
    }
    fn wants_cleaned(&self) -> bool {
        (**self).wants_cleaned()
    }
}

/// The trace in memory, one row per agent per time unit (`Run::trace`).
#[derive(Default)]
pub struct TraceMemory {
    pub rows: Vec<TraceRow>,
}

impl Frame<'_> {
    /// The frame's trace rows, one per agent.
    #[inline]
    pub fn trace_rows(&self) -> impl Iterator<Item = TraceRow> + '_ {
        (0..self.positions.len()).map(|a| TraceRow {
            t: self.t as u32,
            agent: a as u32,
            x: self.positions[a].x,
            y: self.positions[a].y,
            heading: self.headings[a].angle(),
            state: self.states[a],
            vacuum: self.vacuum[a],
        })
    }
}

impl Recorder for TraceMemory {
    fn start(&mut self, _run: &RunInfo, first: &Frame) {
        self.tick(first);
    }
    #[inline]
    fn tick(&mut self, f: &Frame) {
        self.rows.extend(f.trace_rows());
    }
}

/// The trace's header line in `trace.csv`.
pub const TRACE_HEADER: &str = "t,agent,x,y,heading,state,vacuum";

/// Write one trace row as a `trace.csv` line. Floats are written in the shortest form that reads back
/// to the same bits, so a recomputation from the file sees exactly the positions the engine used.
#[inline]
pub fn write_trace_row<W: Write>(
    out: &mut W,
    r: &TraceRow,
    state_names: &[String],
) -> io::Result<()> {
    writeln!(
        out,
        "{},{},{},{},{},{},{}",
        r.t,
        r.agent,
        r.x,
        r.y,
        r.heading,
        state_names[r.state as usize],
        u8::from(r.vacuum)
    )
}

/// `trace.csv`, streamed to a writer as the run goes: the run keeps no trace in memory.
/// The first I/O error stops the writing and is kept for [`CsvTrace::finish`].
pub struct CsvTrace<W: Write> {
    out: BufWriter<W>,
    state_names: Vec<String>,
    error: Option<io::Error>,
}

impl<W: Write> CsvTrace<W> {
    pub fn new(out: W) -> CsvTrace<W> {
        CsvTrace {
            out: BufWriter::with_capacity(1 << 16, out),
            state_names: Vec::new(),
            error: None,
        }
    }

    /// Flush and hand back the writer, or the first error met.
    pub fn finish(mut self) -> io::Result<W> {
        if let Some(e) = self.error.take() {
            return Err(e);
        }
        self.out.into_inner().map_err(|e| e.into_error())
    }

    fn write(&mut self, f: &Frame) -> io::Result<()> {
        for r in f.trace_rows() {
            write_trace_row(&mut self.out, &r, &self.state_names)?;
        }
        Ok(())
    }
}

impl<W: Write + Send> Recorder for CsvTrace<W> {
    fn start(&mut self, run: &RunInfo, first: &Frame) {
        self.state_names = run.state_names.to_vec();
        if let Err(e) = writeln!(self.out, "{TRACE_HEADER}") {
            self.error = Some(e);
        }
        self.tick(first);
    }
    fn tick(&mut self, f: &Frame) {
        if self.error.is_none() {
            if let Err(e) = self.write(f) {
                self.error = Some(e);
            }
        }
    }
}

/// Every dirt target an agent chose, with the time: `(t, agent, cell)` (`Run::goals`).
#[derive(Default)]
pub struct GoalLog {
    pub rows: Vec<(u32, u32, u32)>,
}

impl Recorder for GoalLog {
    fn tick(&mut self, f: &Frame) {
        self.rows
            .extend(f.goals.iter().map(|&(a, c)| (f.t as u32, a, c)));
    }
}

/// Every motor schema's output per agent per time unit: `(t, agent, label, vx, vy)` (`Run::vectors`).
#[derive(Default)]
pub struct VectorLog {
    pub rows: Vec<(u32, u32, u16, f64, f64)>,
}

impl Recorder for VectorLog {
    fn tick(&mut self, f: &Frame) {
        self.rows.extend(
            f.vectors
                .iter()
                .map(|&(a, l, x, y)| (f.t as u32, a, l, x, y)),
        );
    }
}
