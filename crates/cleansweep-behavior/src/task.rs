//! The paper's vacuuming task `A_vt` (equations 2-7): its named parameters and presets. The task itself
//! is one text, `behaviors/vacuum.sweep`, compiled by the language (`cleansweep_lang::paper_task`);
//! each named parameter here is an alias of an override path in that file.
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

/// One named parameter of the task: `(name, override path, doc, min, max, accessor)`.
pub struct TaskParam {
    pub name: &'static str,
    /// The override path it is an alias of in `behaviors/vacuum.sweep` (`avoid.gain` is `b1.gain`);
    /// `None` for `fsa.lost_goal`, which chooses whether the file's fourth transition is there.
    pub path: Option<&'static str>,
    pub doc: &'static str,
    pub min: f64,
    pub max: f64,
    pub whole: bool,
    get: fn(&mut TaskParams) -> &mut f64,
}

macro_rules! p {
    ($name:literal, $path:expr, $field:ident, $min:expr, $max:expr, $whole:expr, $doc:literal) => {
        TaskParam {
            name: $name,
            path: $path,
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
        Some("fo.range"),
        obstacle_range,
        0.0,
        1000.0,
        false,
        "find-obstacle range (units)"
    ),
    p!(
        "avoid.gain",
        Some("b1.gain"),
        avoid_gain,
        0.0,
        1000.0,
        false,
        "b1 avoid-static-obstacle gain"
    ),
    p!(
        "avoid.sphere",
        Some("b1.sphere"),
        avoid_sphere,
        0.0,
        1000.0,
        false,
        "b1 sphere of influence (units)"
    ),
    p!(
        "avoid.safety",
        Some("b1.safety"),
        avoid_safety,
        0.0,
        100.0,
        false,
        "b1 safety margin (units)"
    ),
    p!(
        "noise.persistence",
        Some("b2.persistence"),
        noise_persistence,
        1.0,
        1e9,
        true,
        "b2 noise persistence (cycles)"
    ),
    p!(
        "noise.forage",
        Some("A_f.b2.gain"),
        noise_forage,
        0.0,
        1000.0,
        false,
        "weight of b2 in forage"
    ),
    p!(
        "noise.acquire",
        Some("A_a.b2.gain"),
        noise_acquire,
        0.0,
        1000.0,
        false,
        "weight of b2 in acquire"
    ),
    p!(
        "noise.vacuum",
        Some("A_v.b2.gain"),
        noise_vacuum,
        0.0,
        1000.0,
        false,
        "weight of b2 in vacuum"
    ),
    p!(
        "goal.gain",
        Some("A_a.b3.gain"),
        goal_gain,
        0.0,
        1000.0,
        false,
        "weight of b3 move-to-goal in acquire"
    ),
    p!(
        "probe.gain",
        Some("A_v.b4.gain"),
        probe_gain,
        0.0,
        1000.0,
        false,
        "weight of b4 probe in vacuum"
    ),
    p!(
        "probe.sphere",
        Some("b4.sphere"),
        probe_sphere,
        0.0,
        1000.0,
        false,
        "b4 probe clear distance (units)"
    ),
    p!(
        "dirt.range",
        Some("dd.range"),
        dirt_range,
        0.0,
        10_000.0,
        false,
        "detect-dirt range (units)"
    ),
    p!(
        "dirt.visible_only",
        Some("dd.visible_only"),
        dirt_visible_only,
        0.0,
        1.0,
        true,
        "1: detect-dirt reports only dirt the robot can drive straight to"
    ),
    p!(
        "dirt.give_up",
        Some("dd.give_up"),
        dirt_give_up,
        1.0,
        1e9,
        true,
        "detect-dirt cycles before dropping a target"
    ),
    p!(
        "dirt.ignore_for",
        Some("dd.ignore_for"),
        dirt_ignore_for,
        0.0,
        1e9,
        true,
        "detect-dirt cycles a dropped target is ignored"
    ),
    p!(
        "over_dirt.ahead",
        Some("od.ahead"),
        over_dirt_ahead,
        0.0,
        100.0,
        false,
        "over-dirt look-ahead along the heading (units)"
    ),
    p!(
        "fsa.lost_goal",
        None,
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

    /// `(override path, value)` for every parameter that is one (what the language applies to
    /// `behaviors/vacuum.sweep`), in the order of [`TASK_PARAMS`].
    pub fn overrides(&self) -> Vec<(String, f64)> {
        let mut copy = self.clone();
        TASK_PARAMS
            .iter()
            .filter_map(|p| p.path.map(|path| (path.to_string(), *(p.get)(&mut copy))))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_parameter_but_the_transition_switch_is_an_override_path() {
        let o = TaskParams::paper().overrides();
        assert_eq!(o.len(), TASK_PARAMS.len() - 1);
        assert!(o.contains(&("b1.gain".to_string(), 0.65)));
        assert!(o.contains(&("A_a.b3.gain".to_string(), 4.5)));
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
