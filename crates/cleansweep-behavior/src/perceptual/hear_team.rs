//! hear-team: the messages teammates broadcast, as heard on the run's medium (beyond the paper).

use crate::percept::{Heard, PerceptType, PerceptValue, Sensors};
use crate::spec::{Effect, InputSpec, ParamKind, ParamSpec, SchemaClass, SchemaKind, SchemaSpec};

pub const SPEC: SchemaSpec = SchemaSpec {
    name: "hear_team",
    paper_name: "hear-team",
    kind: SchemaKind::HearTeam,
    class: SchemaClass::Perceptual,
    doc: "Reports the latest message heard from each teammate within the last `memory` cycles: its position, whether its vacuum is on, and its claimed dirt cell if it broadcasts goals. As a number: how many teammates were heard.",
    source: "Balch & Arkin 1994; the paper's section VI (\"extended to allow communication\")",
    params: &[ParamSpec { name: "memory", kind: ParamKind::Int, default: 5.0, min: 1.0, max: 1e6, unit: "cycles", doc: "how long a heard message counts" }],
    inputs: &[] as &[InputSpec],
    output: Some(PerceptType::Team),
    effects: &[Effect::Hears],
};

pub fn sense(params: &[f64], s: &Sensors, out: &mut PerceptValue) {
    let memory = params[0] as u64;
    let team = out.team_mut();
    team.clear();
    team.extend(
        s.inbox
            .iter()
            .filter(|m| s.t.saturating_sub(m.heard_at) < memory)
            .map(|m| Heard { ..*m }),
    );
}
