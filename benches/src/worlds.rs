//! `cargo run --release -p cleansweep-bench --bin worlds -- (--world FILE.toml | --boxes N)
//! [--behavior FILE.sweep] [--steps N] [--seeds S] [--without-cast] [--phases]`
//!
//! `--without-cast`: the world file without its people, pets and clutter (the same run without them).
//!
//! `--cast-cost ROUNDS`: what the cast costs, measured so that the machine's drifting speed touches both
//! sides alike: every seed is run with the cast and then without it, seed after seed, `ROUNDS` times
//! over; prints both sides' agent-steps per second and their ratio, overall and the median of the rounds.
//!
//! `--boxes N`: instead of a file, N square boxes (sides 1 to 2 units) on a jittered lattice at the paper's
//! density (about 15% of the area), every gap wider than the robot: a world of many solid polygons.
//!
//! A world file's costs, apart: reading it, building the run (generating `[generate]`'s circles, placing
//! the agent, the cleanable mask: what `Sim::new` does), and stepping (agent-steps per second, trace off).
//! Without `--behavior` the run uses the paper's task.

mod cli;
use cli::say;

use cleansweep_behavior::{Assemblage, TaskParams};
use cleansweep_sim::{BehaviorSpec, RunConfig, Sim, WorldSpec};
use cleansweep_world::file::WorldFile;
use cleansweep_world::shape::Polygon;
use cleansweep_world::World;
use rand::{Rng, SeedableRng};
use std::time::Instant;

/// `n` boxes on a jittered square lattice of pitch 3.97, sides in [1, 2]: about 15% of the area.
fn box_world(n: usize) -> World {
    let side = (n as f64).sqrt().ceil() as usize;
    let pitch = 3.97;
    let size = (side as f64 * pitch + 3.0).ceil();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
    let mut polys = Vec::with_capacity(n);
    for k in 0..n {
        let (i, j) = ((k % side) as f64, (k / side) as f64);
        let s = 1.0 + rng.random::<f64>();
        let x = 1.5 + i * pitch + rng.random::<f64>() * (pitch - s - 1.2);
        let y = 1.5 + j * pitch + rng.random::<f64>() * (pitch - s - 1.2);
        polys.push(Polygon::from_box(x, y, x + s, y + s));
    }
    World::with_solids(size, size, Vec::new(), Vec::new(), polys).expect("a valid box world")
}

/// A world file's costs, apart: reading it, building the run, and stepping (agent-steps per second,
/// trace off); or, with `--cast-cost`, what its people, pets and clutter cost.
#[derive(clap::Parser)]
#[command(name = "worlds")]
#[command(group(clap::ArgGroup::new("source").required(true).args(["world", "boxes"])))]
struct Args {
    /// The world file.
    #[arg(long, value_name = "FILE.toml")]
    world: Option<String>,
    /// Instead of a file, N square boxes at the paper's density (a world of many solid polygons).
    #[arg(long, value_name = "N")]
    boxes: Option<usize>,
    /// The behavior (default: the paper's task).
    #[arg(long, value_name = "FILE.sweep")]
    behavior: Option<String>,
    /// The most time units of a run.
    #[arg(long, default_value_t = 100_000, value_parser = cli::at_least_one::<u64>)]
    steps: u64,
    /// Run seeds 0..S.
    #[arg(long, default_value_t = 3, value_parser = cli::at_least_one::<u64>)]
    seeds: u64,
    /// The world file without its people, pets and clutter.
    #[arg(long)]
    without_cast: bool,
    /// What the cast costs: every seed with the cast and then without, ROUNDS times over.
    #[arg(long, value_name = "ROUNDS", requires = "world", value_parser = cli::at_least_one::<u64>)]
    cast_cost: Option<u64>,
    /// Also time each phase of the time units (`Sim::tick_timed`) over every seed and print their shares.
    #[arg(long, conflicts_with = "cast_cost")]
    phases: bool,
}

/// A bad file or argument: said on stderr, exit status 2.
fn fail(message: impl std::fmt::Display) -> ! {
    eprintln!("error: {message}");
    std::process::exit(2)
}

fn main() {
    let args = <Args as clap::Parser>::parse();
    let (world, boxes, behavior, steps, seeds) = (
        args.world,
        args.boxes,
        args.behavior,
        args.steps,
        args.seeds,
    );
    let without_cast = args.without_cast;
    if let Some(rounds) = args.cast_cost {
        let path = world.expect("clap requires --world with --cast-cost");
        let graph = behavior.as_deref().map(compile);
        return cast_cost_of(&path, graph, steps, seeds, rounds as usize);
    }
    let t0 = Instant::now();
    let (path, room) = match (world, boxes) {
        (Some(path), None) => {
            let room = room_of(&path, without_cast);
            (path, room)
        }
        (None, Some(n)) => (
            format!("{n} boxes"),
            Room {
                file: None,
                world: box_world(n),
            },
        ),
        _ => fail("give one of --world FILE.toml and --boxes N"),
    };
    let read = t0.elapsed().as_secs_f64();
    let graph = behavior.as_deref().map(compile);
    let cast = if without_cast {
        " without its cast"
    } else {
        ""
    };
    say!("world                {path}{cast} (read in {:.3} s)", read);
    let (mut prepare, mut stepping, mut done) = (Vec::new(), 0.0, 0u64);
    let mut times = args.phases.then(cleansweep_sim::PhaseTimes::default);
    for seed in 0..seeds {
        let timed = timed_run(&config(&room, &graph, seed, steps), times.as_mut());
        prepare.push(timed.prepare);
        stepping += timed.stepping;
        let run = timed.run;
        done += run.summary.steps;
        say!(
            "seed {seed}: prepare {:.3} s, {} steps, coverage {:.4}, time_to_clean {:?}, collisions {}, states {:?}",
            prepare[prepare.len() - 1],
            run.summary.steps,
            run.summary.coverage,
            run.summary.time_to_clean,
            run.summary.collisions,
            run.summary.time_by_state
        );
    }
    prepare.sort_by(f64::total_cmp);
    say!(
        "prepare (generate + place + mask)  median {:.3} s",
        prepare[prepare.len() / 2]
    );
    say!("agent-steps/s        {:.0}", done as f64 / stepping);
    if let Some(times) = &times {
        cli::say_phases(times);
    }
}

