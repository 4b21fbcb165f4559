//! Every behavior file under behaviors/ compiles and runs; the paper's file is the built-in task.

use cleansweep_sim::{record, run, BehaviorSpec, RunConfig};
use std::path::Path;

fn files() -> Vec<(String, String)> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../behaviors");
    let mut v: Vec<(String, String)> = std::fs::read_dir(dir)
        .unwrap()
        .flatten()
        .filter(|e| e.path().extension().is_some_and(|x| x == "sweep"))
        .map(|e| {
            (
                e.file_name().to_string_lossy().into_owned(),
                std::fs::read_to_string(e.path()).unwrap(),
            )
        })
        .collect();
    v.sort();
    v
}

#[test]
fn every_behavior_file_runs_and_cleans() {
    let fs = files();
    assert!(fs.len() >= 4, "{fs:?}");
    for (name, src) in fs {
        let c = cleansweep_lang::compile(&src);
        assert!(
            c.diagnostics.is_empty(),
            "{name}: {}",
            cleansweep_lang::render_all(&c.diagnostics, &name, &src)
        );
        let mut cfg = RunConfig::paper(5);
        let g = c.graph.unwrap();
        // files that talk to teammates run as a team of three
        if cleansweep_sim::config::uses_messages(&g).is_some() {
            cfg.agents = 3;
        }
        cfg.behavior = BehaviorSpec::Graph(g);
        cfg.max_steps = 3000;
        let r = run(&cfg).unwrap();
        // the edge-cleaning baseline cleans along the walls only: the room's rim, about 8% of it
        let least = if name.starts_with("wall_follow") {
            0.05
        } else {
            0.3
        };
        assert!(
            r.summary.coverage > least,
            "{name}: coverage {}",
            r.summary.coverage
        );
    }
}

#[test]
fn the_paper_file_is_the_builtin_task() {
    let src = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../behaviors/vacuum.sweep"),
    )
    .unwrap();
    let graph = cleansweep_lang::compile(&src).graph.unwrap();
    for seed in [0, 1, 2] {
        let builtin = run(&RunConfig::paper(seed)).unwrap();
        let mut cfg = RunConfig::paper(seed);
        cfg.behavior = BehaviorSpec::Graph(graph.clone());
        let file = run(&cfg).unwrap();
        assert_eq!(builtin.summary, file.summary, "seed {seed}");
        let (mut a, mut b) = (Vec::new(), Vec::new());
        record::write_trace(&builtin, &mut a).unwrap();
        record::write_trace(&file, &mut b).unwrap();
        assert!(a == b, "seed {seed}: traces differ");
    }
}

#[test]
fn the_issue_example_with_placeholder_numbers_runs() {
    let src = include_str!("../../cleansweep-lang/tests/examples/issue3_example.sweep");
    let c = cleansweep_lang::compile(src);
    assert!(c.diagnostics.is_empty());
    let mut cfg = RunConfig::paper(1);
    cfg.behavior = BehaviorSpec::Graph(c.graph.unwrap());
    cfg.max_steps = 3000;
    let r = run(&cfg).unwrap();
    assert!(r.summary.coverage > 0.05, "coverage {}", r.summary.coverage);
    assert!(r.summary.time_by_state["vacuum"].as_u64().unwrap() > 0);
}

/// The household behavior in the paper's room: its search by path meets grid slivers beside the circles
/// (cells whose approach point the planner's grid cuts off), finds that dirt by straight distance, and so
/// never runs out of targets while dirt is left.
#[test]
fn the_planned_behavior_never_forages_while_dirt_is_left_in_the_paper_room() {
    let src = files()
        .into_iter()
        .find(|(n, _)| n == "vacuum_planned.sweep")
        .expect("vacuum_planned ships")
        .1;
    let graph = cleansweep_lang::compile(&src).graph.expect("it compiles");
    for seed in 0..3 {
        let mut cfg = RunConfig::paper(seed);
        cfg.behavior = BehaviorSpec::Graph(graph.clone());
        cfg.record_trace = false;
        let s = run(&cfg).unwrap().summary;
        assert!(s.completed, "seed {seed}");
        assert_eq!(
            s.time_by_state["forage"], 0,
            "seed {seed}: {:?}",
            s.time_by_state
        );
        assert!(
            s.ratio_to_lower_bound.unwrap() < 2.2,
            "seed {seed}: {:?}",
            s.ratio_to_lower_bound
        );
    }
}
