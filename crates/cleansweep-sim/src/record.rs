//! The run directory of `SIMULATION.md`: `world.json`, `trace.csv` and `summary.json`
//! (`figure.png` is drawn by the Python side, which reads these files).

use crate::recorder::{write_trace_row, TRACE_HEADER};
use crate::run::Run;
use cleansweep_world::World;
use serde::Serialize;
use std::fs;
use std::io::{self, BufWriter, Write};
use std::path::Path;

#[derive(Serialize)]
struct WorldJson<'a> {
    /// The world's defining data (size, body constants, obstacles), as the world serializes it.
    #[serde(flatten)]
    world: &'a World,
    start: Vec<[f64; 2]>,
    cleanable: Vec<String>,
    /// Extra: the top-level coordinator's states, in the order of their indices.
    states: &'a [String],
    /// Extra: the run's seed (the paper's room is generated from it).
    seed: u64,
    /// WORLDS.md: the people and pets (indexed by actors.csv's `actor`), and the clutter with the times
    /// each piece appeared and was taken away.
    actors: &'a [crate::actors::ActorInfo],
    clutter: &'a [crate::actors::ClutterRecord],
}

/// `world.json` as a string.
pub fn world_json(run: &Run) -> String {
    let doc = WorldJson {
        world: &run.world,
        start: run.starts.iter().map(|p| [p.x, p.y]).collect(),
        cleanable: run.cleanable.rows(),
        states: &run.state_names,
        seed: run.seed,
        actors: &run.household.actors,
        clutter: &run.household.clutter,
    };
    serde_json::to_string_pretty(&doc).expect("world.json always serialises")
}

/// `cleaning.json`: the clean-cell count at each time unit, and the time unit each cell was cleaned
/// (row-major, `j * width + i`; -1 for a cell that is not cleanable, `null` for one never cleaned).
/// What the viewer draws; `cleansweep verify` checks it against its own recomputation.
pub fn cleaning_json(run: &Run) -> String {
    // written straight into the text, as serde_json writes the document (no value a cell: a 4096-unit
    // room has 16.7 M cells, half a gigabyte of values for 84 MB of text)
    use std::fmt::Write as _;
    let c = &run.cleanable;
    let mut out = String::with_capacity(32 + 6 * run.clean_counts.len() + 5 * c.nx * c.ny);
    out.push_str("{\"clean_counts\":");
    out.push_str(&serde_json::to_string(&run.clean_counts).expect("counts always serialise"));
    out.push_str(",\"clean_time\":[");
    for j in 0..c.ny {
        for i in 0..c.nx {
            if i + j > 0 {
                out.push(',');
            }
            if !c.is_cleanable(i, j) {
                out.push_str("-1");
            } else {
                match run.cleaned_at[j * c.nx + i] {
                    u32::MAX => out.push_str("null"),
                    t => write!(out, "{t}").expect("writing to a String cannot fail"),
                }
            }
        }
    }
    out.push_str("]}");
    out
}

/// Write `actors.csv` (WORLDS.md): `t,actor,x,y`, one row per actor per time unit from `t = 0`.
pub fn write_actors<W: Write>(run: &Run, out: W) -> io::Result<()> {
    let mut out = BufWriter::with_capacity(1 << 16, out);
    writeln!(out, "t,actor,x,y")?;
    let n = run.household.actors.len();
    for (k, p) in run.household.track.iter().enumerate() {
        // a track is empty without actors
        writeln!(out, "{},{},{},{}", k / n, k % n, p.x, p.y)?;
    }
    out.flush()
}

/// Write `trace.csv` to `out` from a trace kept in memory (the same bytes as a [`crate::CsvTrace`]
/// streamed while the run went).
pub fn write_trace<W: Write>(run: &Run, out: W) -> io::Result<()> {
    let mut out = BufWriter::with_capacity(1 << 16, out);
    writeln!(out, "{TRACE_HEADER}")?;
    for r in &run.trace {
        write_trace_row(&mut out, r, &run.state_names)?;
    }
    out.flush()
}

/// Which trace file a run directory gets.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TraceFile {
    /// `trace.csv` (SIMULATION.md; the default).
    Csv,
    /// `trace.parquet`: the same columns as Parquet (see [`crate::parquet_trace`]).
    Parquet,
    /// No trace: only the summary and the other records.
    None,
}

impl TraceFile {
    /// The format named `name` (`csv`, `parquet`, `none`).
    pub fn named(name: &str) -> Option<TraceFile> {
        match name {
            "csv" => Some(TraceFile::Csv),
            "parquet" => Some(TraceFile::Parquet),
            "none" => Some(TraceFile::None),
            _ => None,
        }
    }
}

/// Run `cfg` into the run directory `dir` (an existing folder): the trace is streamed to `trace.csv` or
/// `trace.parquet` as the run goes (the run keeps none in memory), then the other record files are
/// written.
pub fn run_to_dir(
    cfg: &crate::RunConfig,
    dir: &Path,
    trace: TraceFile,
) -> Result<Run, RunToDirError> {
    run_to_dir_until(cfg, dir, trace, &mut || true)
}

