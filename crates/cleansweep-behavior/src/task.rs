//! The paper's vacuuming task `A_vt` (equations 2-7), built through the public [`Builder`].
//!
//! ```text
//! A_f  = [@sum b1, b2]                 forage:  avoid-static-obstacle + noise
//! A_a  = [@sum b1, b2, b3]             acquire: + move-to-goal(detect-dirt)
//! A_v  = [@sum b1, b2, b4, b5]         vacuum:  + probe(detect-current-heading) + vacuum-dirt
//! A_dd = [b6] = [null-motor(detect-dirt)]
//! A_od = [b7] = [null-motor(over-dirt)]
//! A_vt = [@fsa A_f, A_a, A_v, A_dd, A_od]
//!        forage -> acquire when A_dd; acquire -> vacuum when A_od; vacuum -> forage when not A_od
//!        (+ acquire -> forage when not A_dd, unless `fsa.lost_goal = 0`)
//! ```
//!
//! Two choices the paper leaves open: b3 and b6 share one detect-dirt module (the goal pursued is the
//! dirt the FSA saw), and acquire falls back to forage when that module loses its goal (the target was
//! cleaned, or given up). Without the latter, a robot whose goal vanished stays in acquire with no
//! pull, drifting on the acquire state's weak noise (seen with line-of-sight sensing, where a search
//! can come back empty). `fsa.lost_goal = 0` restores the literal three-transition FSA; with the paper
//! preset both give the same runs (docs/paper-preset.md).
//!
//! The paper gives no gains. [`TaskParams::paper`] is the preset chosen to reproduce its single-agent
//! figures (see `docs/paper-preset.md` for the search and the sensitivity table).

use crate::assemblage::{Assemblage, BuildError, Builder, Condition};

/// The tunable numbers of the vacuuming task, by name.
#[derive(Clone, Debug, PartialEq)]
pub struct TaskParams {
    pub obstacle_range: f64,
    pub avoid_gain: f64,
    pub avoid_sphere: f64,
    pub avoid_safety: f64,
    pub noise_persistence: f64,
    pub noise_forage: f64,
    pub noise_acquire: f64,
    pub noise_vacuum: f64,
    pub goal_gain: f64,
    pub probe_gain: f64,
    pub probe_sphere: f64,
    pub dirt_range: f64,
    pub dirt_visible_only: f64,
    pub dirt_give_up: f64,
    pub dirt_ignore_for: f64,
    pub over_dirt_ahead: f64,
    /// 1: add `acquire -> forage when not A_dd` (the goal was lost); 0: the paper's three transitions only.
    pub lost_goal_transition: f64,
}

/// One named parameter of the task: `(name, doc, min, max, accessor)`.
pub struct TaskParam {
    pub name: &'static str,
    pub doc: &'static str,
    pub min: f64,
    pub max: f64,
    pub whole: bool,
    get: fn(&mut TaskParams) -> &mut f64,
}

macro_rules! p {
    ($name:literal, $field:ident, $min:expr, $max:expr, $whole:expr, $doc:literal) => {
        TaskParam {
            name: $name,
            doc: $doc,
            min: $min,
            max: $max,
            whole: $whole,
            get: |t| &mut t.$field,
        }
    };
}

