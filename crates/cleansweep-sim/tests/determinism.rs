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

/// `trace.csv`, `actors.csv` and `summary.json` of a run of the bundled `flat_busy` (three people, a
/// dog, eight pieces of clutter) with a bundled behavior, hashed together: the people's and pets' motion
/// is plain arithmetic in a fixed order, so these bytes are the same on every machine.
fn household_digest(behavior: &str, seed: u64, steps: u64) -> String {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../../python/cleansweep");
    let src = std::fs::read_to_string(format!("{root}/worlds/flat_busy.toml")).unwrap();
    let f = cleansweep_world::file::parse(&src).expect("flat_busy reads");
    let mut cfg = RunConfig::paper(seed);
    cfg.world = cleansweep_sim::WorldSpec::Given {
        world: Box::new(f.world().expect("flat_busy builds")),
    };
    cfg.starts = Some(f.starts.iter().map(|s| s.at).collect());
    let sweep = std::fs::read_to_string(format!("{root}/behaviors/{behavior}.sweep")).unwrap();
    let graph = cleansweep_lang::compile(&sweep).graph.expect("it compiles");
    cfg.behavior = cleansweep_sim::BehaviorSpec::Graph(graph);
    cfg.max_steps = steps;
    let r = run(&cfg).unwrap();
    let mut buf = Vec::new();
    record::write_trace(&r, &mut buf).unwrap();
    record::write_actors(&r, &mut buf).unwrap();
    buf.extend(serde_json::to_vec(&r.summary).unwrap());
    let d = Sha256::digest(&buf);
    d.iter().map(|b| format!("{b:02x}")).collect()
}

/// The household's golden digests: `household` (modes, the dock) and the paper's `vacuum` among the
/// people and pets of `flat_busy`, seed 0, 1,500 time units. A change to the actors' motion that is
/// meant to change it updates them here and says so in the commit (and so does a change to `household`
/// itself: it last changed when it learnt to take turns at a shared dock, `wait_for_dock`: a lone robot's
/// trace and actors are as before, and its summary counts the new state's time, 0).
#[test]
fn golden_digests_of_a_lived_in_flat() {
    let got = [
        household_digest("household", 0, 1500),
        household_digest("vacuum", 0, 1500),
    ];
    assert_eq!(
        got,
        [
            "49a506718317a7a0e61423991b54d6d67fc087ba541088e1d7b394e526ac0897",
            "8793850570b36be66339a150dc4997b184ba2d1f6369194b9272975f2df8083c"
        ],
        "the household's runs changed"
    );
}
