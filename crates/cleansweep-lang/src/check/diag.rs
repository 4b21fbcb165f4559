//! One constructor per diagnostic code of the checker: what each code says, its label and its hint, in
//! one place (the language reference's table of codes and `tests/diagnostics/` follow these).

use crate::ast::Ident;
use crate::diagnostics::{Diagnostic, Span};
use cleansweep_behavior::BuildError;

/// E002: a mistake the checker catches only as it builds (a gain where none is taken, a builder error).
pub(super) fn e002_not_allowed(
    message: impl Into<String>,
    span: Span,
    hint: Option<&str>,
) -> Diagnostic {
    Diagnostic::error("E002", message, span).with_hint_opt(hint.map(str::to_string))
}

/// E002: the builder refused what the checker let through (a checker bug, reported, never a panic).
pub(super) fn e002_internal(e: impl std::fmt::Display, span: Span) -> Diagnostic {
    Diagnostic::error("E002", format!("internal check failed: {e}"), span)
}

/// E101: a name no statement defines.
pub(super) fn e101_undefined(id: &Ident, hint: Option<String>) -> Diagnostic {
    Diagnostic::error(
        "E101",
        format!("`{}` is not defined", id.name),
        id.span.clone(),
    )
    .with_label("not defined in this file")
    .with_hint_opt(hint)
}

/// E102: a name defined twice.
pub(super) fn e102_defined_twice(name: &Ident, first: Span) -> Diagnostic {
    Diagnostic::error(
        "E102",
        format!("`{}` is defined twice", name.name),
        name.span.clone(),
    )
    .with_label("defined again here")
    .with_note(first, "first defined here")
    .with_hint("give each statement its own name")
}

/// E103: statements that refer to each other in a circle.
pub(super) fn e103_cycle(id: &Ident, names: &[String], start: Span) -> Diagnostic {
    Diagnostic::error(
        "E103",
        format!("reference cycle: {}", names.join(" -> ")),
        id.span.clone(),
    )
    .with_label("refers back to a statement that is still being defined")
    .with_note(start, "the cycle starts here")
    .with_hint("an assemblage cannot contain itself; break the cycle")
}

/// E104: a graph nested deeper than the builder allows (through names, so not the parser's E003).
pub(super) fn e104_too_deep(depth: usize, span: Span) -> Diagnostic {
    Diagnostic::error(
        "E104",
        format!(
            "this nests {depth} deep, through the names it uses; at most {} levels are allowed",
            cleansweep_behavior::assemblage::MAX_DEPTH
        ),
        span,
    )
    .with_label(format!("level {depth}"))
    .with_hint(
        "every schema or assemblage used inside another is one level deeper, named or not; a \
         behavior this deep is likely generated: flatten it",
    )
}

/// What the builder refused: E104 for a graph nested too deep (at the start of `span`: the opening
/// bracket or the schema's name), else E002 (a checker bug).
pub(super) fn build_refused(e: BuildError, span: Span) -> Diagnostic {
    match e {
        BuildError::TooDeep { depth, .. } => e104_too_deep(depth, span.start..span.start + 1),
        e => e002_internal(e, span),
    }
}

/// E201: a schema the registry does not have.
pub(super) fn e201_unknown_schema(name: &Ident, hint: String) -> Diagnostic {
    Diagnostic::error(
        "E201",
        format!("unknown schema `{}`", name.name),
        name.span.clone(),
    )
    .with_label("no schema of this name")
    .with_hint(hint)
}

/// E202: a parameter the schema does not have.
pub(super) fn e202_unknown_parameter(schema: &str, key: &Ident, hint: String) -> Diagnostic {
    Diagnostic::error(
        "E202",
        format!("`{schema}` has no parameter `{}`", key.name),
        key.span.clone(),
    )
    .with_label("unknown parameter")
    .with_hint(hint)
}

/// E203: a parameter given twice.
pub(super) fn e203_parameter_twice(key: &Ident, first: Span) -> Diagnostic {
    Diagnostic::error(
        "E203",
        format!("parameter `{}` is given twice", key.name),
        key.span.clone(),
    )
    .with_label("given again here")
    .with_note(first, "first given here")
}

/// E204: a choice parameter given a word that is not one of its choices.
pub(super) fn e204_not_a_choice(
    schema: &str,
    key: &str,
    choices: &[&str],
    got: &Ident,
    hint: Option<String>,
) -> Diagnostic {
    Diagnostic::error(
        "E204",
        format!(
            "`{schema}` parameter `{key}` must be one of {}, got `{}`",
            choices.join(", "),
            got.name
        ),
        got.span.clone(),
    )
    .with_label("not one of the choices")
    .with_hint_opt(hint)
}

/// E204: a parameter given a value of the wrong kind (a word for a number, a number for a switch).
pub(super) fn e204_wrong_kind(
    schema: &str,
    key: &str,
    want: &str,
    got: &str,
    span: Span,
    example: String,
) -> Diagnostic {
    Diagnostic::error(
        "E204",
        format!("`{schema}` parameter `{key}` must be {want}, got {got}"),
        span,
    )
    .with_label(format!("expected {want}"))
    .with_hint(example)
}

