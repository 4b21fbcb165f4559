//! Teams: no overlap, a shared map, the medium's range, delay and loss, and what each communication
//! level does to behavior.

use cleansweep_sim::{run, BehaviorSpec, RunConfig};
use cleansweep_world::Vec2;
use std::path::Path;

fn behavior(file: &str) -> BehaviorSpec {
    let src = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../behaviors")
            .join(file),
    )
    .unwrap();
    BehaviorSpec::Graph(
        cleansweep_lang::compile(&src)
            .graph
            .expect("the shipped behaviors compile"),
    )
}

fn inline(src: &str) -> BehaviorSpec {
    let c = cleansweep_lang::compile(src);
    assert!(c.diagnostics.is_empty(), "{:?}", c.diagnostics);
    BehaviorSpec::Graph(c.graph.unwrap())
}

#[test]
fn agents_never_overlap() {
    for (agents, seeds) in [(3usize, 0..12u64), (8, 0..6)] {
        for seed in seeds {
            let mut cfg = RunConfig::paper(seed);
            cfg.agents = agents;
            cfg.max_steps = 2500;
            let r = run(&cfg).unwrap();
            let n = agents;
            for frame in r.trace.chunks(n) {
                for a in 0..n {
                    let p = Vec2::new(frame[a].x, frame[a].y);
                    assert!(
                        r.world.robot_fits(p, 1e-9),
                        "seed {seed}: agent {a} overlaps the room at t {}",
                        frame[a].t
                    );
                    for b in a + 1..n {
                        let d = (p - Vec2::new(frame[b].x, frame[b].y)).norm();
                        assert!(
                            d >= 2.0 * r.world.robot_radius() - 1e-9,
                            "seed {seed}, {n} agents: {a} and {b} overlap at t {} ({d})",
                            frame[a].t
                        );
                    }
                }
            }
        }
    }
}

/// A crowd: 300 robots in the paper's room jam round the last dirt, wedged against circles and each other
/// for hundreds of time units, asked for two threads (so crowded a room runs on one, to the same bytes).
/// Not one position overlaps a circle, a wall or another robot, not even by a hair (a rest a hair off one
/// surface used to leave a wedged robot a hair inside another).
#[test]
fn a_jammed_crowd_never_overlaps_even_by_a_hair() {
    let mut cfg = RunConfig::paper(1);
    cfg.agents = 300;
    cfg.max_steps = 600;
    cfg.threads = 2;
    let r = run(&cfg).unwrap();
    let n = cfg.agents;
    let two_r = 2.0 * r.world.robot_radius();
    let mut collisions = 0;
    for frame in r.trace.chunks(n) {
        for a in 0..n {
            let p = Vec2::new(frame[a].x, frame[a].y);
            assert!(
                r.world.robot_fits(p, 0.0),
                "agent {a} overlaps the room at t {}: {p:?}",
                frame[a].t
            );
            for b in a + 1..n {
                let d = (p - Vec2::new(frame[b].x, frame[b].y)).norm();
                collisions += usize::from(d < two_r + 1e-6);
                assert!(
                    d >= two_r,
                    "{a} and {b} overlap at t {} by {:e}",
                    frame[a].t,
                    two_r - d
                );
            }
        }
    }
    assert!(collisions > 10_000, "a crowd in contact: {collisions}");
}

#[test]
fn the_map_is_shared() {
    // an agent never chooses dirt that a teammate (or it) has already cleaned
    for seed in 0..4 {
        let mut cfg = RunConfig::paper(seed);
        cfg.agents = 3;
        cfg.record_goals = true;
        cfg.behavior = behavior("vacuum.sweep");
        let r = run(&cfg).unwrap();
        assert!(r.goals.len() > 100);
        for &(t, agent, cell) in &r.goals {
            assert!(
                r.cleaned_at[cell as usize] >= t,
                "seed {seed}: agent {agent} chose cell {cell} at t {t}, cleaned at {}",
                r.cleaned_at[cell as usize]
            );
        }
        // and the work is really split: every agent cleans a good share
        for a in &r.summary.per_agent {
            assert!(
                a.cells_cleaned as f64 > 0.15 * r.summary.cleanable_cells as f64,
                "seed {seed}: {a:?}"
            );
        }
    }
}

