//! `cargo run --release -p cleansweep-bench --bin scale -- [--size S] [--agents N] [--steps T]
//! [--threads K] [--seed X] [--trace none|csv|parquet] [--phases]`
//!
//! The engine at scale: N robots running the paper's task in an S x S room generated at the paper's
//! density (15% of the area in circles of radius 1 to 2.5, gaps of at least 1.2), for T time units on K
//! threads (0: every core), the trace streamed to a file in the system's temporary folder (`csv`,
//! `parquet`) or not kept (`none`, the default). Prints the time to build the run (generating the room, placing the team, the
//! cleanable mask), the stepping throughput in agent-steps per second, and the process's peak resident
//! memory, with the memory of the run beyond its world per agent. It also counts the heap itself (every
//! allocation goes through a counter): the bytes live after the build and at most while stepping, which
//! do not move with the kernel's accounting of resident pages or the allocator's free lists, so the
//! difference between two team sizes is the memory per robot to the byte.

mod cli;
use cli::say;

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

/// The system's allocator, counting the bytes live and the most live since [`Counted::mark`].
struct Counted;

static LIVE: AtomicUsize = AtomicUsize::new(0);
static MOST: AtomicUsize = AtomicUsize::new(0);

impl Counted {
    /// Start a new peak from what is live now; returns it.
    fn mark() -> usize {
        let now = LIVE.load(Ordering::Relaxed);
        MOST.store(now, Ordering::Relaxed);
        now
    }

    fn most() -> usize {
        MOST.load(Ordering::Relaxed)
    }

    fn grew(by: usize) {
        let now = LIVE.fetch_add(by, Ordering::Relaxed) + by;
        MOST.fetch_max(now, Ordering::Relaxed);
    }
}

// SAFETY: every call goes to the system allocator unchanged; the counters only add and take away sizes.
unsafe impl GlobalAlloc for Counted {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let p = System.alloc(layout);
        if !p.is_null() {
            Counted::grew(layout.size());
        }
        p
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        let p = System.alloc_zeroed(layout);
        if !p.is_null() {
            Counted::grew(layout.size());
        }
        p
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        System.dealloc(ptr, layout);
        LIVE.fetch_sub(layout.size(), Ordering::Relaxed);
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        let p = System.realloc(ptr, layout, new_size);
        if !p.is_null() {
            if new_size >= layout.size() {
                Counted::grew(new_size - layout.size());
            } else {
                LIVE.fetch_sub(layout.size() - new_size, Ordering::Relaxed);
            }
        }
        p
    }
}

#[global_allocator]
static ALLOCATOR: Counted = Counted;

use cleansweep_sim::{CsvTrace, ParquetTrace, RunConfig, Sim, WorldSpec};
use cleansweep_world::generate::RoomSpec;
use cleansweep_world::World;
use std::time::Instant;

fn status_kib(key: &str) -> u64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with(key))?
                .split_whitespace()
                .nth(1)?
                .parse()
                .ok()
        })
        .unwrap_or(0)
}

/// The engine at scale: N robots running the paper's task in an S x S room at the paper's density, for T
/// time units on K threads; prints the build time, agent-steps per second and the peak memory.
#[derive(clap::Parser)]
#[command(name = "scale")]
struct Args {
    /// The room's side (units).
    #[arg(long, default_value_t = 1024.0)]
    size: f64,
    /// Robots.
    #[arg(long, default_value_t = 1000, value_parser = cli::at_least_one::<usize>)]
    agents: usize,
    /// Time units.
    #[arg(long, default_value_t = 5000, value_parser = cli::at_least_one::<u64>)]
    steps: u64,
    /// Threads (0: every core).
    #[arg(long, default_value_t = 0)]
    threads: usize,
    /// The run's seed.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// The trace: streamed to a temporary file and timed, or not kept.
    #[arg(long, default_value = "none", value_parser = ["none", "csv", "parquet"])]
    trace: String,
    /// Also time each phase of the time units (`Sim::tick_timed`) and print their shares.
    #[arg(long)]
    phases: bool,
}

fn main() {
    let Args {
        size,
        agents,
        steps,
        threads,
        seed,
        trace,
        phases,
    } = <Args as clap::Parser>::parse();
    let spec = RoomSpec {
        width: size,
        height: size,
        ..RoomSpec::paper()
    };
    let mut cfg = RunConfig::paper(seed);
    cfg.world = WorldSpec::Generated {
        base: Box::new(World::new(size, size, Vec::new()).unwrap_or_else(|e| {
            eprintln!("error: --size {size}: {e}");
            std::process::exit(2)
        })),
        spec,
        starts: Vec::new(),
    };
    cfg.agents = agents;
    cfg.max_steps = steps;
    cfg.threads = threads;
    cfg.record_trace = false;
    let before = status_kib("VmRSS:");
    let t0 = Instant::now();
    let file =
        std::env::temp_dir().join(format!("cleansweep-scale-{}.{trace}", std::process::id()));
    let open =
        || std::io::BufWriter::new(std::fs::File::create(&file).expect("a writable temp folder"));
    let mut csv = (trace == "csv").then(|| CsvTrace::new(open()));
    let mut pq = (trace == "parquet").then(|| ParquetTrace::new(open()).expect("a Parquet writer"));
    let mut sim = Sim::new(&cfg).unwrap_or_else(|e| {
        eprintln!("error: {e}");
        std::process::exit(2)
    });
    if let Some(c) = csv.as_mut() {
        sim.add_recorder(Box::new(c));
    }
    if let Some(p) = pq.as_mut() {
        sim.add_recorder(Box::new(p));
    }
    let build = t0.elapsed().as_secs_f64();
    let built = status_kib("VmRSS:");
    let heap_built = Counted::mark();
    let mut times = phases.then(cleansweep_sim::PhaseTimes::default);
    let stepping = cli::step_to_the_end(&mut sim, times.as_mut());
    let peak = status_kib("VmHWM:");
    let heap_most = Counted::most();
    let run = sim.finish();
    let written = match (csv, pq) {
        (Some(c), _) => Some(c.finish().map(|_| ())),
        (_, Some(p)) => Some(p.finish().map(|_| ())),
        _ => None,
    };
    let size_mb = written.map(|r| {
        r.expect("the trace written");
        let mb = std::fs::metadata(&file).map_or(0, |m| m.len()) as f64 / 1e6;
        let _ = std::fs::remove_file(&file);
        mb
    });
    say!(
        "room {size} x {size}, {agents} agents, {} time units, threads {threads}, trace {trace}{}",
        run.summary.steps,
        size_mb.map_or(String::new(), |mb| format!(" ({mb:.1} MB)"))
    );
    say!("build                {build:.2} s");
    say!("stepping             {stepping:.2} s");
    say!(
        "agent-steps/s        {:.0}",
        (run.summary.steps * agents as u64) as f64 / stepping
    );
    say!("coverage             {:.4}", run.summary.coverage);
    say!(
        "peak memory          {:.1} MiB ({peak} KiB)",
        peak as f64 / 1024.0
    );
    say!(
        "memory after build   {:.1} MiB ({built} KiB; before: {:.1} MiB)",
        built as f64 / 1024.0,
        before as f64 / 1024.0
    );
    say!(
        "growth while stepping per agent  {:.0} bytes",
        (peak.saturating_sub(built) * 1024) as f64 / agents as f64
    );
    say!("heap after build     {heap_built} bytes");
    say!("heap peak stepping   {heap_most} bytes");
    if let Some(times) = &times {
        cli::say_phases(times);
    }
}
