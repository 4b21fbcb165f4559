//! Invariants over many seeds: no overlap, speed never above the maximum, coverage never decreasing,
//! metrics consistent with the trace.

use cleansweep_sim::{run, RunConfig};

#[test]
fn invariants_hold_over_many_seeds() {
    for seed in 100..130 {
        let mut cfg = RunConfig::paper(seed);
        cfg.max_steps = 4000; // the first half of a run: every state, most contacts
        let r = run(&cfg).unwrap();
        let w = &r.world;
        let s = &r.summary;
        let mut prev: Option<(f64, f64)> = None;
        let mut path = 0.0;
        let mut by_state = vec![0u64; r.state_names.len()];
        for row in &r.trace {
            let p = cleansweep_world::Vec2::new(row.x, row.y);
            assert!(
                w.robot_fits(p, 1e-9),
                "seed {seed} t {}: overlap at {p:?}",
                row.t
            );
            if let Some((x, y)) = prev {
                let d = ((row.x - x).powi(2) + (row.y - y).powi(2)).sqrt();
                assert!(
                    d <= w.max_speed() + 1e-12,
                    "seed {seed} t {}: step {d}",
                    row.t
                );
                path += d;
                by_state[row.state as usize] += 1;
            } else {
                assert!(!row.vacuum, "no vacuum at t = 0");
            }
            prev = Some((row.x, row.y));
        }
        assert!(
            r.clean_counts.windows(2).all(|w| w[0] <= w[1]),
            "seed {seed}: coverage decreased"
        );
        assert_eq!(r.trace.len() as u64, s.steps + 1);
        assert_eq!(r.clean_counts.len() as u64, s.steps + 1);
        assert!(
            (path - s.path_length).abs() < 1e-6 * path.max(1.0),
            "seed {seed}: path {path} vs {}",
            s.path_length
        );
        let total: u64 = s.time_by_state.values().map(|v| v.as_u64().unwrap()).sum();
        assert_eq!(total, s.steps);
        for (k, name) in r.state_names.iter().enumerate() {
            assert_eq!(
                s.time_by_state[name].as_u64().unwrap(),
                by_state[k],
                "seed {seed}: {name}"
            );
        }
        assert!(
            (s.coverage - *r.clean_counts.last().unwrap() as f64 / s.cleanable_cells as f64).abs()
                < 1e-15
        );
        assert!(
            s.cleanable_cells > 3000 && s.cleanable_cells < 3600,
            "seed {seed}: {} cleanable",
            s.cleanable_cells
        );
    }
}

#[test]
fn complete_runs_report_consistent_milestones() {
    for seed in 0..5 {
        let r = run(&RunConfig::paper(seed)).unwrap();
        let s = &r.summary;
        assert!(s.completed, "seed {seed} did not finish");
        assert_eq!(s.time_to_clean, Some(s.steps));
        assert_eq!(s.milestones.p100, s.time_to_clean);
        let m = [
            s.milestones.p90.unwrap(),
            s.milestones.p95.unwrap(),
            s.milestones.p99.unwrap(),
            s.milestones.p100.unwrap(),
        ];
        assert!(m.windows(2).all(|w| w[0] <= w[1]));
        assert_eq!(*r.clean_counts.last().unwrap() as usize, s.cleanable_cells);
        let lb = s.cleanable_cells as f64;
        assert!((s.lower_bound - lb).abs() < 1e-12);
        assert!((s.ratio_to_lower_bound.unwrap() - s.steps as f64 / lb).abs() < 1e-12);
    }
}

#[test]
fn bad_configs_are_refused() {
    let mut cfg = RunConfig::paper(0);
    cfg.agents = 0;
    assert_eq!(
        run(&cfg).unwrap_err().to_string(),
        "--agents must be at least 1, got 0"
    );
    let mut cfg = RunConfig::paper(0);
    cfg.max_steps = 0;
    assert!(run(&cfg).unwrap_err().to_string().contains("--max-steps"));
    let mut cfg = RunConfig::paper(0);
    cfg.agents = 5000;
    assert!(run(&cfg).unwrap_err().to_string().contains("do not fit"));
}

#[test]
fn max_steps_stops_an_unfinished_run() {
    let mut cfg = RunConfig::paper(1);
    cfg.max_steps = 500;
    let r = run(&cfg).unwrap();
    assert!(!r.summary.completed);
    assert_eq!(r.summary.time_to_clean, None);
    assert_eq!(r.summary.ratio_to_lower_bound, None);
    assert_eq!(r.summary.steps, 500);
}
