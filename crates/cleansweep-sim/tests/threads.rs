//! A run's bytes do not depend on its threads: a team shared out over threads (and looked up through
//! buckets) gives the same trace on 1, 2 and 8 threads. The digests below were first the digests of the
//! single-threaded scan of the whole team that came before the buckets, and were renewed when a cut move
//! that would end a hair inside a surface came to stay where it started (2026-12-18; a build that scans the
//! whole team gave the new digests too). Their teams were shared out over the threads until 2026-12-22,
//! when crowded rooms and teams below 150 robots came to run on one thread (faster there, `sim::shared_out`);
//! they still pin the buckets' lookups, and the team of 200 in a big room is the one shared out.

use cleansweep_sim::{record, run, BehaviorSpec, RunConfig, WorldSpec};
use cleansweep_world::generate::RoomSpec;
use sha2::{Digest, Sha256};

/// 64 agents in the paper's room, seed 5, 400 time units: the paper's task, and a team that talks
/// (`team_goal`) on a medium of range 12 that loses a fifth of its messages.
const PAPER_64: &str = "0238ea8f22ee9253ef84ed78f7577c5480db627e481e98073f2f31fdabe87ed6";
const TALKING_64: &str = "d2f0c45ee84c228e4c61a8b7dcae210f06261a75044d597d58b1b69a0fa3d9bd";
/// 120 agents in a 256 x 256 room at the paper's density, seed 7, 1,500 time units: the room ends almost clean,
/// so detect-dirt's search walks wide rings over sparse dirt (the buckets, the ring borders and the
/// super-blocks all at work), on the digest of the code before any of them.
const ROOM_256: &str = "afb85a73c710a4e33f3424cb6f58cb4654f1dfdc7e020b7cdf16e0055acf9eb6";

/// A generated room of `side` x `side` at the paper's density.
fn room(side: f64) -> WorldSpec {
    WorldSpec::Generated {
        base: Box::new(cleansweep_world::World::new(side, side, Vec::new()).unwrap()),
        spec: RoomSpec {
            width: side,
            height: side,
            ..RoomSpec::paper()
        },
        starts: Vec::new(),
    }
}

/// The trace's digest and the summary of `cfg` on `threads` threads.
fn digest_of(mut cfg: RunConfig, threads: usize) -> (String, String) {
    cfg.threads = threads;
    let r = run(&cfg).unwrap();
    let mut buf = Vec::new();
    record::write_trace(&r, &mut buf).unwrap();
    let d = Sha256::digest(&buf);
    (
        d.iter().map(|b| format!("{b:02x}")).collect(),
        r.summary.to_json(),
    )
}

/// The paper's task, or a team that talks (`team_goal`) on a medium of range 12 that loses a fifth of its
/// messages.
fn task(mut cfg: RunConfig, talk: bool) -> RunConfig {
    if talk {
        let src = include_str!("../../../python/cleansweep/behaviors/team_goal.sweep");
        cfg.behavior = BehaviorSpec::Graph(cleansweep_lang::compile(src).graph.unwrap());
        cfg.comm.range = 12.0;
        cfg.comm.loss = 0.2;
    }
    cfg
}

/// 200 robots in a 512 x 512 room, for 300 time units: a team shared out over the threads (sensing and
/// deciding, the moves in waves, the cells to clean), whose trace and summary are the same on 1, 2 and 8.
#[test]
fn a_team_shared_out_over_threads_gives_the_same_trace_on_any_number() {
    assert!(cleansweep_sim::sim::shared_out(200, 512.0 * 512.0));
    for talk in [false, true] {
        let mut cfg = task(RunConfig::paper(11), talk);
        cfg.world = room(512.0);
        cfg.agents = 200;
        cfg.max_steps = 300;
        let (one, summary) = digest_of(cfg.clone(), 1);
        for threads in [2, 8] {
            let (d, s) = digest_of(cfg.clone(), threads);
            assert_eq!(d, one, "talk {talk}: {threads} threads");
            assert_eq!(s, summary, "talk {talk}: summary on {threads} threads");
        }
    }
}

fn digest(talk: bool, threads: usize) -> (String, String) {
    let mut cfg = task(RunConfig::paper(5), talk);
    cfg.agents = 64;
    cfg.max_steps = 400;
    digest_of(cfg, threads)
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
        cfg.world = room(256.0);
        cfg.agents = 120;
        cfg.max_steps = 1500;
        assert_eq!(digest_of(cfg, threads).0, ROOM_256, "{threads} threads");
    }
}

/// A crowd shared out over the threads: 1,000 robots in a 64 x 64 room, for 150 time units, jostle all the
/// time, so the moves run in many waves, each robot meeting teammates that earlier waves have moved. The
/// trace and summary are those of moving one robot after another on one thread.
#[test]
fn a_crowd_on_two_threads_moves_as_on_one() {
    assert!(cleansweep_sim::sim::shared_out(1000, 64.0 * 64.0));
    let mut cfg = RunConfig::paper(3);
    cfg.world = room(64.0);
    cfg.agents = 1000;
    cfg.max_steps = 150;
    let (one, summary) = digest_of(cfg.clone(), 1);
    let (two, s) = digest_of(cfg, 2);
    assert_eq!(two, one, "the trace on 2 threads");
    assert_eq!(s, summary, "the summary on 2 threads");
}
