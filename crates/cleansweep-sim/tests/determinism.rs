//! The same seed gives the same run, bit for bit; a committed digest guards it across machines.

use cleansweep_sim::{record, run, RunConfig};
use sha2::{Digest, Sha256};

fn trace_digest(seed: u64) -> (String, u64) {
    let r = run(&RunConfig::paper(seed)).unwrap();
    let mut buf = Vec::new();
    record::write_trace(&r, &mut buf).unwrap();
    let d = Sha256::digest(&buf);
    (
        d.iter().map(|b| format!("{b:02x}")).collect(),
        r.summary.steps,
    )
}

/// The digest of `trace.csv` for the paper's run, seed 0. If a change to the engine or the paper preset
/// changes it on purpose, update it here and in tests/test_determinism.py, and say so in the commit.
pub const GOLDEN_SEED0: &str = "bedae1ac1747f8a6b98929ce15b29bb0bf44d0ee547297b75922e67f0ceef3cc";

#[test]
fn same_seed_same_trace() {
    let (a, _) = trace_digest(3);
    let (b, _) = trace_digest(3);
    assert_eq!(a, b);
    let (c, _) = trace_digest(4);
    assert_ne!(a, c);
}

#[test]
fn golden_digest_of_seed_0() {
    let (d, steps) = trace_digest(0);
    assert_eq!(
        d, GOLDEN_SEED0,
        "trace.csv of seed 0 changed ({steps} steps)"
    );
}

#[test]
fn batch_results_do_not_depend_on_threads() {
    let configs: Vec<RunConfig> = (10..16).map(RunConfig::paper).collect();
    let one = cleansweep_sim::batch::run_many(&configs, 1);
    let two = cleansweep_sim::batch::run_many(&configs, 2);
    let three = cleansweep_sim::batch::run_many(&configs, 3);
    for ((a, b), c) in one.iter().zip(&two).zip(&three) {
        assert_eq!(a.as_ref().unwrap(), b.as_ref().unwrap());
        assert_eq!(a.as_ref().unwrap(), c.as_ref().unwrap());
    }
}
