//! Fuzzing world files: mutated world files through everything a run does with them.
//!
//! Each input is read (`file::parse`), built (`WorldFile::world`), run for a few time units with the
//! bundled `household` behavior (its people, pets, clutter and dock, a battery half the time, one to three
//! robots) and recorded (world.json, cleaning.json, actors.csv, the trace, summary.json). A refusal is
//! fine; it must say something, and a file error must point inside the file. A panic is caught and the
//! input kept. A run is a fixed number of time units, so an input cannot run forever in it; the slowest
//! input's time is reported (by `world-fuzz`), never judged. The mutations replace numbers with awkward ones (zero, negatives, the
//! extremes, `nan`, `inf`), delete, duplicate and swap lines, insert the tables WORLDS.md names, truncate
//! and splice bytes, starting from the bundled worlds. Everything is drawn from one seeded ChaCha8
//! stream, so a run repeats exactly.
//!
//! `cargo run --release -p cleansweep-sim --bin world-fuzz -- --iterations 20000` (in `make fuzz`).

use crate::{engine, record, BehaviorSpec, RunConfig};
use cleansweep_behavior::Assemblage;
use cleansweep_world::file;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::panic::{catch_unwind, AssertUnwindSafe};

/// The bundled worlds, the corpus every input starts from.
pub const CORPUS: &[&str] = &[
    include_str!("../../../python/cleansweep/worlds/flat.toml"),
    include_str!("../../../python/cleansweep/worlds/flat_busy.toml"),
    include_str!("../../../python/cleansweep/worlds/dining_room.toml"),
    include_str!("../../../python/cleansweep/worlds/hallway.toml"),
    include_str!("../../../python/cleansweep/worlds/office.toml"),
    include_str!("../../../python/cleansweep/worlds/paper_room.toml"),
];

/// The behavior the inputs are run with: the one that uses every part of a household.
const HOUSEHOLD: &str = include_str!("../../../python/cleansweep/behaviors/household.sweep");

/// What a fuzzing run found.
#[derive(Debug, Default)]
pub struct Report {
    pub inputs: u64,
    /// Inputs refused when read, when built, and when the run was set up.
    pub refused_reading: u64,
    pub refused_building: u64,
    pub refused_running: u64,
    /// Inputs that ran and were recorded.
    pub ran: u64,
    /// (what went wrong, the input).
    pub failures: Vec<(String, String)>,
    /// The longest any one input took (reported, not judged).
    pub slowest: std::time::Duration,
}

/// Numbers that world files get wrong.
const AWKWARD: &[&str] = &[
    "0",
    "-0",
    "-1",
    "-0.5",
    "1e-300",
    "1e300",
    "1e400",
    "nan",
    "inf",
    "-inf",
    "0.0001",
    "2",
    "0.5",
    "3.8",
    "99999999999",
    "1000000",
    "4096",
    "65",
    "0.49",
    "0.51",
];

/// Tables a world file may have (WORLDS.md), with plausible keys.
const TABLES: &[&str] = &[
    "[[person]]\nname = \"zed\"\nroute = [[2, 2], [6, 2]]\n",
    "[[person]]\nroute = [[1, 1]]\npause = [0, 0]\nspeed = 9\n",
    "[[pet]]\nkind = \"cat\"\n",
    "[[pet]]\nname = \"fido\"\nkind = \"dog\"\nradius = 0.3\nspeed = 4\n",
    "[[clutter]]\nkind = \"toy\"\ncount = 3\nradius = 0.3\nappear = [0, 10]\nstay = [1, 5]\n",
    "[[clutter]]\nkind = \"sock\"\ncount = 40\nradius = 1.5\nappear = [0, 0]\nregion = \"hall\"\n",
    "[dock]\nx = 1\ny = 1\n",
    "[generate]\ncoverage = 0.3\n",
    "[[start]]\nx = 1\ny = 1\nheading = 1.0\n",
    "[[obstacle]]\ncircle = [2, 2, 0.5]\nfragile = true\n",
    "[[obstacle]]\npolygon = [[1, 1], [3, 1], [2, 3]]\n",
    "[[obstacle]]\nbox = [3, 3, 1, 1]\n",
    "[[region]]\nname = \"r\"\nkind = \"dining_room\"\nbox = [0, 0, 5, 5]\n",
    "[[wall]]\npoints = [[0, 5], [10, 5]]\nthickness = 0.2\n",
    "[[wall]]\npoints = [[3, 3]]\n",
];

