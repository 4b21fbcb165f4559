//! The environments over the engine: a neutral policy is the behavior, vector steps do not depend on
//! threads, and an ended episode is reset on the next step.

use cleansweep_env::{ActionKind, Env, EnvSpec, VecEnv};
use cleansweep_sim::RunConfig;
use std::sync::Arc;

fn spec(kind: ActionKind, max_steps: u64) -> EnvSpec {
    let mut cfg = RunConfig::paper(0);
    cfg.record_trace = false;
    EnvSpec {
        cfg,
        kind,
        patch: 11,
        time_cost: 0.1,
        max_steps,
        messages: false,
    }
}

#[test]
fn neutral_gains_are_the_behavior_step_for_step() {
    let s = spec(ActionKind::Gains, 500);
    let info = Arc::new(s.check().unwrap());
    let mut env = Env::new(Arc::new(s), info.clone(), 3).unwrap();
    let ones = vec![1.0f32; info.action_width];
    let mut cfg = RunConfig::paper(3);
    cfg.max_steps = 500;
    let run = cleansweep_sim::run(&cfg).unwrap();
    for t in 1..=500usize {
        env.command(0, &ones);
        env.step();
        let p = env.sim().observe().positions[0];
        let row = &run.trace[t];
        assert_eq!((p.x, p.y), (row.x, row.y), "time {t}");
    }
}

/// One vector step's outputs: observations, rewards, terminated, truncated.
type Outputs = (Vec<f32>, Vec<f32>, Vec<bool>, Vec<bool>);

fn roll(threads: usize) -> Vec<Outputs> {
    let mut v = VecEnv::new(spec(ActionKind::Select, 30), 5, threads).unwrap();
    let d = v.info().layout.len();
    let mut obs = vec![0.0; 5 * d];
    v.reset(&[7, 8, 9, 10, 11], &mut obs).unwrap();
    (0..80)
        .map(|k| {
            let act: Vec<f32> = (0..5).map(|i| ((k + i) % 3) as f32).collect();
            let (mut r, mut te, mut tr) = (vec![0.0; 5], vec![false; 5], vec![false; 5]);
            v.step(&act, &mut obs, &mut r, &mut te, &mut tr).unwrap();
            (obs.clone(), r, te, tr)
        })
        .collect()
}

#[test]
fn vector_steps_are_the_same_on_any_number_of_threads_and_reset_the_step_after_an_end() {
    let one = roll(1);
    assert_eq!(one, roll(2));
    assert_eq!(one, roll(8));
    // truncated at step 30, reset on step 31: no reward, no flags
    assert!(one[29].3.iter().all(|&t| t));
    assert!(one[30].1.iter().all(|&r| r == 0.0));
    assert!(!one[30].2.iter().any(|&t| t) && !one[30].3.iter().any(|&t| t));
    // and the new episodes run on (rewards again, minus the time cost at least)
    assert!(one[31].1.iter().all(|&r| r >= -0.1 - 1e-6));
}

#[test]
fn bad_specs_say_what_is_wrong() {
    let mut s = spec(ActionKind::Select, 10);
    s.patch = 4;
    assert!(s.check().unwrap_err().to_string().contains("odd number"));
    let mut s = spec(ActionKind::Select, 10);
    s.messages = true;
    s.cfg.agents = 2;
    assert!(s
        .check()
        .unwrap_err()
        .to_string()
        .contains("does not broadcast"));
    assert!(VecEnv::new(spec(ActionKind::Velocity, 10), 0, 1)
        .err()
        .unwrap()
        .to_string()
        .contains("num_envs"));
}
