//! The Mind's coordination rules, each pinned down with two simple schemas in a controlled room:
//! an FSA chains its transitions within one cycle and never revisits a state, `@priority` is lazy,
//! `@max` lets the first of equals through.
//!
//! The two percepts: detect-dirt (true: there is dirt in range) and over-dirt with no look-ahead (true:
//! the cell under the robot is dirty). The robot stands on a cell that is cleaned, the rest of the
//! room is dirty: detect-dirt holds and over-dirt does not.

use cleansweep_behavior::perceptual::known_map::KnownMap;
use cleansweep_behavior::{Assemblage, Builder, Condition, Mind, NodeId, Sensors};
use cleansweep_world::cleanable::Cleanable;
use cleansweep_world::{DirtGrid, Vec2, World};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

struct Room {
    world: World,
    dirt: DirtGrid,
    map: KnownMap,
}

const AT: Vec2 = Vec2 { x: 5.5, y: 5.5 };

fn room() -> Room {
    let world = World::empty(12.0, 12.0).unwrap();
    let mut dirt = DirtGrid::new(&Cleanable::compute(&world, &[AT]));
    dirt.clean_segment(AT, AT, 0.5);
    Room {
        world,
        dirt,
        map: KnownMap::default(),
    }
}

fn sensors(r: &Room) -> Sensors<'_> {
    Sensors {
        world: &r.world,
        dirt: &r.dirt,
        position: AT,
        heading_dir: Vec2::new(1.0, 0.0),
        others: cleansweep_world::team::Teammates::none(),
        me: 0,
        inbox: &[],
        t: 1,
        map: &r.map,
        battery: None,
        discs: &[],
    }
}

fn mind(g: &Assemblage) -> Mind {
    Mind::new(g, ChaCha8Rng::seed_from_u64(3))
}

/// `dirt_seen` (detect-dirt: true here) and `dirt_under` (over-dirt: false here) as trivial assemblages.
fn percepts(b: &mut Builder) -> (NodeId, NodeId) {
    let dd = b.schema("detect_dirt", &[], &[]).unwrap();
    let od = b.schema("over_dirt", &[], &[("ahead", 0.0)]).unwrap();
    let seen = b.schema("null_motor", &[dd], &[]).unwrap();
    let under = b.schema("null_motor", &[od], &[]).unwrap();
    (b.trivial(seen).unwrap(), b.trivial(under).unwrap())
}

#[test]
fn the_percepts_of_the_room_are_as_the_tests_assume() {
    let r = room();
    let mut b = Builder::new();
    let (seen, under) = percepts(&mut b);
    let v = b.schema("vacuum_dirt", &[], &[]).unwrap();
    let s_a = b.coordinate("sum", &[(v, 1.0)]).unwrap();
    let s_b = b.coordinate("sum", &[(v, 1.0)]).unwrap();
    let g = b
        .fsa(
            &[s_a, s_b, seen, under],
            &[("a", s_a), ("b", s_b)],
            "a",
            vec![
                ("a", "b", Condition::on(seen)),
                ("b", "a", Condition::on(under)),
            ],
        )
        .unwrap();
    let g = b.finish(g).unwrap();
    let mut m = mind(&g);
    m.step(&g, &sensors(&r));
    assert_eq!(m.top_state(&g), 1, "detect-dirt holds: a -> b");
    m.step(&g, &sensors(&r));
    assert_eq!(m.top_state(&g), 1, "over-dirt does not: b stays");
}

fn chain(back_to_start: bool) -> Assemblage {
    let mut b = Builder::new();
    let (seen, _) = percepts(&mut b);
    let v = b.schema("vacuum_dirt", &[], &[]).unwrap();
    let states: Vec<NodeId> = (0..3)
        .map(|_| b.coordinate("sum", &[(v, 1.0)]).unwrap())
        .collect();
    let mut transitions = vec![
        ("s0", "s1", Condition::on(seen)),
        ("s1", "s2", Condition::on(seen)),
    ];
    if back_to_start {
        transitions.push(("s2", "s0", Condition::on(seen)));
    }
    let mut members = states.clone();
    members.push(seen);
    let root = b
        .fsa(
            &members,
            &[("s0", states[0]), ("s1", states[1]), ("s2", states[2])],
            "s0",
            transitions,
        )
        .unwrap();
    b.finish(root).unwrap()
}

