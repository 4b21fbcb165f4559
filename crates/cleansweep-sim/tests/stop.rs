//! A run can be asked to stop (Python's Ctrl-C): asking changes nothing, and a no stops it at the question.

use cleansweep_sim::batch::run_many_until;
use cleansweep_sim::engine::{run_until, ASK_EVERY};
use cleansweep_sim::{run, BehaviorSpec, RunConfig};
use std::sync::atomic::AtomicBool;

/// A robot that never vacuums, so that its run lasts its `max_steps`.
fn wanderer(max_steps: u64) -> RunConfig {
    let c = cleansweep_lang::compile("A = [@sum 1*noise(persistence: 10)]\n");
    let mut cfg = RunConfig::paper(3);
    cfg.behavior = BehaviorSpec::Graph(c.graph.expect("the wanderer compiles"));
    cfg.max_steps = max_steps;
    cfg
}

#[test]
fn asking_changes_nothing_and_a_no_stops_the_run() {
    let cfg = wanderer(3 * ASK_EVERY + 10);
    let plain = run(&cfg).unwrap();
    let mut asked = 0;
    let again = run_until(&cfg, &mut || {
        asked += 1;
        true
    })
    .unwrap()
    .expect("never told to stop");
    assert_eq!(again.summary.to_json(), plain.summary.to_json());
    assert_eq!(again.trace, plain.trace);
    assert_eq!(asked, 3);
    let mut told = 0;
    let stopped = run_until(&cfg, &mut || {
        told += 1;
        told < 2
    })
    .unwrap();
    assert!(stopped.is_none() && told == 2);
    // a batch told to stop before it starts runs nothing and says so
    let stop = AtomicBool::new(true);
    assert!(run_many_until(&[cfg.clone(), cfg], 2, &stop).is_none());
}
