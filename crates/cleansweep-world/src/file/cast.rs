//! `[[person]]`, `[[pet]]` and `[[clutter]]` in a world file (WORLDS.md, "Actors").

use super::Reader;
use crate::actors::{
    Cast, ClutterSpec, PersonSpec, PetSpec, Species, CAT_RADIUS, CAT_SPEED, DOG_RADIUS, DOG_SPEED,
    PERSON_RADIUS, PERSON_SPEED,
};
use std::ops::Range;
use toml_edit::Table;

/// Where each person was written (their route's span), for the checks against the geometry.
pub(super) type CastSpans = Vec<Option<Range<usize>>>;

/// A positive number no larger than `max` (the default when absent).
fn positive(r: &mut Reader, t: &Table, key: &str, what: &str, default: f64, max: f64) -> f64 {
    match r.number(t, key, what) {
        Some((v, _)) if v > 0.0 && v <= max => v,
        Some((v, span)) => {
            r.err(
                "W003",
                span,
                format!("`{key}` in {what} must be in (0, {max}], got {v}"),
                None,
            );
            default
        }
        None => default,
    }
}

/// `[lo, hi]` with `0 <= lo <= hi` (time units).
fn window(r: &mut Reader, t: &Table, key: &str, what: &str) -> Option<[f64; 2]> {
    let item = t.get(key)?;
    let v = r.numbers(item, key, what, 2, "[lo, hi], two numbers of time units")?;
    if v[0] < 0.0 || v[1] < v[0] || v[1] > 1e9 {
        r.err(
            "W003",
            item.span(),
            format!(
                "`{key}` in {what} must be [lo, hi] with 0 <= lo <= hi, got [{}, {}]",
                v[0], v[1]
            ),
            None,
        );
        return None;
    }
    Some([v[0], v[1]])
}

/// The world file's people, pets and clutter, with each person's route span.
pub(super) fn read(
    r: &mut Reader,
    top: &Table,
    room: &dyn Fn(&[f64; 2]) -> bool,
) -> (Cast, CastSpans) {
    let mut cast = Cast::default();
    let mut spans = Vec::new();
    for (k, t) in r.tables(top, "person") {
        let what = format!("person {}", k + 1);
        r.unknown_keys(t, &["name", "radius", "speed", "route", "pause"], &what);
        let name = r
            .string(t, "name", &what)
            .unwrap_or_else(|| format!("person {}", k + 1));
        let radius = positive(r, t, "radius", &what, PERSON_RADIUS, 5.0);
        let speed = positive(r, t, "speed", &what, PERSON_SPEED, 20.0);
        let pause = window(r, t, "pause", &what).unwrap_or([0.0, 30.0]);
        let Some(item) = t.get("route") else {
            r.err(
                "W004",
                t.span(),
                format!("{what} needs `route`, the waypoints they walk"),
                Some("route = [[2, 2], [30, 20]]".into()),
            );
            continue;
        };
        let Some(route) = r.points(item, "route", &what, 1) else {
            continue;
        };
        if !route.iter().all(room) {
            r.err(
                "W005",
                item.span(),
                format!("{what} has a waypoint outside the room"),
                None,
            );
            continue;
        }
        spans.push(item.span());
        cast.people.push(PersonSpec {
            name,
            radius,
            speed,
            route,
            pause,
        });
    }
    for (k, t) in r.tables(top, "pet") {
        let what = format!("pet {}", k + 1);
        r.unknown_keys(t, &["name", "kind", "radius", "speed"], &what);
        let species = match r.string(t, "kind", &what).as_deref() {
            Some("dog") => Species::Dog,
            Some("cat") => Species::Cat,
            Some(other) => {
                r.err(
                    "W003",
                    t.get("kind").and_then(|i| i.span()),
                    format!("`kind` in {what} must be \"dog\" or \"cat\", got \"{other}\""),
                    None,
                );
                continue;
            }
            None => {
                if t.get("kind").is_none() {
                    r.err(
                        "W004",
                        t.span(),
                        format!("{what} needs `kind`: \"dog\" (follows people, investigates the robot) or \"cat\" (wanders and naps)"),
                        None,
                    );
                }
                continue;
            }
        };
        let (r0, s0) = match species {
            Species::Dog => (DOG_RADIUS, DOG_SPEED),
            Species::Cat => (CAT_RADIUS, CAT_SPEED),
        };
        let name = r
            .string(t, "name", &what)
            .unwrap_or_else(|| format!("{} {}", species.name(), k + 1));
        let radius = positive(r, t, "radius", &what, r0, 5.0);
        let speed = positive(r, t, "speed", &what, s0, 20.0);
        cast.pets.push(PetSpec {
            name,
            species,
            radius,
            speed,
        });
    }
    for (k, t) in r.tables(top, "clutter") {
        let what = format!("clutter {}", k + 1);
        r.unknown_keys(
            t,
            &["kind", "count", "radius", "appear", "stay", "region"],
            &what,
        );
        let kind = r.string(t, "kind", &what).unwrap_or_else(|| "toy".into());
        let count = match r.number(t, "count", &what) {
            Some((v, _)) if (1.0..=10_000.0).contains(&v) && v.fract() == 0.0 => v as u32,
            Some((v, span)) => {
                r.err(
                    "W003",
                    span,
                    format!("`count` in {what} must be a whole number in 1..=10000, got {v}"),
                    None,
                );
                0
            }
            None => 1,
        };
        let radius = positive(r, t, "radius", &what, 0.4, 5.0);
        let appear = window(r, t, "appear", &what).unwrap_or([0.0, 0.0]);
        let stay = window(r, t, "stay", &what);
        let region = r.string(t, "region", &what);
        if count == 0 {
            continue;
        }
        cast.clutter.push(ClutterSpec {
            kind,
            count,
            radius,
            appear,
            stay,
            region,
        });
    }
    (cast, spans)
}
