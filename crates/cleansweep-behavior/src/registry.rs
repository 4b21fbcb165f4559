//! The registry: one entry for every schema and coordination operator.
//!
//! Each entry carries its name, the paper's name for it, its parameters (unit, default, range, doc),
//! the percepts it takes and gives, a doc line and where it comes from. The builder validates against
//! it, `cleansweep schemas` prints it, and the reference docs are generated from it.

use crate::motor;
use crate::percept::PerceptType;
use crate::perceptual;
use serde::Serialize;

/// The schema implementations, one per registry entry.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SchemaKind {
    FindObstacle,
    DetectDirt,
    OverDirt,
    DetectCurrentHeading,
    OverUnmopped,
    HearTeam,
    AvoidStaticObstacle,
    Noise,
    MoveToGoal,
    Probe,
    VacuumDirt,
    NullMotor,
    MopFloor,
    BroadcastState,
    BroadcastGoal,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SchemaClass {
    Perceptual,
    Motor,
}

#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ParamKind {
    Real,
    Int,
    Bool,
    /// One of the named choices; the value is the choice's index.
    Choice(&'static [&'static str]),
}

#[derive(Clone, Copy, Debug, Serialize)]
pub struct ParamSpec {
    pub name: &'static str,
    pub kind: ParamKind,
    pub default: f64,
    pub min: f64,
    pub max: f64,
    pub unit: &'static str,
    pub doc: &'static str,
}

impl ParamSpec {
    /// Check a value against the kind and range; the error says what is allowed.
    pub fn check(&self, v: f64) -> Result<(), String> {
        if !v.is_finite() {
            return Err(format!("must be a finite number, got {v}"));
        }
        match self.kind {
            ParamKind::Int if v.fract() != 0.0 => {
                return Err(format!("must be a whole number, got {v}"))
            }
            ParamKind::Bool if v != 0.0 && v != 1.0 => {
                return Err(format!("must be true or false (1 or 0), got {v}"))
            }
            ParamKind::Choice(c) if v.fract() != 0.0 || v < 0.0 || v >= c.len() as f64 => {
                return Err(format!("must be one of {}, got {v}", c.join(", ")))
            }
            _ => {}
        }
        if v < self.min || v > self.max {
            return Err(format!(
                "must be in [{}, {}]{}, got {v}",
                self.min,
                self.max,
                unit_suffix(self.unit)
            ));
        }
        Ok(())
    }

    /// The value in the form a user writes it (a choice's name, `true`/`false`).
    pub fn show(&self, v: f64) -> String {
        match self.kind {
            ParamKind::Bool => (if v != 0.0 { "true" } else { "false" }).to_string(),
            ParamKind::Choice(c) => c.get(v as usize).copied().unwrap_or("?").to_string(),
            _ => format!("{v}"),
        }
    }
}

fn unit_suffix(u: &str) -> String {
    if u.is_empty() {
        String::new()
    } else {
        format!(" {u}")
    }
}

/// An embedded perceptual schema a motor schema takes.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct InputSpec {
    pub name: &'static str,
    /// `None`: any perceptual schema (null-motor).
    pub percept: Option<PerceptType>,
    pub required: bool,
}

#[derive(Clone, Copy, Debug, Serialize)]
pub struct SchemaSpec {
    pub name: &'static str,
    pub paper_name: &'static str,
    pub kind: SchemaKind,
    pub class: SchemaClass,
    pub doc: &'static str,
    pub source: &'static str,
    pub params: &'static [ParamSpec],
    pub inputs: &'static [InputSpec],
    /// What a perceptual schema reports.
    pub output: Option<PerceptType>,
    /// What running the schema does besides its vector or percept: the engine acts on these
    /// capabilities, never on schema kinds.
    pub effects: &'static [Effect],
}

/// A schema's capability beyond its vector or percept.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Effect {
    /// Turns the vacuum motor on while it runs.
    Vacuum,
    /// Turns the mop on while it runs.
    Mop,
    /// Sends a message to the teammates on the medium.
    Broadcast,
    /// Reads the messages the medium delivered.
    Hears,
}

impl SchemaSpec {
    /// Whether the schema uses the message medium (sends or hears).
    pub fn talks(&self) -> bool {
        self.effects
            .iter()
            .any(|e| matches!(e, Effect::Broadcast | Effect::Hears))
    }
    pub fn param(&self, name: &str) -> Option<(usize, &ParamSpec)> {
        self.params.iter().enumerate().find(|(_, p)| p.name == name)
    }
    /// What the schema embeds, in words ("an obstacles percept, then optionally a heading percept").
    pub fn describe_inputs(&self) -> String {
        if self.inputs.is_empty() {
            return "no embedded perceptual schema".into();
        }
        self.inputs
            .iter()
            .map(|i| {
                let what = i
                    .percept
                    .map_or("any perceptual schema".to_string(), |p| p.with_article());
                if i.required {
                    what
                } else {
                    format!("optionally {what}")
                }
            })
            .collect::<Vec<_>>()
            .join(", then ")
    }

