//! A run's bytes do not depend on its threads: a team large enough to be shared out over threads and
//! looked up through buckets gives the same trace on 1, 2 and 8 threads, and the same trace as the
//! single-threaded scan of the whole team that came before the buckets (the digests below).

use cleansweep_sim::{record, run, BehaviorSpec, RunConfig, WorldSpec};
use cleansweep_world::generate::RoomSpec;
use sha2::{Digest, Sha256};

/// 64 agents in the paper's room, seed 5, 400 time units: the paper's task, and a team that talks
/// (`team_goal`) on a medium of range 12 that loses a fifth of its messages.
const PAPER_64: &str = "0964ecae20890f28e70c0d598bdfb9f437ee70aa8526dd7cd852be759c3942de";
const TALKING_64: &str = "83abd2c05635aa749ffd497a9c81c09f134a7e7ffe1ec65456086d0d900ef772";
/// 120 agents in a 256 x 256 room at the paper's density, seed 7, 1,500 time units: the room ends almost clean,
/// so detect-dirt's search walks wide rings over sparse dirt (the buckets, the ring borders and the
/// super-blocks all at work), on the digest of the code before any of them.
const ROOM_256: &str = "1c1dedf75017aa02855747fbd969b2a13751594c7dfe015ce1feb01c19b569b8";

fn digest(talk: bool, threads: usize) -> (String, String) {
    let mut cfg = RunConfig::paper(5);
    cfg.agents = 64;
    cfg.max_steps = 400;
    cfg.threads = threads;
    if talk {
        let src = include_str!("../../../python/cleansweep/behaviors/team_goal.sweep");
        cfg.behavior = BehaviorSpec::Graph(cleansweep_lang::compile(src).graph.unwrap());
        cfg.comm.range = 12.0;
        cfg.comm.loss = 0.2;
    }
    let r = run(&cfg).unwrap();
    let mut buf = Vec::new();
    record::write_trace(&r, &mut buf).unwrap();
    let d = Sha256::digest(&buf);
    (
        d.iter().map(|b| format!("{b:02x}")).collect(),
        r.summary.to_json(),
    )
}

#[test]
fn a_large_team_gives_the_same_trace_on_any_number_of_threads() {
    for (talk, golden) in [(false, PAPER_64), (true, TALKING_64)] {
        let (one, summary) = digest(talk, 1);
        assert_eq!(one, golden, "talk {talk}: the trace changed on one thread");
        for threads in [2, 8] {
            let (d, s) = digest(talk, threads);
            assert_eq!(d, golden, "talk {talk}: {threads} threads");
            assert_eq!(s, summary, "talk {talk}: summary on {threads} threads");
        }
    }
}

#[test]
fn a_big_room_gives_the_same_trace_as_before_on_any_number_of_threads() {
    for threads in [1, 2] {
        let mut cfg = RunConfig::paper(7);
        let spec = RoomSpec {
            width: 256.0,
            height: 256.0,
            ..RoomSpec::paper()
        };
        cfg.world = WorldSpec::Generated {
            base: Box::new(cleansweep_world::World::new(256.0, 256.0, Vec::new()).unwrap()),
            spec,
        };
        cfg.agents = 120;
        cfg.max_steps = 1500;
        cfg.threads = threads;
        let r = run(&cfg).unwrap();
        let mut buf = Vec::new();
        record::write_trace(&r, &mut buf).unwrap();
        let d: String = Sha256::digest(&buf)
            .iter()
            .map(|b| format!("{b:02x}"))
            .collect();
        assert_eq!(d, ROOM_256, "{threads} threads");
    }
}