/// E205: a parameter out of its range.
pub(super) fn e205_out_of_range(
    schema: &str,
    key: &str,
    why: &str,
    span: Span,
    hint: String,
) -> Diagnostic {
    Diagnostic::error("E205", format!("`{schema}` parameter `{key}` {why}"), span)
        .with_label("out of range")
        .with_hint(hint)
}

/// E206: a coordination operator the registry does not have.
pub(super) fn e206_unknown_operator(id: &Ident, hint: String) -> Diagnostic {
    Diagnostic::error(
        "E206",
        format!("unknown operator `@{}`", id.name),
        id.span.clone(),
    )
    .with_label("no operator of this name")
    .with_hint(hint)
}

/// E301: a perceptual schema where a motor output is needed.
pub(super) fn e301_percept_not_action(message: String, span: Span, hint: &str) -> Diagnostic {
    Diagnostic::error("E301", message, span)
        .with_label("yields a percept, not an action")
        .with_hint(hint)
}

/// E302: a motor output where a schema embeds a perceptual schema.
pub(super) fn e302_action_not_percept(
    what: &str,
    schema: &str,
    takes: &str,
    span: Span,
) -> Diagnostic {
    Diagnostic::error(
        "E302",
        format!("{what} produces a motor output, but `{schema}` embeds a perceptual schema here"),
        span,
    )
    .with_label("a motor output, not a percept")
    .with_hint(format!("`{schema}` takes {takes}"))
}

/// E303: an embedded perceptual schema that reports the wrong kind of percept.
pub(super) fn e303_wrong_percept(
    schema: &str,
    takes: &str,
    what: &str,
    got: &str,
    want: &str,
    span: Span,
    example: String,
) -> Diagnostic {
    Diagnostic::error(
        "E303",
        format!("`{schema}` takes {takes}, but {what} reports {got}"),
        span,
    )
    .with_label(format!("{got}; {want} is needed"))
    .with_hint(format!("write `{example}`"))
}

/// E304: a required embedded perceptual schema left out.
pub(super) fn e304_missing_input(
    schema: &str,
    takes: &str,
    missing: String,
    span: Span,
    example: String,
) -> Diagnostic {
    Diagnostic::error("E304", format!("`{schema}` needs {takes}"), span)
        .with_label(format!("missing {missing}"))
        .with_hint(format!("write `{example}`"))
}

/// E305: more embedded perceptual schemas than the schema takes.
pub(super) fn e305_too_many_inputs(
    schema: &str,
    takes: &str,
    given: usize,
    span: Span,
    example: Option<String>,
) -> Diagnostic {
    Diagnostic::error(
        "E305",
        format!(
            "`{schema}` takes {takes}, but was given {given} input{}",
            if given == 1 { "" } else { "s" }
        ),
        span,
    )
    .with_label("one input too many")
    .with_hint_opt(example.map(|e| format!("write `{e}`")))
}

/// E306: several members and no operator to coordinate them.
pub(super) fn e306_no_operator(members: usize, span: Span) -> Diagnostic {
    Diagnostic::error(
        "E306",
        format!("an assemblage of {members} members needs a coordination operator"),
        span,
    )
    .with_label("no operator")
    .with_hint(
        "name one first: `[@sum ...]`, `[@priority ...]`, `[@max ...]` or `[@fsa ...] { ... }`",
    )
}

/// E307: an assemblage without members.
pub(super) fn e307_empty(span: Span) -> Diagnostic {
    Diagnostic::error("E307", "an empty assemblage", span)
        .with_label("no members")
        .with_hint("an assemblage coordinates one or more members: `[b1]` or `[@sum b1, b2]`")
}

/// E401: an `@fsa` without states (no body, or a body without `state` lines).
pub(super) fn e401_no_states(message: &str, label: &str, hint: &str, span: Span) -> Diagnostic {
    Diagnostic::error("E401", message, span)
        .with_label(label)
        .with_hint(hint)
}

/// E402: no start state.
pub(super) fn e402_no_start(first: &str, span: Span) -> Diagnostic {
    Diagnostic::error("E402", "this `@fsa` has no start state", span)
        .with_label("no state is marked `start`")
        .with_hint(format!(
            "mark the state to begin in: `state {first} = ... start`"
        ))
}

/// E403: more than one start state.
pub(super) fn e403_several_starts(second: Span, first: Span) -> Diagnostic {
    Diagnostic::error("E403", "this `@fsa` has several start states", second)
        .with_label("a second `start`")
        .with_note(first, "the first `start`")
        .with_hint("an FSA starts in exactly one state")
}

/// E404: a transition naming a state the FSA does not have.
pub(super) fn e404_unknown_state(s: &Ident, hint: String) -> Diagnostic {
    Diagnostic::error(
        "E404",
        format!("no state `{}` in this `@fsa`", s.name),
        s.span.clone(),
    )
    .with_label("unknown state")
    .with_hint(hint)
}

