//! People, pets and clutter (WORLDS.md "Actors"): robots and actors never overlap, actors keep their
//! speeds, the safety figures are what the records say, clutter hides the floor under it and a run with
//! dirt under clutter is complete; the same seed gives the same household.

use cleansweep_sim::{BehaviorSpec, RunConfig, WorldSpec};
use cleansweep_world::file;
use cleansweep_world::Vec2;

const HOUSE: &str = r#"
format = 1
width = 24
height = 14
[[wall]]
points = [[12, 0], [12, 5]]
[[wall]]
points = [[12, 8], [12, 14]]
[[obstacle]]
box = [16, 9, 19, 11]
kind = "table"
fragile = true
[[region]]
name = "hall"
kind = "hallway"
box = [0, 0, 12, 14]
[[region]]
name = "dining"
kind = "dining_room"
box = [12, 0, 24, 14]
[[start]]
x = 2
y = 2
[[person]]
name = "ann"
route = [[3, 7], [10, 6.5], [14, 6.5], [21, 4], [14, 6.5], [10, 6.5]]
pause = [0, 10]
[[person]]
name = "bob"
route = [[8, 12], [8, 2]]
pause = [0, 5]
[[pet]]
name = "rex"
kind = "dog"
[[pet]]
name = "tom"
kind = "cat"
[[clutter]]
kind = "shoe"
count = 3
radius = 0.4
appear = [0, 300]
stay = [50, 200]
region = "hall"
[[clutter]]
kind = "toy"
count = 2
radius = 0.35
appear = [0, 100]
"#;