/// Agent 0 broadcasts; agent 1 switches from `quiet` to `heard` once it hears a teammate.
const LISTENER: &str = "
talk = [@sum broadcast_state(), vacuum_dirt()]
ear = [null_motor(hear_team(memory: 1000))]
main = [@fsa talk, ear] {
  state quiet = talk start
  state heard = talk
  quiet -> heard when ear
}
";

fn first_heard(
    comm: &[(&str, f64)],
    starts: [(f64, f64); 2],
    seed: u64,
) -> (Option<u32>, cleansweep_sim::engine::MessageStats) {
    let mut cfg = RunConfig::paper(seed);
    cfg.agents = 2;
    cfg.max_steps = 40;
    cfg.behavior = inline(LISTENER);
    for (k, v) in comm {
        cfg.comm.set(k, *v).unwrap();
    }
    cfg.starts = Some(starts.iter().map(|&(x, y)| Vec2::new(x, y)).collect());
    let r = run(&cfg).unwrap();
    let heard = r.state_names.iter().position(|s| s == "heard").unwrap() as u16;
    let t = r
        .trace
        .iter()
        .find(|row| row.agent == 1 && row.state == heard)
        .map(|row| row.t);
    (t, r.summary.messages.unwrap())
}

fn free_pair(seed: u64) -> [(f64, f64); 2] {
    // two free spots of the seed's room, near the bottom-left and top-right corners
    let w = cleansweep_world::generate::paper_room(seed);
    let mut spots = Vec::new();
    for (x0, y0) in [(1.0, 1.0), (62.0, 62.0)] {
        let sign = if x0 > 32.0 { -1.0 } else { 1.0 };
        let p = (0..3600)
            .map(|k| {
                Vec2::new(
                    x0 + (k % 60) as f64 * 0.1 * sign,
                    y0 + (k / 60) as f64 * 0.1 * sign,
                )
            })
            .find(|p| w.robot_fits(*p, 0.0))
            .unwrap();
        spots.push((p.x, p.y));
    }
    [spots[0], spots[1]]
}

#[test]
fn messages_obey_delay_range_and_loss() {
    let starts = free_pair(3);
    // sent in time unit 1, heard from time unit 1 + delay
    for delay in [1.0, 4.0, 9.0] {
        let (t, _) = first_heard(&[("delay", delay)], starts, 3);
        assert_eq!(t, Some(1 + delay as u32), "delay {delay}");
    }
    // 85 units apart: a range of 20 hears nothing, a range of 200 hears at once
    let (t, stats) = first_heard(&[("range", 20.0)], starts, 3);
    assert_eq!(t, None);
    assert!(stats.out_of_range > 0 && stats.delivered == 0);
    let (t, _) = first_heard(&[("range", 200.0)], starts, 3);
    assert_eq!(t, Some(2));
    // loss 1: nothing arrives; loss 0.5: about half, and the same half for the same seed
    let (t, stats) = first_heard(&[("loss", 1.0)], starts, 3);
    assert!(t.is_none() && stats.delivered == 0 && stats.lost > 0);
    let (_, a) = first_heard(&[("loss", 0.5)], starts, 3);
    let (_, b) = first_heard(&[("loss", 0.5)], starts, 3);
    assert_eq!(a, b);
    let frac = a.lost as f64 / (a.lost + a.delivered) as f64;
    assert!((0.3..0.7).contains(&frac), "lost {frac}");
}