/// E405: a state no transition leads to.
pub(super) fn e405_unreachable(state: &str, start: &str, span: Span) -> Diagnostic {
    Diagnostic::error(
        "E405",
        format!("state `{state}` is unreachable from the start state `{start}`"),
        span,
    )
    .with_label("no transition leads here")
    .with_hint(format!(
        "add a transition such as `{start} -> {state} when ...`, or remove the state"
    ))
}

/// E406: a condition naming something that yields no percept.
pub(super) fn e406_no_percept(id: &Ident, what: &str) -> Diagnostic {
    Diagnostic::error("E406", format!("the condition uses `{}`, which yields no percept", id.name), id.span.clone())
        .with_label(format!("{what} produces only motor output"))
        .with_hint("conditions test percepts: a perceptual schema, or a `null_motor(...)` assemblage such as `A_dd = [null_motor(detect_dirt())]`")
}

/// E407: a state or module running something that is not a member of its operator (`@fsa`, `@activation`).
pub(super) fn e407_not_a_member_of(
    kind: &str,
    name: &str,
    op: &str,
    member: &Ident,
    hint: String,
) -> Diagnostic {
    Diagnostic::error(
        "E407",
        format!(
            "{kind} `{name}` runs `{}`, which is not a member of this `{op}`",
            member.name
        ),
        member.span.clone(),
    )
    .with_label(format!("not among the members in `[{op} ...]`"))
    .with_hint(hint)
}

/// E408: a state defined twice.
pub(super) fn e408_state_twice(name: &Ident, first: Span) -> Diagnostic {
    e408_twice("state", name, first)
}

/// E408: a state or module defined twice.
pub(super) fn e408_twice(kind: &str, name: &Ident, first: Span) -> Diagnostic {
    Diagnostic::error(
        "E408",
        format!("{kind} `{}` is defined twice", name.name),
        name.span.clone(),
    )
    .with_label("defined again here")
    .with_note(first, "first defined here")
}

/// E409: a body of states on an assemblage that is not an `@fsa`.
pub(super) fn e409_body_without_fsa(span: Span, hint: Option<String>) -> Diagnostic {
    Diagnostic::error(
        "E409",
        "only an `@fsa` or `@activation` assemblage has a body",
        span,
    )
    .with_label("a body of states or modules")
    .with_hint_opt(hint)
}

/// E410: more states than an FSA may have.
pub(super) fn e410_too_many_states(states: usize, max: usize, span: Span) -> Diagnostic {
    Diagnostic::error(
        "E410",
        format!("this `@fsa` has {states} states; at most {max} are allowed"),
        span,
    )
    .with_label(format!("state number {}", max + 1))
    .with_hint("split the behavior into nested FSAs: a state may run an `@fsa` of its own")
}

/// E411: an `@activation` without modules (no body, or a body without `module` lines).
pub(super) fn e411_no_modules(span: Span) -> Diagnostic {
    Diagnostic::error("E411", "this `@activation` declares no modules", span)
        .with_label("no `module NAME = MEMBER` lines")
        .with_hint("declare each module with its preconditions and effects: `module acquire = A_a when A_dd adds A_od`")
}

/// E412: an item that belongs to the other kind of body (a state in an `@activation`, a module in an `@fsa`).
pub(super) fn e412_wrong_item(message: &str, span: Span, hint: &str) -> Diagnostic {
    Diagnostic::error("E412", message, span)
        .with_label("not part of this kind of body")
        .with_hint(hint)
}

/// E413: `or` in a module's precondition.
pub(super) fn e413_or_in_precondition(span: Span) -> Diagnostic {
    Diagnostic::error(
        "E413",
        "a module's precondition cannot use `or`",
        span,
    )
    .with_label("an `or` here")
    .with_hint("preconditions are a list joined by `and`; for either-or, declare two modules that run the same member")
}

/// E414: an effect naming neither a percept nor a goal.
pub(super) fn e414_no_such_proposition(id: &Ident, hint: String) -> Diagnostic {
    Diagnostic::error(
        "E414",
        format!(
            "`{}` is neither a percept nor a goal of this network",
            id.name
        ),
        id.span.clone(),
    )
    .with_label("not defined, and not a `goal`")
    .with_hint(hint)
}

/// E415: an activation network without a goal, or with a goal no module achieves.
pub(super) fn e415_goal(message: &str, span: Span, hint: &str) -> Diagnostic {
    Diagnostic::error("E415", message, span)
        .with_label("goal energy has nowhere to go")
        .with_hint(hint)
}

/// E501: a file with nothing to run.
pub(super) fn e501_nothing_to_run(span: Span) -> Diagnostic {
    Diagnostic::error("E501", "nothing to run: the file defines no assemblage", span)
        .with_hint("the robot runs the assemblage named `main`, or else the last one defined, e.g. `main = [@sum b1, b2]`")
}