/// Bytes to insert.
const BYTES: &[char] = &[
    '[', ']', '{', '}', '=', '"', ',', '.', '\n', '-', '0', '1', '9', 'e', '#', ' ',
];

fn pick<'a, T>(rng: &mut ChaCha8Rng, xs: &'a [T]) -> &'a T {
    &xs[rng.random_range(0..xs.len())]
}

/// The byte ranges of the numbers in `src` (a digit run with its sign, point and exponent).
fn numbers(src: &str) -> Vec<(usize, usize)> {
    let b = src.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        if b[i].is_ascii_digit() && (i == 0 || !b[i - 1].is_ascii_alphabetic() && b[i - 1] != b'_')
        {
            let start = if i > 0 && b[i - 1] == b'-' { i - 1 } else { i };
            let mut j = i;
            while j < b.len() && (b[j].is_ascii_digit() || b"._eE+-".contains(&b[j])) {
                j += 1;
            }
            out.push((start, j));
            i = j;
        } else {
            i += 1;
        }
    }
    out
}

/// The nearest char boundary of `s` at or before `k`.
fn floor_boundary(s: &str, k: usize) -> usize {
    let mut k = k.min(s.len());
    while !s.is_char_boundary(k) {
        k -= 1;
    }
    k
}

/// One mutation of `src` (`other`: another file of the corpus, for splices).
fn mutate(rng: &mut ChaCha8Rng, src: &str, other: &str) -> String {
    let lines: Vec<&str> = src.split_inclusive('\n').collect();
    match rng.random_range(0..9) {
        0..=2 => {
            let nums = numbers(src);
            if nums.is_empty() {
                return src.to_string();
            }
            let (a, b) = *pick(rng, &nums);
            let with = if rng.random_bool(0.7) {
                pick(rng, AWKWARD).to_string()
            } else {
                format!("{:.3}", rng.random_range(-5.0..120.0))
            };
            format!("{}{}{}", &src[..a], with, &src[b..])
        }
        3 if !lines.is_empty() => {
            let k = rng.random_range(0..lines.len());
            let mut l = lines.clone();
            l.remove(k);
            l.concat()
        }
        4 if !lines.is_empty() => {
            let k = rng.random_range(0..lines.len());
            let mut l = lines.clone();
            l.insert(k, lines[k]);
            l.concat()
        }
        5 if lines.len() > 1 => {
            let (a, b) = (
                rng.random_range(0..lines.len()),
                rng.random_range(0..lines.len()),
            );
            let mut l = lines.clone();
            l.swap(a, b);
            l.concat()
        }
        6 => {
            let k = rng.random_range(0..=lines.len());
            let table = *pick(rng, TABLES);
            // a table inserted mid-file takes the keys below it as its own, as TOML reads it
            format!("{}\n{table}{}", lines[..k].concat(), lines[k..].concat())
        }
        7 => {
            let k = floor_boundary(src, rng.random_range(0..=src.len()));
            if rng.random_bool(0.5) {
                src[..k].to_string()
            } else {
                let j = floor_boundary(other, rng.random_range(0..=other.len()));
                format!("{}{}", &src[..k], &other[j..])
            }
        }
        _ => {
            let k = floor_boundary(src, rng.random_range(0..=src.len()));
            if rng.random_bool(0.5) && k < src.len() {
                let mut s = src.to_string();
                s.remove(k);
                s
            } else {
                let mut s = src.to_string();
                s.insert(k, *pick(rng, BYTES));
                s
            }
        }
    }
}

/// How far an input got.
enum Outcome {
    RefusedReading,
    RefusedBuilding,
    RefusedRunning,
    Ran,
}

/// A refusal of `what` by `e`, which must say something.
fn refused(e: &dyn std::fmt::Display, what: &str, outcome: Outcome) -> Result<Outcome, String> {
    if e.to_string().trim().is_empty() {
        Err(format!("{what} refused without a message"))
    } else {
        Ok(outcome)
    }
}

