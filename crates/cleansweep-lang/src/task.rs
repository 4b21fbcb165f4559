//! The paper's vacuuming task as the engine runs it: `behaviors/vacuum.sweep`, compiled, with the
//! task's named parameters applied as overrides. There is one text of the task; the built-in task and
//! `cleansweep run --behavior vacuum` are the same graph, so the same seed gives the same run.

use crate::{compile_with, render_all};
use cleansweep_behavior::{Assemblage, TaskParams};
use std::borrow::Cow;

/// The text of `behaviors/vacuum.sweep` (the package's bundled file; compiled into the engine).
pub const VACUUM_SWEEP: &str = include_str!("../../../python/cleansweep/behaviors/vacuum.sweep");

/// The fourth transition of the file, beyond the paper; `fsa.lost_goal = 0` leaves it out.
const LOST_GOAL_TRANSITION: &str = "  acquire -> forage when not A_dd\n";

/// `A_vt` with the parameters `t`.
pub fn paper_task(t: &TaskParams) -> Result<Assemblage, String> {
    let text: Cow<str> = if t.lost_goal_transition == 0.0 {
        Cow::Owned(VACUUM_SWEEP.replace(LOST_GOAL_TRANSITION, ""))
    } else {
        Cow::Borrowed(VACUUM_SWEEP)
    };
    let (c, unused) = compile_with(&text, &t.overrides());
    if !unused.is_empty() {
        return Err(format!(
            "behaviors/vacuum.sweep has no {} (the task's parameters are aliases of its override paths)",
            unused.join(", ")
        ));
    }
    c.graph
        .ok_or_else(|| render_all(&c.diagnostics, "behaviors/vacuum.sweep", &text))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_task_is_the_file_and_the_lost_goal_switch_drops_one_transition() {
        assert!(VACUUM_SWEEP.contains(LOST_GOAL_TRANSITION));
        let g = paper_task(&TaskParams::paper()).unwrap();
        assert_eq!(g.top_states(), ["forage", "acquire", "vacuum"]);
        let tree = g.tree();
        assert!(tree.starts_with("A_vt = @fsa\n"), "{tree}");
        assert!(tree.contains("acquire -> forage when not A_dd"));
        assert_eq!(
            tree,
            crate::compile(VACUUM_SWEEP).graph.unwrap().tree(),
            "the paper preset is the file's own values"
        );
        let mut literal = TaskParams::paper();
        literal.set("fsa.lost_goal", 0.0).unwrap();
        let tree = paper_task(&literal).unwrap().tree();
        assert!(!tree.contains("acquire -> forage when not A_dd"));
        assert!(tree.contains("vacuum -> forage when not A_od"));
    }

    #[test]
    fn a_named_parameter_changes_its_path_in_the_file() {
        let mut t = TaskParams::paper();
        t.set("avoid.gain", 1.25).unwrap();
        t.set("dirt.visible_only", 1.0).unwrap();
        let tree = paper_task(&t).unwrap().tree();
        assert!(tree.contains("gain: 1.25"), "{tree}");
        assert!(tree.contains("visible_only: true"), "{tree}");
    }
}