fn config(seed: u64, behavior: &str) -> RunConfig {
    let f = file::parse(HOUSE).expect("the test house reads");
    let mut cfg = RunConfig::paper(seed);
    cfg.world = WorldSpec::Given {
        world: Box::new(f.world().expect("the test house builds")),
    };
    cfg.starts = Some(f.starts.iter().map(|s| s.at).collect());
    let src = std::fs::read_to_string(format!(
        "{}/../../python/cleansweep/behaviors/{behavior}.sweep",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap();
    cfg.behavior = BehaviorSpec::Graph(cleansweep_lang::compile(&src).graph.expect("it compiles"));
    cfg.max_steps = 3000;
    cfg
}

#[test]
fn robots_and_actors_never_overlap_and_actors_keep_their_speeds() {
    for seed in 0..4 {
        let run = cleansweep_sim::run(&config(seed, "household")).unwrap();
        let h = &run.household;
        let n = h.actors.len();
        assert_eq!(n, 4);
        let steps = run.summary.steps as usize;
        assert_eq!(
            h.track.len(),
            (steps + 1) * n,
            "one place per actor per time unit from 0"
        );
        let rr = run.world.robot_radius();
        let mut contacts = 0;
        let mut least = f64::INFINITY;
        for t in 0..=steps {
            let robot = run.trace[t];
            let q = Vec2::new(robot.x, robot.y);
            for (k, a) in h.actors.iter().enumerate() {
                let p = h.track[t * n + k];
                let clear = (p - q).norm() - a.radius - rr;
                assert!(
                    clear >= -1e-9,
                    "seed {seed} t {t}: robot and {} overlap ({clear})",
                    a.name
                );
                assert!(
                    run.world.fits(p, a.radius, 1e-9),
                    "seed {seed} t {t}: {} in a solid",
                    a.name
                );
                if t > 0 {
                    let step = (p - h.track[(t - 1) * n + k]).norm();
                    assert!(step <= a.max_speed + 1e-9, "{} stepped {step}", a.name);
                    contacts += u64::from(clear <= 0.01);
                    least = least.min(clear);
                }
                for (j, b) in h.actors.iter().enumerate().take(k) {
                    let d = (p - h.track[t * n + j]).norm() - a.radius - b.radius;
                    assert!(d >= -1e-9, "{} and {} overlap", a.name, b.name);
                }
            }
            // no robot on present clutter
            for c in &h.clutter {
                let present = c.appear as usize <= t && c.remove.is_none_or(|r| t < r as usize);
                if present {
                    let d = (Vec2::new(c.x, c.y) - q).norm() - c.r - rr;
                    assert!(
                        d >= -1e-9,
                        "seed {seed} t {t}: the robot is on a {}",
                        c.kind
                    );
                }
            }
        }
        let s = run
            .summary
            .actors
            .as_ref()
            .expect("a world with people has actors figures");
        assert_eq!(s.contacts, contacts);
        assert_eq!(s.min_clearance, Some(least));
        // people really walk: each covers ground
        for k in 0..2 {
            let moved: f64 = (1..=steps)
                .map(|t| (h.track[t * n + k] - h.track[(t - 1) * n + k]).norm())
                .sum();
            assert!(moved > 20.0, "person {k} walked only {moved}");
        }
    }
}

#[test]
fn clutter_comes_and_goes_and_the_floor_under_it_waits() {
    let run = cleansweep_sim::run(&config(3, "vacuum_planned")).unwrap();
    let c = &run.household.clutter;
    assert!(!c.is_empty(), "clutter appeared");
    assert!(
        c.iter().any(|p| p.kind == "shoe" && p.remove.is_some()),
        "{c:?}"
    );
    for p in c.iter().filter(|p| p.kind == "shoe") {
        assert!(p.x < 12.0, "shoes stay in the hall: {p:?}");
    }
    // toys stay: what lies under them at the end is occluded, and the run is still complete
    let s = &run.summary;
    assert!(s.completed, "{s:?}");
    let under = s
        .occluded_at_end
        .expect("a world with clutter says what it hides");
    assert!(under > 0);
    assert!(s.coverage < 1.0);
    // every cell not clean at the end lies under a piece present at the end
    let nx = run.cleanable.nx;
    for (k, &t) in run.cleaned_at.iter().enumerate() {
        let (i, j) = (k % nx, k / nx);
        if run.cleanable.is_cleanable(i, j) && t == u32::MAX {
            let centre = Vec2::new(i as f64 + 0.5, j as f64 + 0.5);
            assert!(
                c.iter()
                    .any(|p| p.remove.is_none()
                        && (Vec2::new(p.x, p.y) - centre).norm() < p.r + 0.05),
                "cell ({i}, {j}) is dirty and under nothing"
            );
        }
    }
}

#[test]
fn the_same_seed_gives_the_same_household() {
    let a = cleansweep_sim::run(&config(7, "household")).unwrap();
    let b = cleansweep_sim::run(&config(7, "household")).unwrap();
    assert_eq!(a.household.track, b.household.track);
    assert_eq!(a.trace, b.trace);
    let c = cleansweep_sim::run(&config(8, "household")).unwrap();
    assert_ne!(a.household.track, c.household.track);
}

#[test]
fn a_world_without_a_cast_runs_as_before() {
    let run = cleansweep_sim::run(&RunConfig::paper(0)).unwrap();
    assert!(run.household.actors.is_empty() && run.summary.actors.is_none());
    assert!(run.summary.occluded_at_end.is_none());
}

#[test]
fn bad_casts_are_reported_where_they_are() {
    let codes = |src: &str| -> Vec<String> {
        file::parse(src)
            .err()
            .unwrap_or_default()
            .into_iter()
            .map(|e| format!("{} {}", e.code, e.message))
            .collect()
    };
    let base = "format = 1\nwidth = 20\nheight = 10\n[[wall]]\npoints = [[10, 0], [10, 10]]\n";
    let e = codes(&format!("{base}[[person]]\nroute = [[2, 2], [18, 2]]\n"));
    assert!(
        e.iter()
            .any(|m| m.starts_with("W005") && m.contains("crosses or brushes the wall")),
        "{e:?}"
    );
    let e = codes(&format!("{base}[[person]]\nname = \"x\"\n"));
    assert!(
        e.iter()
            .any(|m| m.starts_with("W004") && m.contains("needs `route`")),
        "{e:?}"
    );
    let e = codes(&format!("{base}[[pet]]\nkind = \"parrot\"\n"));
    assert!(
        e.iter()
            .any(|m| m.starts_with("W003") && m.contains("\"dog\" or \"cat\"")),
        "{e:?}"
    );
    let e = codes(&format!("{base}[[clutter]]\nregion = \"attic\"\n"));
    assert!(
        e.iter()
            .any(|m| m.starts_with("W005") && m.contains("no region is named `attic`")),
        "{e:?}"
    );
    let e = codes(&format!(
        "{base}[[clutter]]\nappear = [50, 10]\ncount = 0\n"
    ));
    assert!(
        e.iter()
            .any(|m| m.starts_with("W003") && m.contains("appear")),
        "{e:?}"
    );
    assert!(
        e.iter()
            .any(|m| m.starts_with("W003") && m.contains("count")),
        "{e:?}"
    );
    let e = codes(&format!("{base}[[person]]\nroute = [[10, 5]]\n"));
    assert!(e.iter().any(|m| m.contains("does not fit")), "{e:?}");
}

/// Two rooms joined by a door 1.64 units wide in a wall half a unit thick: the robot passes with 0.07 to
/// spare on each side, so the far room is cleanable, but the planner's plain grid (cells half a unit apart,
/// 0.05 from every solid) has no cell in the door. A vase stands in the hallway, far from any dining room.
const NARROW_DOOR: &str = r#"
format = 1
width = 24
height = 14
[[wall]]
points = [[12, 0], [12, 6]]
thickness = 0.5
[[wall]]
points = [[12, 7.64], [12, 14]]
thickness = 0.5
[[obstacle]]
circle = [6, 10, 0.3]
kind = "vase"
fragile = true
[[region]]
name = "hall"
kind = "hallway"
box = [0, 0, 12, 14]
[[region]]
name = "dining"
kind = "dining_room"
box = [12, 0, 24, 14]
[[start]]
x = 2
y = 2
"#;

fn narrow_door(seed: u64, behavior: &str) -> cleansweep_sim::run::Run {
    let f = file::parse(NARROW_DOOR).expect("the narrow door reads");
    let mut cfg = config(seed, behavior);
    cfg.world = WorldSpec::Given {
        world: Box::new(f.world().expect("the narrow door builds")),
    };
    cfg.starts = Some(f.starts.iter().map(|s| s.at).collect());
    cfg.max_steps = 20_000;
    cleansweep_sim::run(&cfg).unwrap()
}

#[test]
fn the_planning_behaviors_go_through_a_door_narrower_than_the_plain_grid_admits() {
    for behavior in [
        "vacuum_planned",
        "fast_everywhere",
        "careful_everywhere",
        "household",
    ] {
        let run = narrow_door(1, behavior);
        let s = &run.summary;
        assert!(s.completed, "{behavior}: coverage {}", s.coverage);
        let dining = &s.regions.as_ref().expect("a world with regions")["dining"];
        assert!(dining["cleanable_cells"].as_u64() > Some(100), "{dining}");
        assert_eq!(
            dining["clean_cells"], dining["cleanable_cells"],
            "{behavior}"
        );
    }
}

#[test]
fn household_passes_a_fragile_vase_outside_the_dining_room_gently() {
    let energy = |behavior: &str| -> f64 {
        (0..4)
            .map(|seed| narrow_door(seed, behavior).summary.impacts.fragile_energy)
            .sum()
    };
    let (fast, household) = (energy("fast_everywhere"), energy("household"));
    assert!(fast > 0.5, "the fast robot knocks the vase: {fast}");
    assert!(
        household < 0.25 * fast,
        "household {household} against fast {fast}"
    );
}

/// A generated house (two rooms, two people, two cats, clutter) in which, on seed 3, a cat settles in
/// the corner by the last dirt. `household` gave way to it and stood 1.28 units off for the rest of the
/// run: its wait backed off only from anyone nearer than 1 unit, and it went on only when no one was
/// within 1.5. It now backs off beyond 1.5, goes on, and finishes.
const CAT_IN_A_CORNER: &str = r#"
format = 1
name = "stress 13"
width = 30
height = 19
[[wall]]
points = [[16.667, 0], [16.667, 13.266]]
thickness = 0.3
[[wall]]
points = [[16.667, 15.824], [16.667, 19]]
thickness = 0.3
[[region]]
name = "room0"
kind = "bathroom"
box = [0.000, 0.000, 16.667, 19.000]
[[region]]
name = "room1"
kind = "dining_room"
box = [16.667, 0.000, 30.000, 19.000]
[[obstacle]]
circle = [26.077, 12.178, 0.391]
kind = "table"
[dock]
x = 5.001
y = 3.423
[[person]]
name = "p0"
radius = 0.689
speed = 2.580
route = [[11.929, 17.148], [8.140, 13.841]]
pause = [0, 54]
[[person]]
name = "p1"
radius = 0.635
speed = 1.821
route = [[10.631, 6.862], [11.722, 10.116]]
pause = [0, 22]
[[pet]]
name = "pet0"
kind = "cat"
radius = 0.411
speed = 1.524
[[pet]]
name = "pet1"
kind = "cat"
radius = 0.419
speed = 1.262
[[clutter]]
kind = "shoe"
count = 5
radius = 0.271
appear = [0, 399]
region = "room1"
[[clutter]]
kind = "toy"
count = 4
radius = 0.201
appear = [0, 869]
region = "room0"
[[clutter]]
kind = "toy"
count = 6
radius = 0.451
appear = [0, 1309]
stay = [425, 848]
"#;

#[test]
fn someone_who_stays_put_cannot_hold_household_giving_way() {
    let f = file::parse(CAT_IN_A_CORNER).expect("the house reads");
    let mut cfg = config(3, "household");
    cfg.world = WorldSpec::Given {
        world: Box::new(f.world().expect("the house builds")),
    };
    cfg.starts = None;
    cfg.max_steps = 20_000;
    let run = cleansweep_sim::run(&cfg).unwrap();
    let s = &run.summary;
    assert!(s.completed, "coverage {}", s.coverage);
    let actors = s.actors.as_ref().expect("a household's safety figures");
    assert!(actors.time_intimate < 1_000, "{actors:?}");
}