/// Every task parameter, in the order of the docs.
pub static TASK_PARAMS: &[TaskParam] = &[
    p!(
        "obstacle.range",
        obstacle_range,
        0.0,
        1000.0,
        false,
        "find-obstacle range (units)"
    ),
    p!(
        "avoid.gain",
        avoid_gain,
        0.0,
        1000.0,
        false,
        "b1 avoid-static-obstacle gain"
    ),
    p!(
        "avoid.sphere",
        avoid_sphere,
        0.0,
        1000.0,
        false,
        "b1 sphere of influence (units)"
    ),
    p!(
        "avoid.safety",
        avoid_safety,
        0.0,
        100.0,
        false,
        "b1 safety margin (units)"
    ),
    p!(
        "noise.persistence",
        noise_persistence,
        1.0,
        1e9,
        true,
        "b2 noise persistence (cycles)"
    ),
    p!(
        "noise.forage",
        noise_forage,
        0.0,
        1000.0,
        false,
        "weight of b2 in forage"
    ),
    p!(
        "noise.acquire",
        noise_acquire,
        0.0,
        1000.0,
        false,
        "weight of b2 in acquire"
    ),
    p!(
        "noise.vacuum",
        noise_vacuum,
        0.0,
        1000.0,
        false,
        "weight of b2 in vacuum"
    ),
    p!(
        "goal.gain",
        goal_gain,
        0.0,
        1000.0,
        false,
        "weight of b3 move-to-goal in acquire"
    ),
    p!(
        "probe.gain",
        probe_gain,
        0.0,
        1000.0,
        false,
        "weight of b4 probe in vacuum"
    ),
    p!(
        "probe.sphere",
        probe_sphere,
        0.0,
        1000.0,
        false,
        "b4 probe clear distance (units)"
    ),
    p!(
        "dirt.range",
        dirt_range,
        0.0,
        10_000.0,
        false,
        "detect-dirt range (units)"
    ),
    p!(
        "dirt.visible_only",
        dirt_visible_only,
        0.0,
        1.0,
        true,
        "1: detect-dirt reports only dirt the robot can drive straight to"
    ),
    p!(
        "dirt.give_up",
        dirt_give_up,
        1.0,
        1e9,
        true,
        "detect-dirt cycles before dropping a target"
    ),
    p!(
        "dirt.ignore_for",
        dirt_ignore_for,
        0.0,
        1e9,
        true,
        "detect-dirt cycles a dropped target is ignored"
    ),
    p!(
        "over_dirt.ahead",
        over_dirt_ahead,
        0.0,
        100.0,
        false,
        "over-dirt look-ahead along the heading (units)"
    ),
    p!(
        "fsa.lost_goal",
        lost_goal_transition,
        0.0,
        1.0,
        true,
        "1: acquire -> forage when detect-dirt has no goal (0: the paper's three transitions)"
    ),
];

impl TaskParams {
    /// The "paper" preset: reproduces the paper's single-agent run (docs/paper-preset.md).
    pub fn paper() -> TaskParams {
        TaskParams {
            obstacle_range: 1.0,
            avoid_gain: 0.65,
            avoid_sphere: 0.4,
            avoid_safety: 0.0,
            noise_persistence: 75.0,
            noise_forage: 1.0,
            noise_acquire: 0.2,
            noise_vacuum: 0.1,
            goal_gain: 4.5,
            probe_gain: 1.5,
            probe_sphere: 1.0,
            dirt_range: 91.0,
            dirt_visible_only: 0.0,
            dirt_give_up: 200.0,
            dirt_ignore_for: 275.0,
            over_dirt_ahead: 6.0,
            lost_goal_transition: 1.0,
        }
    }

    /// The presets by name.
    pub fn preset(name: &str) -> Option<TaskParams> {
        match name {
            "paper" => Some(TaskParams::paper()),
            _ => None,
        }
    }

