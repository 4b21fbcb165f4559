//! `cargo run --release -p cleansweep-bench --bin scale -- [--size S] [--agents N] [--steps T]
//! [--threads K] [--seed X] [--trace none|csv|parquet]`
//!
//! The engine at scale: N robots running the paper's task in an S x S room generated at the paper's
//! density (15% of the area in circles of radius 1 to 2.5, gaps of at least 1.2), for T time units on K
//! threads (0: every core), the trace streamed to a file in the system's temporary folder (`csv`,
//! `parquet`) or not kept (`none`, the default). Prints the time to build the run (generating the room, placing the team, the
//! cleanable mask), the stepping throughput in agent-steps per second, and the process's peak resident
//! memory, with the memory of the run beyond its world per agent.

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

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (mut size, mut agents, mut steps, mut threads, mut seed) =
        (1024.0, 1000usize, 5000u64, 0usize, 0u64);
    let mut trace = "none".to_string();
    let mut i = 0;
    while i + 1 < args.len() {
        let v = &args[i + 1];
        match args[i].as_str() {
            "--size" => size = v.parse().expect("--size S"),
            "--agents" => agents = v.parse().expect("--agents N"),
            "--steps" => steps = v.parse().expect("--steps T"),
            "--threads" => threads = v.parse().expect("--threads K"),
            "--seed" => seed = v.parse().expect("--seed X"),
            "--trace" => trace = v.clone(),
            other => panic!("unknown argument {other}"),
        }
        i += 2;
    }
    let spec = RoomSpec {
        width: size,
        height: size,
        ..RoomSpec::paper()
    };
    let mut cfg = RunConfig::paper(seed);
    cfg.world = WorldSpec::Generated {
        base: Box::new(World::new(size, size, Vec::new()).expect("a valid room")),
        spec,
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
    let mut sim = Sim::new(&cfg).expect("a valid run");
    if let Some(c) = csv.as_mut() {
        sim.add_recorder(Box::new(c));
    }
    if let Some(p) = pq.as_mut() {
        sim.add_recorder(Box::new(p));
    }
    assert!(
        matches!(trace.as_str(), "none" | "csv" | "parquet"),
        "--trace none|csv|parquet"
    );
    let build = t0.elapsed().as_secs_f64();
    let built = status_kib("VmRSS:");
    let t1 = Instant::now();
    let mut n = 0u64;
    while sim.tick() {
        n += 1;
    }
    let stepping = t1.elapsed().as_secs_f64();
    let peak = status_kib("VmHWM:");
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
    println!(
        "room {size} x {size}, {agents} agents, {} time units, threads {threads}, trace {trace}{}",
        run.summary.steps,
        size_mb.map_or(String::new(), |mb| format!(" ({mb:.1} MB)"))
    );
    println!("build                {build:.2} s");
    println!("stepping             {stepping:.2} s");
    println!(
        "agent-steps/s        {:.0}",
        (n * agents as u64) as f64 / stepping
    );
    println!("coverage             {:.4}", run.summary.coverage);
    println!("peak memory          {:.1} MB", peak as f64 / 1024.0);
    println!(
        "memory after build   {:.1} MB (before: {:.1} MB)",
        built as f64 / 1024.0,
        before as f64 / 1024.0
    );
    println!(
        "growth while stepping per agent  {:.0} bytes",
        (peak.saturating_sub(built) * 1024) as f64 / agents as f64
    );
}
