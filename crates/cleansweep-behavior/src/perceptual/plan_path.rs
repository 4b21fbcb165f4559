//! plan-path(detect-dirt): AuRA's deliberative layer handing waypoints to the reactive schemas.
//!
//! The paper's move-to-goal pulls in a straight line; behind a wall that line meets a local minimum. This
//! perceptual schema turns its embedded goal (detect-dirt's) into the next waypoint of a shortest path
//! through the free space, so that `move_to_goal(plan_path(dd))` follows the path while
//! avoid-static-obstacle and noise are summed with it as ever. The path is a grid A* over the positions a
//! robot fits (spacing `spacing`), computed when the goal moves and at most every `replan` cycles; the
//! percept is the farthest waypoint in plain view, or the goal itself when the goal is in plain view.

use crate::percept::{PerceptType, PerceptValue, Sensors};
use crate::perceptual::known_map::with_scratch;
use crate::spec::{InputSpec, ParamKind, ParamSpec, SchemaClass, SchemaKind, SchemaSpec};
use cleansweep_world::{Vec2, World};

pub const SPEC: SchemaSpec = SchemaSpec {
    name: "plan_path",
    paper_name: "plan-path (AuRA's planner)",
    kind: SchemaKind::PlanPath,
    class: SchemaClass::Perceptual,
    doc: "the next waypoint of a shortest path through free space to its embedded goal (grid A*, replanned when the goal moves); the goal itself when it is in plain view.",
    source: "Arkin 1989 (AuRA: a deliberative navigator hands waypoints to the motor schemas); A* (Hart, Nilsson and Raphael 1968)",
    params: &[
        ParamSpec { name: "spacing", kind: ParamKind::Real, default: 0.5, min: 0.25, max: 2.0, unit: "units", doc: "grid spacing of the planner" },
        ParamSpec { name: "replan", kind: ParamKind::Int, default: 100.0, min: 1.0, max: 1e9, unit: "cycles", doc: "longest time between two plans for the same goal" },
    ],
    inputs: &[InputSpec { name: "goal", percept: Some(PerceptType::Goal), required: true }],
    output: Some(PerceptType::Goal),
    effects: &[],
};

/// The schema's memory: the grid, the path being followed and the goal it leads to.
#[derive(Clone, Debug, Default)]
pub struct State {
    path: Vec<Vec2>,
    next: usize,
    planned_for: Option<Vec2>,
    planned_at: u64,
    /// The last search that found no path, by its start and goal cells: it would fail again the same way,
    /// so it is not repeated (a goal no path reaches would otherwise cost a search of the whole map every
    /// cycle).
    failed: Option<(usize, usize)>,
}

/// Whether a robot can drive straight from `a` to `b` without touching anything.
pub fn in_plain_view(world: &World, a: Vec2, b: Vec2) -> bool {
    let (lo, hi) = world.centre_box();
    let inside = |p: Vec2| p.x >= lo.x && p.y >= lo.y && p.x <= hi.x && p.y <= hi.y;
    inside(a) && inside(b) && world.sweep_clear(a, b, 1e-6)
}

pub fn sense(
    params: &[f64],
    s: &Sensors,
    st: &mut State,
    goal: &PerceptValue,
    out: &mut PerceptValue,
) {
    let (spacing, replan) = (params[0], params[1] as u64);
    out.goal_mut().goal_cell = goal.goal_cell().map(|c| c as u32);
    let Some(rel) = goal.goal() else {
        out.goal_mut().goal = None;
        st.planned_for = None;
        return;
    };
    let p = s.position;
    let target = p + rel;
    if in_plain_view(s.world, p, target) {
        out.goal_mut().goal = Some(rel);
        return;
    }
    let grid = s.map.floor_grid(s.world, s.dirt, spacing);
    let stale = st.planned_for.is_none_or(|g| (g - target).norm() > 0.25)
        || s.t >= st.planned_at + replan
        || st.next >= st.path.len();
    if stale {
        st.path = match (grid.nearest_free(p), grid.nearest_free(target)) {
            (Some(a), Some(b)) if st.failed != Some((a, b)) => {
                let found = with_scratch(&grid, |scratch| grid.astar(scratch, a, b));
                st.failed = found.is_none().then_some((a, b));
                found.unwrap_or_default()
            }
            _ => Vec::new(),
        };
        st.path.push(target);
        st.next = 0;
        st.planned_for = Some(target);
        st.planned_at = s.t;
    }
    // aim at the farthest of the next few waypoints that is in plain view
    let last = (st.next + 24).min(st.path.len());
    let mut aim = None;
    for k in (st.next..last).rev() {
        if in_plain_view(s.world, p, st.path[k]) {
            aim = Some(k);
            break;
        }
    }
    match aim {
        Some(k) => {
            st.next = k;
            out.goal_mut().goal = Some(st.path[k] - p);
        }
        // off the path (pushed aside): the nearest waypoint ahead, and a fresh plan next cycle
        None => {
            out.goal_mut().goal = Some(st.path[st.next] - p);
            st.planned_for = None;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use cleansweep_world::cleanable::Cleanable;
    use cleansweep_world::shape::Wall;
    use cleansweep_world::DirtGrid;

    #[test]
    fn a_goal_behind_a_wall_is_reached_through_the_door() {
        let w = World::with_solids(
            20.0,
            10.0,
            vec![],
            vec![
                Wall {
                    points: vec![[10.0, 0.0], [10.0, 7.0]],
                    thickness: 0.3,
                },
                Wall {
                    points: vec![[10.0, 8.8], [10.0, 10.0]],
                    thickness: 0.3,
                },
            ],
            vec![],
        )
        .unwrap();
        let dirt = DirtGrid::new(&Cleanable::compute(&w, &[Vec2::new(2.0, 2.0)]));
        let goal_at = Vec2::new(15.0, 2.0);
        let mut p = Vec2::new(5.0, 2.0);
        let mut st = State::default();
        let mut out = PerceptValue::default();
        for t in 0..200 {
            let s = Sensors {
                world: &w,
                dirt: &dirt,
                position: p,
                heading_dir: Vec2::new(1.0, 0.0),
                others: cleansweep_world::team::Teammates::none(),
                me: 0,
                inbox: &[],
                t,
                map: &crate::perceptual::known_map::KnownMap::default(),
                battery: None,
                discs: &[],
            };
            let goal = PerceptValue::goal_at(Some(goal_at - p), None);
            sense(&[0.5, 100.0], &s, &mut st, &goal, &mut out);
            let v = out.goal().expect("a waypoint");
            let step = v.clip(1.0);
            let m = cleansweep_world::motion::advance(&w, &[], p, step);
            p = m.end;
            if (p - goal_at).norm() < 0.5 {
                assert!(t < 40, "took {t} cycles");
                return;
            }
        }
        panic!("never reached the goal; stopped at {p:?}");
    }
}