    pub fn preset_names() -> &'static [&'static str] {
        &["paper"]
    }

    /// Set a parameter by its dotted name, checking its range.
    pub fn set(&mut self, name: &str, value: f64) -> Result<(), String> {
        let Some(p) = TASK_PARAMS.iter().find(|p| p.name == name) else {
            let hint = crate::registry::suggest(name, TASK_PARAMS.iter().map(|p| p.name))
                .map(|s| format!(" (did you mean `{s}`?)"))
                .unwrap_or_default();
            return Err(format!(
                "unknown task parameter `{name}`{hint}; see `cleansweep params`"
            ));
        };
        if !value.is_finite() || value < p.min || value > p.max || (p.whole && value.fract() != 0.0)
        {
            return Err(format!(
                "task parameter `{name}` must be {}in [{}, {}], got {value}",
                if p.whole { "a whole number " } else { "" },
                p.min,
                p.max
            ));
        }
        *(p.get)(self) = value;
        Ok(())
    }

    pub fn get(&self, name: &str) -> Option<f64> {
        let mut copy = self.clone();
        TASK_PARAMS
            .iter()
            .find(|p| p.name == name)
            .map(|p| *(p.get)(&mut copy))
    }

    /// `(name, value)` for every parameter.
    pub fn values(&self) -> Vec<(&'static str, f64)> {
        let mut copy = self.clone();
        TASK_PARAMS
            .iter()
            .map(|p| (p.name, *(p.get)(&mut copy)))
            .collect()
    }

    /// Build `A_vt` through the public builder.
    pub fn build(&self) -> Result<Assemblage, BuildError> {
        let mut b = Builder::new();
        let fo = b.schema("find_obstacle", &[], &[("range", self.obstacle_range)])?;
        let b1 = b.schema(
            "avoid_static_obstacle",
            &[fo],
            &[
                ("gain", self.avoid_gain),
                ("sphere", self.avoid_sphere),
                ("safety", self.avoid_safety),
            ],
        )?;
        let b2 = b.schema("noise", &[], &[("persistence", self.noise_persistence)])?;
        // One detect-dirt module serves both move-to-goal (b3) and the FSA's trigger (b6), so the goal the
        // robot pursues is the dirt the FSA saw.
        let dd = b.schema(
            "detect_dirt",
            &[],
            &[
                ("range", self.dirt_range),
                ("visible_only", self.dirt_visible_only),
                ("give_up", self.dirt_give_up),
                ("ignore_for", self.dirt_ignore_for),
            ],
        )?;
        let b3 = b.schema("move_to_goal", &[dd], &[])?;
        let heading = b.schema("detect_current_heading", &[], &[])?;
        let b4 = b.schema("probe", &[heading, fo], &[("sphere", self.probe_sphere)])?;
        let b5 = b.schema("vacuum_dirt", &[], &[])?;
        let b6 = b.schema("null_motor", &[dd], &[])?;
        let od = b.schema("over_dirt", &[], &[("ahead", self.over_dirt_ahead)])?;
        let b7 = b.schema("null_motor", &[od], &[])?;
        for (id, n) in [
            (b1, "b1"),
            (b2, "b2"),
            (b3, "b3"),
            (b4, "b4"),
            (b5, "b5"),
            (b6, "b6"),
            (b7, "b7"),
        ] {
            b.name(id, n)?;
        }
        let a_f = b.coordinate("sum", &[(b1, 1.0), (b2, self.noise_forage)])?;
        let a_a = b.coordinate(
            "sum",
            &[(b1, 1.0), (b2, self.noise_acquire), (b3, self.goal_gain)],
        )?;
        let a_v = b.coordinate(
            "sum",
            &[
                (b1, 1.0),
                (b2, self.noise_vacuum),
                (b4, self.probe_gain),
                (b5, 1.0),
            ],
        )?;
        let a_dd = b.trivial(b6)?;
        let a_od = b.trivial(b7)?;
        let mut transitions = vec![
            ("forage", "acquire", Condition::on(a_dd)),
            ("acquire", "vacuum", Condition::on(a_od)),
            ("vacuum", "forage", Condition::not(Condition::on(a_od))),
        ];
        if self.lost_goal_transition != 0.0 {
            transitions.push(("acquire", "forage", Condition::not(Condition::on(a_dd))));
        }
        let a_vt = b.fsa(
            &[a_f, a_a, a_v, a_dd, a_od],
            &[("forage", a_f), ("acquire", a_a), ("vacuum", a_v)],
            "forage",
            transitions,
        )?;
        for (id, n) in [
            (a_f, "A_f"),
            (a_a, "A_a"),
            (a_v, "A_v"),
            (a_dd, "A_dd"),
            (a_od, "A_od"),
            (a_vt, "A_vt"),
        ] {
            b.name(id, n)?;
        }
        b.finish(a_vt)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn builds_the_paper_graph() {
        let g = TaskParams::paper().build().unwrap();
        assert_eq!(g.top_states(), vec!["forage", "acquire", "vacuum"]);
        let tree = g.tree();
        assert!(tree.starts_with("A_vt = @fsa\n"), "{tree}");
        assert!(tree.contains("forage -> acquire when A_dd"));
        assert!(tree.contains("vacuum -> forage when not A_od"));
    }

    #[test]
    fn named_overrides_are_checked() {
        let mut t = TaskParams::paper();
        t.set("avoid.gain", 2.0).unwrap();
        assert_eq!(t.get("avoid.gain"), Some(2.0));
        assert!(t
            .set("avoid.gian", 2.0)
            .unwrap_err()
            .contains("did you mean `avoid.gain`"));
        assert!(t
            .set("noise.persistence", 2.5)
            .unwrap_err()
            .contains("whole number"));
        assert!(t.set("dirt.range", -1.0).is_err());
    }
}