/// Read, build, run and record `src` (`agents` robots, an optional battery, `ticks` time units); `Err`
/// says which property broke.
fn exercise(
    src: &str,
    graph: &Assemblage,
    agents: usize,
    battery: Option<f64>,
    ticks: u64,
) -> Result<Outcome, String> {
    let f = match file::parse(src) {
        Ok(f) => f,
        Err(errors) => {
            if errors.is_empty() {
                return Err("parse failed with no error".into());
            }
            for e in &errors {
                if e.message.trim().is_empty() {
                    return Err(format!("error {} without a message", e.code));
                }
                if e.span.start > e.span.end || e.span.end > src.len() {
                    return Err(format!(
                        "error {} points outside the file ({:?} in {} bytes): {}",
                        e.code,
                        e.span,
                        src.len(),
                        e.message
                    ));
                }
            }
            return Ok(Outcome::RefusedReading);
        }
    };
    let world = match f.world() {
        Ok(w) => w,
        Err(e) => return refused(&e, "a world", Outcome::RefusedBuilding),
    };
    let mut cfg = RunConfig::paper(7);
    cfg.agents = agents;
    cfg.in_world_file(&f, world);
    cfg.behavior = BehaviorSpec::Graph(graph.clone());
    cfg.battery = battery;
    cfg.max_steps = ticks;
    cfg.threads = 1;
    let run = match engine::run(&cfg) {
        Ok(run) => run,
        Err(e) => return refused(&e, "a run", Outcome::RefusedRunning),
    };
    let _ = record::world_json(&run);
    let _ = record::cleaning_json(&run);
    record::write_actors(&run, std::io::sink()).map_err(|e| format!("actors.csv: {e}"))?;
    record::write_trace(&run, std::io::sink()).map_err(|e| format!("trace.csv: {e}"))?;
    serde_json::to_string(&run.summary).map_err(|e| format!("summary.json: {e}"))?;
    Ok(Outcome::Ran)
}

/// `iterations` mutated world files from `seed`, each run for `ticks` time units; `progress(i)` after each.
pub fn run(iterations: u64, seed: u64, ticks: u64, mut progress: impl FnMut(u64)) -> Report {
    let graph = cleansweep_lang::compile(HOUSEHOLD)
        .graph
        .expect("the bundled household behavior compiles");
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut report = Report::default();
    let hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(|_| {}));
    for i in 0..iterations {
        let mut input = pick(&mut rng, CORPUS).to_string();
        for _ in 0..rng.random_range(1..=3) {
            let other = *pick(&mut rng, CORPUS);
            input = mutate(&mut rng, &input, other);
        }
        let agents = rng.random_range(1..=3);
        let battery = rng.random_bool(0.5).then(|| rng.random_range(1.0..400.0));
        report.inputs += 1;
        let t0 = std::time::Instant::now();
        let outcome = catch_unwind(AssertUnwindSafe(|| {
            exercise(&input, &graph, agents, battery, ticks)
        }));
        report.slowest = report.slowest.max(t0.elapsed());
        match outcome {
            Ok(Ok(Outcome::RefusedReading)) => report.refused_reading += 1,
            Ok(Ok(Outcome::RefusedBuilding)) => report.refused_building += 1,
            Ok(Ok(Outcome::RefusedRunning)) => report.refused_running += 1,
            Ok(Ok(Outcome::Ran)) => report.ran += 1,
            Ok(Err(why)) => report.failures.push((why, input)),
            Err(p) => {
                let msg = cleansweep_lang::fuzz::panic_message(p.as_ref());
                report.failures.push((
                    format!("panicked ({agents} robots, battery {battery:?}): {msg}"),
                    input,
                ));
            }
        }
        progress(i + 1);
    }
    std::panic::set_hook(hook);
    report
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_found_with_their_signs_and_exponents() {
        let src = "width = 36\nx = -1.5e3\nname = \"a2\"\npoints = [[0, 5]]\n";
        let got: Vec<&str> = numbers(src).into_iter().map(|(a, b)| &src[a..b]).collect();
        assert_eq!(got, ["36", "-1.5e3", "0", "5"]);
    }

    #[test]
    fn the_same_seed_makes_the_same_inputs() {
        let make = |seed| {
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            (0..20)
                .map(|_| mutate(&mut rng, CORPUS[1], CORPUS[0]))
                .collect::<Vec<_>>()
        };
        assert_eq!(make(3), make(3));
        assert_ne!(make(3), make(4));
    }
}