#[test]
fn bad_media_and_lonely_talkers_are_refused() {
    let mut c = cleansweep_sim::CommSpec::default();
    assert!(c
        .set("rnage", 1.0)
        .unwrap_err()
        .to_string()
        .contains("did you mean `range`"));
    assert!(
        c.set("loss", 1.5).is_err()
            && c.set("delay", 0.0).is_err()
            && c.set("range", -1.0).is_err()
    );
    let mut cfg = RunConfig::paper(0);
    cfg.behavior = behavior("team_goal.sweep");
    assert!(run(&cfg).unwrap_err().to_string().contains("runs alone"));
}

/// Time units in which two agents pursue targets within `radius` of each other.
fn shared_pursuit(r: &cleansweep_sim::Run, agents: usize, radius: f64) -> usize {
    let nx = r.world.width() as usize;
    let centre = |c: u32| {
        Vec2::new(
            (c as usize % nx) as f64 + 0.5,
            (c as usize / nx) as f64 + 0.5,
        )
    };
    let mut current: Vec<Option<u32>> = vec![None; agents];
    let mut k = 0;
    let mut count = 0;
    for t in 1..=r.summary.steps as u32 {
        while k < r.goals.len() && r.goals[k].0 == t {
            current[r.goals[k].1 as usize] = Some(r.goals[k].2);
            k += 1;
        }
        let live: Vec<Vec2> = current
            .iter()
            .flatten()
            .filter(|&&c| r.cleaned_at[c as usize] >= t)
            .map(|&c| centre(c))
            .collect();
        if (0..live.len())
            .any(|i| (i + 1..live.len()).any(|j| (live[i] - live[j]).norm() <= radius))
        {
            count += 1;
        }
    }
    count
}

#[test]
fn each_level_changes_behavior_as_its_file_says() {
    let mut none_total = 0;
    let mut goal_total = 0;
    for seed in 0..4 {
        let go = |file: &str| {
            let mut cfg = RunConfig::paper(seed);
            cfg.agents = 3;
            cfg.record_goals = true;
            cfg.behavior = behavior(file);
            run(&cfg).unwrap()
        };
        let none = go("vacuum.sweep");
        let goal = go("team_goal.sweep");
        let state = go("team_state.sweep");
        assert!(none.summary.messages.is_none());
        let m = goal.summary.messages.unwrap();
        // every message reaches both teammates, but for the last cycle's, still in flight when the room was clean
        assert!(
            m.sent > 1000 && m.delivered <= 2 * m.sent && m.delivered + 2 * 3 >= 2 * m.sent,
            "{m:?}"
        );
        assert!(state.summary.messages.unwrap().sent > 1000);
        assert_ne!(none.summary, state.summary);
        none_total += shared_pursuit(&none, 3, 3.0);
        goal_total += shared_pursuit(&goal, 3, 3.0);
    }
    // goal claims keep teammates off each other's dirt
    assert!(
        goal_total * 3 < none_total,
        "goal {goal_total} vs none {none_total}"
    );
}

#[test]
fn teams_are_deterministic() {
    let go = || {
        let mut cfg = RunConfig::paper(9);
        cfg.agents = 4;
        cfg.behavior = behavior("team_goal.sweep");
        cfg.comm.set("loss", 0.3).unwrap();
        cfg.comm.set("range", 25.0).unwrap();
        run(&cfg).unwrap()
    };
    let (a, b) = (go(), go());
    assert_eq!(a.summary, b.summary);
    assert!(a.trace == b.trace);
}

#[test]
fn heterogeneous_teams() {
    let mut cfg = RunConfig::paper(2);
    cfg.agents = 2;
    cfg.max_steps = 3000;
    cfg.team = vec![behavior("vacuum.sweep"), behavior("random_wander.sweep")];
    let r = run(&cfg).unwrap();
    assert_eq!(r.state_names, vec!["forage", "acquire", "vacuum", "main"]);
    let wander = &r.summary.per_agent[1].time_by_state;
    assert_eq!(wander["main"].as_u64(), Some(r.summary.steps));
    cfg.team.pop();
    assert!(run(&cfg)
        .unwrap_err()
        .to_string()
        .contains("1 behaviors for 2 agents"));
}
