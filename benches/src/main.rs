//! `cargo run --release -p cleansweep-bench -- [--seeds N] [--agents A] [--set name=value ...] [--phases]`
//!
//! Runs the paper's task on seeds 0..N (one thread), then prints the engine's throughput in
//! agent-steps per second, the median wall time of one whole run (world generation included),
//! the peak resident memory of the process, and the medians of the run figures.
//! `--repeat R` runs the seeds R times and reports the best pass (the machine's other load only ever
//! slows a pass down); `--trace` records the per-tick trace as `cleansweep run` does.

mod cli;
use cli::say;

use cleansweep_behavior::TaskParams;
use cleansweep_sim::{BehaviorSpec, PhaseTimes, Run, RunConfig, Sim};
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

/// The engine's throughput on the paper's task: agent-steps per second, the median wall time of one whole
/// run (world generation included), the peak memory, and the medians of the run figures.
#[derive(clap::Parser)]
#[command(name = "throughput")]
struct Args {
    /// Run seeds 0..N (one thread).
    #[arg(long, default_value_t = 30, value_parser = cli::at_least_one::<u64>)]
    seeds: u64,
    /// Agents per run.
    #[arg(long, default_value_t = 1, value_parser = cli::at_least_one::<usize>)]
    agents: usize,
    /// Record the per-tick trace as `cleansweep run` does.
    #[arg(long)]
    trace: bool,
    /// Run the seeds R times and report the best pass (other load only ever slows a pass down).
    #[arg(long, default_value_t = 1, value_parser = cli::at_least_one::<usize>)]
    repeat: usize,
    /// Set a task parameter, `name=value` (repeatable).
    #[arg(long = "set", value_name = "NAME=VALUE")]
    set: Vec<String>,
    /// Also time each phase of the time units in the first pass (`Sim::tick_timed`) and print their shares
    /// (a clock reading after each phase is in that pass's time).
    #[arg(long)]
    phases: bool,
}

/// One run as `cleansweep_sim::run` makes it, timed: the whole run and its stepping apart (the time units
/// after the world is generated, the team placed and the cleanable mask found).
/// (`times`: each phase's time added to it.)
fn timed(cfg: &RunConfig, times: Option<&mut PhaseTimes>) -> (Run, f64) {
    let mut sim = Sim::new(cfg).expect("the paper config is valid");
    let stepping = cli::step_to_the_end(&mut sim, times);
    (sim.finish(), stepping)
}

fn main() {
    let args = <Args as clap::Parser>::parse();
    let (seeds, agents, trace, repeat) = (args.seeds, args.agents, args.trace, args.repeat);
    let mut params = TaskParams::paper();
    for kv in &args.set {
        let set = kv
            .split_once('=')
            .ok_or_else(|| format!("--set {kv}: give name=value"))
            .and_then(|(k, v)| {
                let v = v
                    .parse()
                    .map_err(|_| format!("--set {kv}: {v} is not a number"))?;
                params.set(k, v).map_err(|e| format!("--set {kv}: {e}"))
            });
        if let Err(e) = set {
            eprintln!("error: {e}");
            std::process::exit(2);
        }
    }
    let mut times = Vec::new();
    let mut ttc = Vec::new();
    let mut vac = Vec::new();
    let mut p99 = Vec::new();
    let mut ratio = Vec::new();
    let mut agent_steps = 0u64;
    let mut incomplete = 0;
    let mut stepping = 0.0;
    let mut phases = args.phases.then(PhaseTimes::default);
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
        let (r, steps_secs) = timed(&cfg, phases.as_mut());
        times.push(t0.elapsed().as_secs_f64());
        stepping += steps_secs;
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
            say!(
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
        let mut pass_stepping = 0.0;
        for seed in 0..seeds {
            let mut cfg = RunConfig::paper(seed);
            cfg.agents = agents;
            cfg.record_trace = trace;
            cfg.behavior = BehaviorSpec::Task(params.clone());
            let (r, steps_secs) = timed(&cfg, None);
            std::hint::black_box(r);
            pass_stepping += steps_secs;
        }
        wall = wall.min(t0.elapsed().as_secs_f64());
        stepping = f64::min(stepping, pass_stepping);
    }
    say!(
        "runs                 {seeds} (agents {agents}, trace {})",
        if trace { "on" } else { "off" }
    );
    say!(
        "agent-steps/s        {:.0}  (best of {repeat} passes, world generation included)",
        agent_steps as f64 / wall
    );
    say!(
        "stepping only        {:.0}  agent-steps/s (best of {repeat} passes, the time units alone)",
        agent_steps as f64 / stepping
    );
    say!(
        "mean run time        {:.2} ms  (best pass)",
        wall / seeds as f64 * 1e3
    );
    say!("median run time      {:.2} ms", median(&mut times) * 1e3);
    say!(
        "peak memory (VmHWM)  {} KiB",
        peak_rss_kib().map_or("?".into(), |k| k.to_string())
    );
    say!(
        "median time_to_clean {:.0}  (incomplete {incomplete})",
        median(&mut ttc)
    );
    say!("median vacuum share  {:.3}", median(&mut vac));
    say!("median ratio to LB   {:.3}", median(&mut ratio));
    say!("median 99% / LB      {:.3}", median(&mut p99));
    if let Some(phases) = &phases {
        say!("the first pass, phase by phase:");
        cli::say_phases(phases);
    }
}
