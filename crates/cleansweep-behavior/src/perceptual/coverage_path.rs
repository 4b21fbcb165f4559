//! coverage-path(kind): the next waypoint of a coverage planner's path over the known map (see
//! [`super::coverage`]), as a goal: `move_to_goal(plan_path(coverage_path(kind: boustrophedon)))` sweeps the
//! floor lane by lane, with the reactive schemas summed in as ever. The path is planned once per run from
//! where the robot first asks. A waypoint counts as reached when the robot's last move came within `arrive`
//! of it (a robot at full speed steps past a point it never stops on); one not come nearer to for `give_up`
//! cycles is skipped. No goal once the path is done.

use crate::percept::{PerceptType, PerceptValue, Sensors};
use crate::perceptual::coverage::Planner;
use crate::spec::{InputSpec, ParamKind, ParamSpec, SchemaClass, SchemaKind, SchemaSpec};
use cleansweep_world::geometry::segment_dist2;
use cleansweep_world::Vec2;
use std::sync::Arc;

pub const SPEC: SchemaSpec = SchemaSpec {
    name: "coverage_path",
    paper_name: "coverage-path (a coverage planner; beyond the paper)",
    kind: SchemaKind::CoveragePath,
    class: SchemaClass::Perceptual,
    doc: "The next waypoint of a coverage path over the known map (boustrophedon lanes one swath apart, or a spanning-tree circumnavigation), as a goal; none when the path is done.",
    source: "Choset & Pignon 1997 (boustrophedon cell decomposition); Gabriely & Rimon 2001 (spanning-tree coverage)",
    params: &[
        ParamSpec { name: "kind", kind: ParamKind::Choice(&["boustrophedon", "spanning_tree"]), default: 0.0, min: 0.0, max: 1.0, unit: "", doc: "the planner" },
        ParamSpec { name: "arrive", kind: ParamKind::Real, default: 0.3, min: 0.01, max: 10.0, unit: "units", doc: "a waypoint this near is reached" },
        ParamSpec { name: "give_up", kind: ParamKind::Int, default: 40.0, min: 1.0, max: 1e9, unit: "cycles", doc: "cycles without coming nearer before a waypoint is skipped" },
    ],
    inputs: &[] as &[InputSpec],
    output: Some(PerceptType::Goal),
    effects: &[],
};

/// The path followed, the waypoint pursued, and how close it has come to it.
#[derive(Clone, Debug, Default)]
pub struct State {
    path: Option<Arc<Vec<Vec2>>>,
    next: usize,
    best: f64,
    since: u64,
    /// Where the robot was when last sensed: its last move is the segment from there.
    last: Option<Vec2>,
}

pub fn sense(params: &[f64], s: &Sensors, st: &mut State, out: &mut PerceptValue) {
    let kind = if params[0] == 0.0 {
        Planner::Boustrophedon
    } else {
        Planner::SpanningTree
    };
    let (arrive, give_up) = (params[1], params[2] as u64);
    let path = st
        .path
        .get_or_insert_with(|| s.map.coverage(s.world, kind, s.position))
        .clone();
    out.goal_mut().goal_cell = None;
    let from = st.last.replace(s.position).unwrap_or(s.position);
    loop {
        let Some(&w) = path.get(st.next) else {
            out.goal_mut().goal = None;
            return;
        };
        let d = (w - s.position).norm();
        let passed = segment_dist2(from, s.position, w) <= arrive * arrive;
        if passed || st.since >= give_up {
            st.next += 1;
            st.best = f64::INFINITY;
            st.since = 0;
            continue;
        }
        if d < st.best - 0.05 {
            st.best = d;
            st.since = 0;
        } else {
            st.since += 1;
        }
        out.goal_mut().goal = Some(w - s.position);
        return;
    }
}
