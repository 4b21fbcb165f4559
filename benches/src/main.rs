//! `cargo run --release -p cleansweep-bench -- [--seeds N] [--agents A] [--set name=value ...]`
//!
//! Runs the paper's task on seeds 0..N (one thread), then prints the engine's throughput in
//! agent-steps per second, the median wall time of one whole run (world generation included),
//! the peak resident memory of the process, and the medians of the run figures.
//! `--repeat R` runs the seeds R times and reports the best pass (the machine's other load only ever
//! slows a pass down); `--trace` records the per-tick trace as `cleansweep run` does.

use cleansweep_behavior::TaskParams;
use cleansweep_sim::{run, BehaviorSpec, RunConfig};
use std::time::Instant;

fn peak_rss_kib() -> Option<u64> {
    let s = std::fs::read_to_string("/proc/self/status").ok()?;
    s.lines()
        .find(|l| l.starts_with("VmHWM:"))?
        .split_whitespace()
        .nth(1)?
        .parse()
        .ok()
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        (v[n / 2 - 1] + v[n / 2]) / 2.0
    }
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut seeds = 30u64;
    let mut agents = 1usize;
    let mut trace = false;
    let mut repeat = 1usize;
    let mut params = TaskParams::paper();
    let mut i = 0;
    while i < args.len() {
        match args[i].as_str() {
            "--seeds" => {
                seeds = args[i + 1].parse().expect("--seeds N");
                i += 1;
            }
            "--agents" => {
                agents = args[i + 1].parse().expect("--agents A");
                i += 1;
            }
            "--trace" => trace = true,
            "--repeat" => {
                repeat = args[i + 1].parse().expect("--repeat R");
                i += 1;
            }
            "--set" => {
                let (k, v) = args[i + 1].split_once('=').expect("--set name=value");
                params
                    .set(k, v.parse().expect("a number"))
                    .unwrap_or_else(|e| panic!("{e}"));
                i += 1;
            }
            other => panic!("unknown argument {other}"),
        }
        i += 1;
    }
    let mut times = Vec::new();
    let mut ttc = Vec::new();
    let mut vac = Vec::new();
    let mut p99 = Vec::new();
    let mut ratio = Vec::new();
    let mut agent_steps = 0u64;
    let mut incomplete = 0;
    let start = Instant::now();
    for seed in 0..seeds {
        let mut cfg = RunConfig::paper(seed);
        if let Ok(m) = std::env::var("MAXSTEPS") {
            cfg.max_steps = m.parse().unwrap();
        }
        cfg.agents = agents;
        cfg.record_trace = trace;
        cfg.behavior = BehaviorSpec::Task(params.clone());
        let t0 = Instant::now();
        let r = run(&cfg).expect("the paper config is valid");
        times.push(t0.elapsed().as_secs_f64());
        let s = &r.summary;
        agent_steps += s.steps * agents as u64;
        match s.time_to_clean {
            Some(t) => ttc.push(t as f64),
            None => {
                incomplete += 1;
                ttc.push(f64::INFINITY)
            }
        }
        vac.push(s.vacuum_fraction);
        if std::env::var("VERBOSE").is_ok() {
            println!(
                "seed {seed}: steps {} ttc {:?} p99 {:?} states {:?} collisions {} cleanable {}",
                s.steps,
                s.time_to_clean,
                s.milestones.p99,
                s.time_by_state,
                s.collisions,
                s.cleanable_cells
            );
        }
        p99.push(s.milestones.p99.map_or(f64::INFINITY, |t| t as f64) / s.lower_bound);
        ratio.push(s.ratio_to_lower_bound.unwrap_or(f64::INFINITY));
    }
    let mut wall = start.elapsed().as_secs_f64();
    // further passes over the same seeds: the best pass is the least disturbed by other load
    for _ in 1..repeat {
        let t0 = Instant::now();
        for seed in 0..seeds {
            let mut cfg = RunConfig::paper(seed);
            cfg.agents = agents;
            cfg.record_trace = trace;
            cfg.behavior = BehaviorSpec::Task(params.clone());
            std::hint::black_box(run(&cfg).expect("valid"));
        }
        wall = wall.min(t0.elapsed().as_secs_f64());
    }
    println!(
        "runs                 {seeds} (agents {agents}, trace {})",
        if trace { "on" } else { "off" }
    );
    println!(
        "agent-steps/s        {:.0}  (best of {repeat} passes, world generation included)",
        agent_steps as f64 / wall
    );
    println!(
        "mean run time        {:.2} ms  (best pass)",
        wall / seeds as f64 * 1e3
    );
    println!("median run time      {:.2} ms", median(&mut times) * 1e3);
    println!(
        "peak memory (VmHWM)  {} KiB",
        peak_rss_kib().map_or("?".into(), |k| k.to_string())
    );
    println!(
        "median time_to_clean {:.0}  (incomplete {incomplete})",
        median(&mut ttc)
    );
    println!("median vacuum share  {:.3}", median(&mut vac));
    println!("median ratio to LB   {:.3}", median(&mut ratio));
    println!("median 99% / LB      {:.3}", median(&mut p99));
}