#[test]
fn an_fsa_chains_transitions_within_one_cycle() {
    let r = room();
    let g = chain(false);
    let mut m = mind(&g);
    assert_eq!(m.top_state(&g), 0);
    m.step(&g, &sensors(&r));
    assert_eq!(m.top_state(&g), 2, "s0 -> s1 -> s2 in one cycle");
}

#[test]
fn an_fsa_never_revisits_a_state_within_a_cycle() {
    let r = room();
    let g = chain(true);
    let mut m = mind(&g);
    // s0 -> s1 -> s2, and s2 -> s0 would revisit: the cycle ends in s2
    m.step(&g, &sensors(&r));
    assert_eq!(m.top_state(&g), 2);
    // next cycle from s2: -> s0 -> s1, and s1 -> s2 would revisit s2: it ends in s1
    m.step(&g, &sensors(&r));
    assert_eq!(m.top_state(&g), 1);
}

#[test]
fn priority_is_lazy_the_first_member_with_output_wins_and_the_rest_do_not_run() {
    let r = room();
    // avoid-static-obstacle sees nothing in an empty room's middle: no output, so vacuum-dirt runs
    let mut b = Builder::new();
    let fo = b.schema("find_obstacle", &[], &[("range", 1.0)]).unwrap();
    let avoid = b.schema("avoid_static_obstacle", &[fo], &[]).unwrap();
    let vac = b.schema("vacuum_dirt", &[], &[]).unwrap();
    let root = b
        .coordinate("priority", &[(avoid, 1.0), (vac, 1.0)])
        .unwrap();
    let g = b.finish(root).unwrap();
    let mut m = mind(&g);
    assert!(
        m.step(&g, &sensors(&r)).vacuum,
        "no obstacle: the next member acts"
    );

    // noise always has output: vacuum-dirt after it never runs
    let mut b = Builder::new();
    let noise = b.schema("noise", &[], &[("persistence", 5.0)]).unwrap();
    let vac = b.schema("vacuum_dirt", &[], &[]).unwrap();
    let root = b
        .coordinate("priority", &[(noise, 1.0), (vac, 1.0)])
        .unwrap();
    let g = b.finish(root).unwrap();
    let mut m = mind(&g);
    m.record_vectors();
    let a = m.step(&g, &sensors(&r));
    assert!(!a.vacuum && a.present);
    let ran: Vec<NodeId> = m.recorded().iter().map(|(n, _)| *n).collect();
    assert_eq!(ran, vec![noise], "only the winner ran");
}

#[test]
fn max_lets_the_first_of_equal_outputs_through() {
    let r = room();
    // noise (gain 1) and probe (gain 1) both give unit vectors, in different directions
    let build = |noise_first: bool| {
        let mut b = Builder::new();
        let noise = b.schema("noise", &[], &[("persistence", 5.0)]).unwrap();
        let h = b.schema("detect_current_heading", &[], &[]).unwrap();
        let probe = b.schema("probe", &[h], &[]).unwrap();
        let members = if noise_first {
            [(noise, 1.0), (probe, 1.0)]
        } else {
            [(probe, 1.0), (noise, 1.0)]
        };
        let root = b.coordinate("max", &members).unwrap();
        (b.finish(root).unwrap(), noise, probe)
    };
    for noise_first in [true, false] {
        let (g, noise, probe) = build(noise_first);
        let mut m = mind(&g);
        m.record_vectors();
        let a = m.step(&g, &sensors(&r));
        let out = |id| m.recorded().iter().find(|(n, _)| *n == id).unwrap().1;
        let (nv, pv) = (out(noise), out(probe));
        assert!((nv.norm() - pv.norm()).abs() < 1e-12, "a tie");
        assert!((nv - pv).norm() > 1e-6, "different directions");
        let first = if noise_first { nv } else { pv };
        assert_eq!(a.v, first, "the first of equals passes");
    }
    // and a longer vector beats an earlier shorter one
    let mut b = Builder::new();
    let noise = b.schema("noise", &[], &[("persistence", 5.0)]).unwrap();
    let h = b.schema("detect_current_heading", &[], &[]).unwrap();
    let probe = b.schema("probe", &[h], &[]).unwrap();
    let root = b.coordinate("max", &[(noise, 1.0), (probe, 2.0)]).unwrap();
    let g = b.finish(root).unwrap();
    let mut m = mind(&g);
    let a = m.step(&g, &sensors(&r));
    assert_eq!(
        a.v,
        Vec2::new(2.0, 0.0),
        "the heading's unit vector, doubled"
    );
}