    pub fn defaults(&self) -> Vec<f64> {
        self.params.iter().map(|p| p.default).collect()
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum OperatorKind {
    Sum,
    Priority,
    Max,
    Fsa,
}

#[derive(Clone, Copy, Debug, Serialize)]
pub struct OperatorSpec {
    pub name: &'static str,
    pub kind: OperatorKind,
    pub class: &'static str,
    pub doc: &'static str,
    pub source: &'static str,
}

/// Every schema, perceptual first.
pub static SCHEMAS: &[SchemaSpec] = &[
    perceptual::find_obstacle::SPEC,
    perceptual::detect_dirt::SPEC,
    perceptual::over_dirt::SPEC,
    perceptual::detect_current_heading::SPEC,
    perceptual::over_unmopped::SPEC,
    perceptual::hear_team::SPEC,
    motor::avoid_static_obstacle::SPEC,
    motor::noise::SPEC,
    motor::move_to_goal::SPEC,
    motor::probe::SPEC,
    motor::vacuum_dirt::SPEC,
    motor::null_motor::SPEC,
    motor::mop_floor::SPEC,
    motor::broadcast::STATE_SPEC,
    motor::broadcast::GOAL_SPEC,
];

/// Every coordination operator.
pub static OPERATORS: &[OperatorSpec] = &[
    OperatorSpec {
        name: "sum",
        kind: OperatorKind::Sum,
        class: "cooperative",
        doc: "Weighted vector sum of the members' outputs (no normalisation); the robot clips the total to its maximum speed. The vacuum is on when any member turns it on.",
        source: "paper @1-@3; AuRA vector summation (Arkin 1989)",
    },
    OperatorSpec {
        name: "priority",
        kind: OperatorKind::Priority,
        class: "competitive",
        doc: "The first member (in order) that has an output wins and passes through alone (subsumption-style arbitration).",
        source: "paper section III: assigning priorities to each stream",
    },
    OperatorSpec {
        name: "max",
        kind: OperatorKind::Max,
        class: "competitive",
        doc: "Winner takes all: the member whose weighted vector is longest passes through alone.",
        source: "paper section III: competitive coordination, an n to 1 multiplexer",
    },
    OperatorSpec {
        name: "fsa",
        kind: OperatorKind::Fsa,
        class: "competitive",
        doc: "A finite state automaton: each state runs one member; transitions fire on perceptual triggers of other members. Transitions chain within one cycle (without revisiting a state).",
        source: "paper @4 (the vacuuming task's forage/acquire/vacuum FSA)",
    },
];

pub fn schema(name: &str) -> Option<&'static SchemaSpec> {
    SCHEMAS.iter().find(|s| s.name == name)
}

pub fn schema_of(kind: SchemaKind) -> &'static SchemaSpec {
    SCHEMAS
        .iter()
        .find(|s| s.kind == kind)
        .expect("every kind is registered")
}

pub fn operator(name: &str) -> Option<&'static OperatorSpec> {
    OPERATORS.iter().find(|o| o.name == name)
}

/// The closest of `names` to `wrong`, if it is close enough to be a likely typo.
pub fn suggest<'a>(wrong: &str, names: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    let wrong_norm = wrong.replace('-', "_").to_lowercase();
    names
        .into_iter()
        .map(|n| (edit_distance(&wrong_norm, n), n))
        .filter(|(d, n)| *d <= (n.len() / 3).max(2))
        .min_by_key(|(d, _)| *d)
        .map(|(_, n)| n)
}

fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut cur = vec![i + 1; b.len() + 1];
        for (j, cb) in b.iter().enumerate() {
            cur[j + 1] = (prev[j] + usize::from(ca != *cb))
                .min(prev[j + 1] + 1)
                .min(cur[j] + 1);
        }
        prev = cur;
    }
    prev[b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_default_is_valid_and_names_unique() {
        let mut names = std::collections::HashSet::new();
        for s in SCHEMAS {
            assert!(names.insert(s.name), "duplicate {}", s.name);
            assert_eq!(schema_of(s.kind).name, s.name);
            assert_eq!(s.class == SchemaClass::Perceptual, s.output.is_some());
            for p in s.params {
                p.check(p.default)
                    .unwrap_or_else(|e| panic!("{}.{}: {e}", s.name, p.name));
            }
        }
    }

    #[test]
    fn suggestions() {
        assert_eq!(
            suggest("detect_drt", SCHEMAS.iter().map(|s| s.name)),
            Some("detect_dirt")
        );
        assert_eq!(
            suggest("detect-dirt", SCHEMAS.iter().map(|s| s.name)),
            Some("detect_dirt")
        );
        assert_eq!(suggest("zzzzzz", SCHEMAS.iter().map(|s| s.name)), None);
    }

    #[test]
    fn param_checks() {
        let p = motor::noise::SPEC.param("persistence").unwrap().1;
        assert!(p.check(10.0).is_ok());
        assert!(p.check(2.5).unwrap_err().contains("whole number"));
        assert!(p.check(0.0).unwrap_err().contains("must be in"));
        assert!(p.check(f64::NAN).is_err());
    }
}
