//! A run's memory follows what it does, not what it might: 10,000 agents for a few steps reserve no
//! trace for steps that never come. (Its own test binary, so that its process measures only itself.)

use cleansweep_sim::{run, RunConfig, WorldSpec};
use cleansweep_world::World;

/// The process's peak virtual size: what it reserved, touched or not.
fn peak_vm_kib() -> u64 {
    let s = std::fs::read_to_string("/proc/self/status").expect("Linux /proc");
    s.lines()
        .find(|l| l.starts_with("VmPeak:"))
        .and_then(|l| l.split_whitespace().nth(1))
        .and_then(|v| v.parse().ok())
        .expect("VmPeak in /proc/self/status")
}

#[test]
fn ten_thousand_agents_for_two_steps_stay_small() {
    let mut cfg = RunConfig::paper(1);
    cfg.world = WorldSpec::Given {
        world: Box::new(World::empty(400.0, 400.0).unwrap()),
    };
    cfg.agents = 10_000;
    cfg.max_steps = 2;
    let before = peak_vm_kib();
    let r = run(&cfg).unwrap();
    assert_eq!(
        r.trace.len(),
        3 * 10_000,
        "a trace row per agent per time unit, t = 0, 1, 2"
    );
    assert_eq!(r.summary.steps, 2);
    let grown_mib = (peak_vm_kib() - before) / 1024;
    // the old loop reserved 16,384 trace rows per agent up front: 10,000 x 16,384 x 40 bytes = 6.5 GB
    // of address space
    eprintln!("the run grew the process's peak virtual size by {grown_mib} MiB");
    assert!(grown_mib < 300, "the run reserved {grown_mib} MiB");
}