/// [`run_to_dir`], asking `go_on` now and then whether to go on ([`crate::engine::run_until`]):
/// [`RunToDirError::Stopped`] when it said no, with what was written so far left in `dir`.
pub fn run_to_dir_until(
    cfg: &crate::RunConfig,
    dir: &Path,
    trace: TraceFile,
    go_on: &mut dyn FnMut() -> bool,
) -> Result<Run, RunToDirError> {
    run_to_dir_observed_until(cfg, dir, trace, None, go_on)
}

/// [`run_to_dir_until`], reporting every time unit to `observer` too, as it is computed (a live run
/// written into its run directory as it goes).
pub fn run_to_dir_observed_until(
    cfg: &crate::RunConfig,
    dir: &Path,
    trace: TraceFile,
    mut observer: Option<&mut dyn crate::Recorder>,
    go_on: &mut dyn FnMut() -> bool,
) -> Result<Run, RunToDirError> {
    let mut cfg = cfg.clone();
    cfg.record_trace = false;
    // the run, with `sink` (if any) and the observer getting every frame
    let mut run_with = |sink: Option<&mut dyn crate::Recorder>| -> Result<Run, RunToDirError> {
        let mut sim = crate::Sim::new(&cfg)?;
        if let Some(s) = sink {
            sim.add_recorder(Box::new(s));
        }
        if let Some(o) = observer.take() {
            sim.add_recorder(Box::new(o));
        }
        if !crate::engine::tick_to_end(&mut sim, cfg.agents, go_on) {
            return Err(RunToDirError::Stopped);
        }
        Ok(sim.finish())
    };
    let run = match trace {
        TraceFile::Csv => {
            let mut csv = crate::CsvTrace::new(fs::File::create(dir.join("trace.csv"))?);
            let run = run_with(Some(&mut csv))?;
            csv.finish()?;
            run
        }
        TraceFile::Parquet => {
            let file = fs::File::create(dir.join("trace.parquet"))?;
            let mut pq = crate::ParquetTrace::new(BufWriter::with_capacity(1 << 16, file))?;
            let run = run_with(Some(&mut pq))?;
            pq.finish()?.flush()?;
            run
        }
        TraceFile::None => run_with(None)?,
    };
    // asked once more before the records are written: a run too short to have asked (or one that was
    // told to stop while it finished) writes nothing more into a folder its caller may be removing
    if !go_on() {
        return Err(RunToDirError::Stopped);
    }
    write_dir_but_trace(&run, dir)?;
    Ok(run)
}

/// Why [`run_to_dir`] failed: the configuration, or the files.
#[derive(Debug, thiserror::Error)]
pub enum RunToDirError {
    #[error(transparent)]
    Config(#[from] crate::ConfigError),
    #[error(transparent)]
    Io(#[from] io::Error),
    /// The run was asked to stop before its end.
    #[error("the run was stopped before its end")]
    Stopped,
}

/// Write the record files (`world.json`, `trace.csv`, `summary.json`, `cleaning.json`, `actors.csv`
/// in a world with people or pets, `battery.csv` with a battery, and `vectors.csv` when vectors were
/// recorded) into `dir`.
pub fn write_dir(run: &Run, dir: &Path) -> io::Result<()> {
    write_trace(run, fs::File::create(dir.join("trace.csv"))?)?;
    write_dir_but_trace(run, dir)
}

/// Write every record file except `trace.csv` (for a run that streamed its trace there as it went).
pub fn write_dir_but_trace(run: &Run, dir: &Path) -> io::Result<()> {
    fs::write(dir.join("world.json"), world_json(run) + "\n")?;
    fs::write(dir.join("summary.json"), run.summary.to_json() + "\n")?;
    let mut cleaning = cleaning_json(run);
    cleaning.push('\n');
    fs::write(dir.join("cleaning.json"), cleaning)?;
    if !run.household.actors.is_empty() {
        write_actors(run, fs::File::create(dir.join("actors.csv"))?)?;
    }
    if !run.battery.is_empty() {
        let mut out = BufWriter::new(fs::File::create(dir.join("battery.csv"))?);
        writeln!(out, "t,agent,charge")?;
        let n = run.starts.len().max(1);
        for (k, c) in run.battery.iter().enumerate() {
            writeln!(out, "{},{},{}", k / n, k % n, c)?;
        }
        out.flush()?;
    }
    if !run.vector_labels.is_empty() {
        let mut out = BufWriter::new(fs::File::create(dir.join("vectors.csv"))?);
        writeln!(out, "t,agent,schema,vx,vy")?;
        for &(t, a, l, x, y) in &run.vectors {
            writeln!(out, "{t},{a},{},{x},{y}", run.vector_labels[l as usize])?;
        }
        out.flush()?;
    }
    Ok(())
}
