//! The steppable simulation: `Sim::tick` is `run` one time unit at a time, recorders stream what the run
//! keeps in memory, and any `Controller` drives agents like an assemblage does.

use cleansweep_behavior::{Action, Controller, Sensors};
use cleansweep_sim::{record, run, CsvTrace, Phase, PhaseTimes, RunConfig, Sim};
use cleansweep_world::Vec2;
use sha2::{Digest, Sha256};

const GOLDEN_SEED0: &str = "bedae1ac1747f8a6b98929ce15b29bb0bf44d0ee547297b75922e67f0ceef3cc";

fn hex(bytes: &[u8]) -> String {
    Sha256::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

#[test]
fn stepping_by_hand_is_the_whole_run() {
    let cfg = RunConfig::paper(5);
    let whole = run(&cfg).unwrap();
    let mut sim = Sim::new(&cfg).unwrap();
    let mut last = (0, 0.0);
    while sim.tick() {
        let o = sim.observe();
        assert_eq!(o.t, last.0 + 1, "one time unit per tick");
        assert!(o.coverage() >= last.1, "coverage never falls");
        assert_eq!(o.positions.len(), 1);
        last = (o.t, o.coverage());
    }
    assert!(!sim.tick(), "a finished run does not advance");
    let stepped = sim.finish();
    assert_eq!(stepped.summary, whole.summary);
    assert_eq!(stepped.trace, whole.trace);
    assert_eq!(stepped.clean_counts, whole.clean_counts);
}

/// A large team's minds are made in the order of the robots' places (for the caches); the same minds made
/// in index order and handed over run the same trajectories, robot for robot.
#[test]
fn a_team_made_in_place_order_is_the_team_made_in_index_order() {
    let mut cfg = RunConfig::paper(4);
    cfg.agents = 60;
    cfg.max_steps = 300;
    let in_place_order = run(&cfg).unwrap();
    let minds = Sim::behavior_controllers(&cfg).unwrap();
    let boxed = minds
        .into_iter()
        .map(|c| Box::new(c) as Box<dyn Controller>)
        .collect();
    let mut sim = Sim::with_controllers(&cfg, boxed).unwrap();
    while sim.tick() {}
    let in_index_order = sim.finish();
    assert_eq!(in_place_order.trace.len(), 60 * 301);
    assert_eq!(in_index_order.trace, in_place_order.trace);
    assert_eq!(in_index_order.summary, in_place_order.summary);
}

/// Timing the phases changes nothing in the run (the golden trace of seed 0, the same summary), counts
/// every time unit, and shares the time units' time out over the nine phases.
#[test]
fn timing_the_phases_is_the_same_run_phase_by_phase() {
    let cfg = RunConfig::paper(0);
    let whole = run(&cfg).unwrap();
    let mut sim = Sim::new(&cfg).unwrap();
    let mut times = PhaseTimes::default();
    while sim.tick_timed(Some(&mut times)) {}
    assert!(
        !sim.tick_timed(Some(&mut times)),
        "a finished run does not advance"
    );
    let timed = sim.finish();
    let mut bytes = Vec::new();
    record::write_trace(&timed, &mut bytes).unwrap();
    assert_eq!(hex(&bytes), GOLDEN_SEED0);
    assert_eq!(timed.summary, whole.summary);
    assert_eq!(times.ticks(), whole.summary.steps);
    let total: f64 = Phase::ALL.iter().map(|&p| times.secs(p)).sum();
    assert_eq!(total, times.total());
    assert!(Phase::ALL.iter().all(|&p| times.secs(p) >= 0.0));
    assert!(times.total() > 0.0);
    let names: Vec<&str> = Phase::ALL.iter().map(|p| p.name()).collect();
    assert_eq!(names[3], "sense and decide");
    assert_eq!(names.len(), 9, "phases 0 to 8 of ARCHITECTURE.md");
}

#[test]
fn the_streamed_trace_is_the_golden_trace_and_the_run_keeps_none() {
    let mut cfg = RunConfig::paper(0);
    cfg.record_trace = false;
    let mut bytes = Vec::new();
    let mut csv = CsvTrace::new(&mut bytes);
    // the recorder writes into `bytes` as the run goes; the run itself holds no trace
    let mut sim = Sim::new(&cfg).unwrap();
    sim.add_recorder(Box::new(&mut csv));
    while sim.tick() {}
    let run = sim.finish();
    csv.finish().unwrap();
    assert!(run.trace.is_empty());
    assert_eq!(hex(&bytes), GOLDEN_SEED0);
    // the same bytes as writing the in-memory trace afterwards
    let kept = cleansweep_sim::run(&RunConfig::paper(0)).unwrap();
    let mut written = Vec::new();
    record::write_trace(&kept, &mut written).unwrap();
    assert_eq!(bytes, written);
}

/// A scripted controller: drive east with the vacuum on, turn north at the wall.
struct EastThenNorth;

impl Controller for EastThenNorth {
    fn state_names(&self) -> Vec<String> {
        vec!["east".into()]
    }
    fn state(&self) -> usize {
        0
    }
    fn decide(&mut self, s: &Sensors) -> Action {
        let v = if s.position.x < s.world.width() - 1.0 {
            Vec2::new(1.0, 0.0)
        } else {
            Vec2::new(0.0, 1.0)
        };
        Action {
            v,
            vacuum: true,
            present: true,
            ..Action::NONE
        }
    }
}

#[test]
fn any_controller_drives_an_agent_and_is_recorded() {
    let mut cfg = RunConfig::paper(1);
    cfg.max_steps = 300;
    let mut sim = Sim::with_controllers(&cfg, vec![Box::new(EastThenNorth)]).unwrap();
    while sim.tick() {}
    let r = sim.finish();
    assert_eq!(r.state_names, ["east"]);
    assert_eq!(r.trace.len(), 301);
    assert!(r.trace.iter().skip(1).all(|row| row.vacuum));
    assert!(r.summary.path_length > 10.0 && r.summary.coverage > 0.0);
    // vacuum_fraction is the share of time with the vacuum on, whatever the states are called
    assert_eq!(r.summary.vacuum_fraction, 1.0);
    assert!(
        Sim::with_controllers(&cfg, vec![]).is_err(),
        "one controller per agent"
    );
}

#[test]
fn in_a_walled_world_robots_stay_out_of_walls_polygons_and_rooms_they_do_not_fit_into() {
    use cleansweep_sim::WorldSpec;
    use cleansweep_world::shape::{Polygon, Wall};
    use cleansweep_world::World;
    let world = World::with_solids(
        30.0,
        10.0,
        vec![],
        vec![
            Wall {
                points: vec![[10.0, 0.0], [10.0, 4.0]],
                thickness: 0.3,
            },
            Wall {
                points: vec![[10.0, 5.9], [10.0, 10.0]],
                thickness: 0.3,
            },
            Wall {
                points: vec![[20.0, 0.0], [20.0, 5.0]],
                thickness: 0.3,
            },
            Wall {
                points: vec![[20.0, 6.2], [20.0, 10.0]],
                thickness: 0.3,
            },
        ],
        vec![Polygon::from_box(2.0, 2.0, 5.0, 4.0)],
    )
    .unwrap();
    let mut cfg = RunConfig::paper(4);
    cfg.world = WorldSpec::Given {
        world: Box::new(world.clone()),
    };
    cfg.starts = Some(vec![Vec2::new(1.0, 1.0)]);
    cfg.max_steps = 4000;
    let r = run(&cfg).unwrap();
    assert!(r.summary.coverage > 0.3, "coverage {}", r.summary.coverage);
    for row in &r.trace {
        let p = Vec2::new(row.x, row.y);
        assert!(world.robot_fits(p, 1e-9), "t = {}: overlap at {p:?}", row.t);
        assert!(
            p.x < 20.0,
            "t = {}: in the room behind the narrow door at {p:?}",
            row.t
        );
    }
    let json = record::world_json(&r);
    assert!(
        json.contains("\"walls\"")
            && json.contains("\"polygons\"")
            && json.contains("\"thickness\": 0.3")
    );
}

/// cleaning.json, written straight into its text, is what serde_json writes for the same document: a run
/// that cleans part of the paper's room (cells cleaned, never cleaned and not cleanable).
#[test]
fn cleaning_json_is_the_document_serde_json_writes() {
    let mut cfg = RunConfig::paper(3);
    cfg.max_steps = 1500;
    let r = run(&cfg).unwrap();
    let c = &r.cleanable;
    let times: Vec<serde_json::Value> = (0..c.ny)
        .flat_map(|j| (0..c.nx).map(move |i| (i, j)))
        .map(|(i, j)| {
            if !c.is_cleanable(i, j) {
                serde_json::Value::from(-1)
            } else {
                match r.cleaned_at[j * c.nx + i] {
                    u32::MAX => serde_json::Value::Null,
                    t => serde_json::Value::from(t),
                }
            }
        })
        .collect();
    let kinds = |v: &serde_json::Value| (v.is_null(), v.as_i64() == Some(-1));
    assert!(
        times.iter().any(|v| kinds(v) == (true, false)),
        "a cell never cleaned"
    );
    assert!(
        times.iter().any(|v| kinds(v) == (false, true)),
        "a cell not cleanable"
    );
    assert!(
        times.iter().any(|v| v.as_i64().is_some_and(|t| t > 0)),
        "a cell cleaned"
    );
    let want =
        serde_json::json!({ "clean_counts": r.clean_counts, "clean_time": times }).to_string();
    assert_eq!(record::cleaning_json(&r), want);
}
