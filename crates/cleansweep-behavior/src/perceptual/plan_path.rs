//! plan-path(detect-dirt): AuRA's deliberative layer handing waypoints to the reactive schemas.
//!
//! The paper's move-to-goal pulls in a straight line; behind a wall that line meets a local minimum. This
//! perceptual schema turns its embedded goal (detect-dirt's) into the next waypoint of a shortest path
//! through the free space, so that `move_to_goal(plan_path(dd))` follows the path while
//! avoid-static-obstacle and noise are summed with it as ever. The path is a grid A* over the positions a
//! robot fits (spacing `spacing`), computed when the goal moves and at most every `replan` cycles; the
//! percept is the farthest waypoint in plain view, or the goal itself when the goal is in plain view.

use crate::percept::{PerceptType, PerceptValue, Sensors};
use crate::spec::{InputSpec, ParamKind, ParamSpec, SchemaClass, SchemaKind, SchemaSpec};
use cleansweep_world::{Vec2, World};
use std::cmp::Reverse;
use std::collections::BinaryHeap;
use std::sync::Arc;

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

/// The positions a robot's centre fits, on a grid (built once per agent, on first use).
#[derive(Debug)]
struct NavGrid {
    h: f64,
    nx: usize,
    ny: usize,
    free: Vec<bool>,
}

impl NavGrid {
    fn build(world: &World, h: f64) -> NavGrid {
        let nx = (world.width() / h).floor() as usize;
        let ny = (world.height() / h).floor() as usize;
        let mut free = vec![false; nx * ny];
        for j in 0..ny {
            for i in 0..nx {
                free[j * nx + i] = world.robot_fits(Self::at(h, i, j), -0.05);
            }
        }
        NavGrid { h, nx, ny, free }
    }

    fn at(h: f64, i: usize, j: usize) -> Vec2 {
        Vec2::new((i as f64 + 0.5) * h, (j as f64 + 0.5) * h)
    }

    fn cell(&self, p: Vec2) -> (usize, usize) {
        let i = ((p.x / self.h) as usize).min(self.nx.saturating_sub(1));
        let j = ((p.y / self.h) as usize).min(self.ny.saturating_sub(1));
        (i, j)
    }

    /// The free cell nearest to `p` (rings of growing size; ties go to the lower index).
    fn nearest_free(&self, p: Vec2) -> Option<usize> {
        let (ci, cj) = self.cell(p);
        for r in 0..8i64 {
            let mut best: Option<(f64, usize)> = None;
            for dj in -r..=r {
                for di in -r..=r {
                    if di.abs() != r && dj.abs() != r {
                        continue;
                    }
                    let (i, j) = (ci as i64 + di, cj as i64 + dj);
                    if i < 0 || j < 0 || i as usize >= self.nx || j as usize >= self.ny {
                        continue;
                    }
                    let k = j as usize * self.nx + i as usize;
                    if self.free[k] {
                        let d = (Self::at(self.h, i as usize, j as usize) - p).norm2();
                        if best.is_none_or(|(bd, bk)| d < bd || (d == bd && k < bk)) {
                            best = Some((d, k));
                        }
                    }
                }
            }
            if let Some((_, k)) = best {
                return Some(k);
            }
        }
        None
    }

    /// A shortest 8-connected path of free cells from `from` to `to` (diagonal steps only where both
    /// orthogonal neighbours are free), as cell centres; integer costs keep it the same on every machine.
    fn astar(&self, from: usize, to: usize) -> Option<Vec<Vec2>> {
        let n = self.nx * self.ny;
        let (tx, ty) = ((to % self.nx) as i64, (to / self.nx) as i64);
        let h = |k: usize| {
            let (dx, dy) = (
                ((k % self.nx) as i64 - tx).abs(),
                ((k / self.nx) as i64 - ty).abs(),
            );
            (1000 * dx.max(dy) + 414 * dx.min(dy)) as u64
        };
        let mut g = vec![u64::MAX; n];
        let mut came = vec![usize::MAX; n];
        let mut open = BinaryHeap::new();
        g[from] = 0;
        open.push(Reverse((h(from), 0u64, from)));
        while let Some(Reverse((_, gk, k))) = open.pop() {
            if k == to {
                let mut path = vec![k];
                while path[path.len() - 1] != from {
                    path.push(came[path[path.len() - 1]]);
                }
                path.reverse();
                return Some(
                    path.iter()
                        .map(|&c| Self::at(self.h, c % self.nx, c / self.nx))
                        .collect(),
                );
            }
            if gk > g[k] {
                continue;
            }
            let (i, j) = ((k % self.nx) as i64, (k / self.nx) as i64);
            for (di, dj, cost) in [
                (1, 0, 1000),
                (-1, 0, 1000),
                (0, 1, 1000),
                (0, -1, 1000),
                (1, 1, 1414),
                (1, -1, 1414),
                (-1, 1, 1414),
                (-1, -1, 1414),
            ] {
                let (a, b) = (i + di, j + dj);
                if a < 0 || b < 0 || a as usize >= self.nx || b as usize >= self.ny {
                    continue;
                }
                let m = b as usize * self.nx + a as usize;
                if !self.free[m] {
                    continue;
                }
                if di != 0
                    && dj != 0
                    && !(self.free[j as usize * self.nx + a as usize]
                        && self.free[b as usize * self.nx + i as usize])
                {
                    continue;
                }
                let gm = gk + cost;
                if gm < g[m] {
                    g[m] = gm;
                    came[m] = k;
                    open.push(Reverse((gm + h(m), gm, m)));
                }
            }
        }
        None
    }
}

/// The schema's memory: the grid, the path being followed and the goal it leads to.
#[derive(Clone, Debug, Default)]
pub struct State {
    grid: Option<Arc<NavGrid>>,
    path: Vec<Vec2>,
    next: usize,
    planned_for: Option<Vec2>,
    planned_at: u64,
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
    out.goal_cell = goal.goal_cell;
    let Some(rel) = goal.goal else {
        out.goal = None;
        st.planned_for = None;
        return;
    };
    let p = s.position;
    let target = p + rel;
    if in_plain_view(s.world, p, target) {
        out.goal = Some(rel);
        return;
    }
    let grid = st
        .grid
        .get_or_insert_with(|| Arc::new(NavGrid::build(s.world, spacing)))
        .clone();
    let stale = st.planned_for.is_none_or(|g| (g - target).norm() > 0.25)
        || s.t >= st.planned_at + replan
        || st.next >= st.path.len();
    if stale {
        st.path = match (grid.nearest_free(p), grid.nearest_free(target)) {
            (Some(a), Some(b)) => grid.astar(a, b).unwrap_or_default(),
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
            out.goal = Some(st.path[k] - p);
        }
        // off the path (pushed aside): the nearest waypoint ahead, and a fresh plan next cycle
        None => {
            out.goal = Some(st.path[st.next] - p);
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
                others: &[],
                me: 0,
                inbox: &[],
                t,
            };
            let goal = PerceptValue {
                goal: Some(goal_at - p),
                ..Default::default()
            };
            sense(&[0.5, 100.0], &s, &mut st, &goal, &mut out);
            let v = out.goal.expect("a waypoint");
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
