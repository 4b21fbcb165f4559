//! What a registry entry is: the description of a schema (name, the paper's name, parameters with
//! units, defaults and ranges, the percepts it takes and gives, its effects, doc and source) and of a
//! coordination operator. A leaf module: each schema's file declares its entry with these types, and
//! [`crate::registry`] lists the entries.

use crate::percept::PerceptType;
use serde::Serialize;

/// The schema implementations, one per registry entry.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SchemaKind {
    FindObstacle,
    FindPeople,
    Clock,
    DetectDirt,
    PlanPath,
    CoveragePath,
    OverDirt,
    DetectCurrentHeading,
    OverUnmopped,
    HearTeam,
    InRegion,
    RegionAhead,
    FragileNear,
    BatteryLow,
    AtDock,
    DockGoal,
    DockTaken,
    DockAwaited,
    Charge,
    AvoidStaticObstacle,
    AvoidPeople,
    Wait,
    Bounce,
    Spiral,
    WallFollow,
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
    /// Charges the battery while the robot is at the dock.
    Charge,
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
    Activation,
}

#[derive(Clone, Copy, Debug, Serialize)]
pub struct OperatorSpec {
    pub name: &'static str,
    pub kind: OperatorKind,
    pub class: &'static str,
    pub doc: &'static str,
    pub source: &'static str,
}