fn compile(path: &str) -> Assemblage {
    let src = std::fs::read_to_string(path).unwrap_or_else(|e| fail(format!("{path}: {e}")));
    cleansweep_lang::compile(&src).graph.unwrap_or_else(|| {
        fail(format!(
            "{path} does not compile (`cleansweep check {path}` says why)"
        ))
    })
}

/// A world to run in, and the world file it was read from (its `[generate]` and `[[start]]`s), if any.
struct Room {
    file: Option<WorldFile>,
    world: World,
}

/// The world file at `path`, with or without its people, pets and clutter, and its `[[start]]`s.
fn room_of(path: &str, without_cast: bool) -> Room {
    let src = std::fs::read_to_string(path).unwrap_or_else(|e| fail(format!("{path}: {e}")));
    let mut file = cleansweep_world::file::parse(&src).unwrap_or_else(|errors| {
        let e = &errors[0];
        let before = &src[..e.span.start.min(src.len())];
        let line = before.matches('\n').count() + 1;
        let column = before.len() - before.rfind('\n').map_or(0, |k| k + 1) + 1;
        fail(format!(
            "{path}:{line}:{column}: {} [{}] (`cleansweep world check {path}` lists every error)",
            e.message, e.code
        ))
    });
    if without_cast {
        file.cast = Default::default();
    }
    let world = file
        .world()
        .unwrap_or_else(|e| fail(format!("{path}: {e}")));
    Room {
        file: Some(file),
        world,
    }
}

/// One run's configuration: trace off, the behavior graph or the paper's task, the robot at the world
/// file's first start when it gives one (as `cleansweep run` places it), else drawn from the seed.
fn config(room: &Room, graph: &Option<Assemblage>, seed: u64, steps: u64) -> RunConfig {
    let mut cfg = RunConfig::paper(seed);
    match &room.file {
        Some(file) => cfg.in_world_file(file, room.world.clone()),
        None => {
            cfg.world = WorldSpec::Given {
                world: Box::new(room.world.clone()),
            }
        }
    }
    cfg.max_steps = steps;
    cfg.record_trace = false;
    cfg.behavior = match graph {
        Some(g) => BehaviorSpec::Graph(g.clone()),
        None => BehaviorSpec::Task(TaskParams::paper()),
    };
    cfg
}

/// One run, with the time to build it (`Sim::new`) and to step it apart.
struct Timed {
    prepare: f64,
    stepping: f64,
    run: cleansweep_sim::Run,
}

/// (`times`: each phase's time added to it.)
fn timed_run(cfg: &RunConfig, times: Option<&mut cleansweep_sim::PhaseTimes>) -> Timed {
    let t1 = Instant::now();
    let mut sim = Sim::new(cfg).unwrap_or_else(|e| fail(e));
    let prepare = t1.elapsed().as_secs_f64();
    let stepping = cli::step_to_the_end(&mut sim, times);
    Timed {
        prepare,
        stepping,
        run: sim.finish(),
    }
}

fn cast_cost_of(path: &str, graph: Option<Assemblage>, steps: u64, seeds: u64, rounds: usize) {
    let (with, without) = (room_of(path, false), room_of(path, true));
    let mut total = [(0.0, 0u64); 2];
    let mut ratios = Vec::new();
    for _ in 0..rounds {
        let mut round = [(0.0, 0u64); 2];
        for seed in 0..seeds {
            for (side, spec) in [&with, &without].into_iter().enumerate() {
                let t = timed_run(&config(spec, &graph, seed, steps), None);
                let (secs, n) = (t.stepping, t.run.summary.steps);
                round[side].0 += secs;
                round[side].1 += n;
            }
        }
        let rate = |(secs, n): (f64, u64)| n as f64 / secs;
        ratios.push(rate(round[1]) / rate(round[0]));
        for side in 0..2 {
            total[side].0 += round[side].0;
            total[side].1 += round[side].1;
        }
    }
    ratios.sort_by(f64::total_cmp);
    let rate = |(secs, n): (f64, u64)| n as f64 / secs;
    say!(
        "world                {path}, seeds 0-{}, {rounds} rounds",
        seeds - 1
    );
    say!("agent-steps/s with cast     {:.0}", rate(total[0]));
    say!("agent-steps/s without cast  {:.0}", rate(total[1]));
    say!(
        "cost                 {:.3}",
        rate(total[1]) / rate(total[0])
    );
    say!(
        "cost per round       median {:.3} (range {:.3}-{:.3})",
        ratios[ratios.len() / 2],
        ratios[0],
        ratios[ratios.len() - 1]
    );
}
