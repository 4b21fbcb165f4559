//! The registry: one entry for every schema and coordination operator.
//!
//! Each entry (a [`crate::spec`] value declared beside the schema's code) carries its name, the paper's
//! name for it, its parameters (unit, default, range, doc), the percepts it takes and gives, its effects,
//! a doc line and where it comes from. The builder validates against it, `cleansweep schemas` prints it,
//! and the reference docs are generated from it.

use crate::motor;
use crate::perceptual;
pub use crate::spec::*;

/// Every schema, perceptual first.
pub static SCHEMAS: &[SchemaSpec] = &[
    perceptual::find_obstacle::SPEC,
    perceptual::find_people::SPEC,
    perceptual::clock::SPEC,
    perceptual::detect_dirt::SPEC,
    perceptual::over_dirt::SPEC,
    perceptual::detect_current_heading::SPEC,
    perceptual::over_unmopped::SPEC,
    perceptual::hear_team::SPEC,
    perceptual::plan_path::SPEC,
    perceptual::coverage_path::SPEC,
    perceptual::in_region::SPEC,
    perceptual::in_region::AHEAD_SPEC,
    perceptual::fragile_near::SPEC,
    perceptual::battery::LOW_SPEC,
    perceptual::battery::AT_DOCK_SPEC,
    perceptual::battery::DOCK_GOAL_SPEC,
    perceptual::battery::DOCK_TAKEN_SPEC,
    perceptual::battery::DOCK_AWAITED_SPEC,
    motor::avoid_static_obstacle::SPEC,
    motor::avoid_people::SPEC,
    motor::wait::SPEC,
    motor::bounce::SPEC,
    motor::spiral::SPEC,
    motor::wall_follow::SPEC,
    motor::noise::SPEC,
    motor::move_to_goal::SPEC,
    motor::probe::SPEC,
    motor::vacuum_dirt::SPEC,
    motor::null_motor::SPEC,
    motor::mop_floor::SPEC,
    motor::charge::SPEC,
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
    OperatorSpec {
        name: "activation",
        kind: OperatorKind::Activation,
        class: "competitive",
        doc: "Spreading activation: each module runs one member and has preconditions (percepts) and effects. Every cycle true preconditions and goals inject energy, executable modules spread it forward to the modules they enable, the others backward to the modules that would enable them, decay keeps the mean level constant, and the most active executable module acts. Options: state (phi), goal (gamma), mean (pi).",
        source: "paper section III: activation networks; Maes (1989), How to do the right thing",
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

/// The closest of `names` to `wrong`, if it is close enough to be a likely typo (the engine's one
/// "did you mean", shared by every crate; it lives in the world crate, the lowest).
pub use cleansweep_world::suggest;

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
