//! HouseExpo plans (Li et al., 2019): one polygon `verts` (metres) bounding the walkable space, its
//! interior walls thin slits cut into it and its doorways gaps in them; rooms as labelled boxes in
//! `room_category`. The world is the polygon's bounding box; what lies outside the polygon is solid,
//! decomposed exactly into trapezoids (vertical slabs between consecutive vertex and crossing
//! abscissae, inside which no two edges cross), by the even-odd rule: so a polygon that crosses itself
//! is repaired to the area it winds round an odd number of times, with no vertex lost. Room boxes are
//! clipped to the floor (Sutherland-Hodgman against each box), their labels mapped to region kinds, one
//! region per distinct box, smaller boxes first (a point's region is the first that contains it, so
//! the rough, overlapping boxes give each point its most specific room).

use super::{read_text, round6, ImportError, Note};
use crate::file::{Region, WorldFile};
use crate::shape::{ring_area, Polygon};
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::Path;

#[derive(Deserialize)]
struct Plan {
    #[serde(default)]
    id: Option<String>,
    verts: Vec<[f64; 2]>,
    #[serde(default)]
    room_category: BTreeMap<String, Vec<[f64; 4]>>,
}

/// HouseExpo's room labels (any case) as the region kinds the bundled behaviors know (others: lower case).
pub fn region_kind(label: &str) -> String {
    let l = label.trim().to_lowercase().replace([' ', '-'], "_");
    match l.as_str() {
        "hallway" | "hall" | "entryway" | "entrance" | "lobby" | "corridor" | "aisle"
        | "stairs" => "hallway".into(),
        "dining_room" | "dining" => "dining_room".into(),
        "kitchen" => "kitchen".into(),
        "living_room" | "family_room" | "lounge" => "living_room".into(),
        "bedroom" | "guest_room" | "child_room" | "master_bedroom" => "bedroom".into(),
        "bathroom" | "toilet" | "bath" | "washroom" | "restroom" => "bathroom".into(),
        _ => l,
    }
}

/// Which kind wins when one box carries several labels: the rooms that need care first.
fn priority(kind: &str) -> usize {
    [
        "dining_room",
        "kitchen",
        "living_room",
        "bedroom",
        "bathroom",
        "hallway",
    ]
    .iter()
    .position(|k| *k == kind)
    .unwrap_or(6)
}

/// Read a HouseExpo JSON plan into a world; `metres_per_unit` sets the scale.
pub fn houseexpo(path: &Path, metres_per_unit: f64) -> Result<super::ros::Imported, ImportError> {
    let src = read_text(path)?;
    let plan: Plan = serde_json::from_str(&src).map_err(|e| {
        let at = line_col_offset(&src, e.line(), e.column());
        let code = if e.is_syntax() || e.is_eof() {
            "M002"
        } else {
            "M003"
        };
        let msg = if code == "M002" {
            format!("not valid JSON: {e}")
        } else {
            format!("not a HouseExpo plan: {e}")
        };
        ImportError::new(code, path, msg)
            .at(&src, at..at + 1)
            .hint("a HouseExpo plan has `verts` ([[x, y], ...] in metres) and `room_category`")
    })?;
    let verts_at = src.find("\"verts\"").map_or(0..0, |i| i..i + 7);
    let mut ring: Vec<[f64; 2]> = Vec::with_capacity(plan.verts.len());
    for v in &plan.verts {
        if !(v[0].is_finite() && v[1].is_finite()) {
            return Err(ImportError::new(
                "M003",
                path,
                "`verts` has a coordinate that is not a finite number".into(),
            )
            .at(&src, verts_at));
        }
        if ring.last() != Some(v) {
            ring.push(*v);
        }
    }
    if ring.len() > 1 && ring.first() == ring.last() {
        ring.pop();
    }
    if ring.len() < 3 {
        return Err(ImportError::new(
            "M003",
            path,
            format!(
                "`verts` has {} distinct points; the floor needs at least three",
                ring.len()
            ),
        )
        .at(&src, verts_at));
    }
    let min_x = ring.iter().map(|p| p[0]).fold(f64::INFINITY, f64::min);
    let min_y = ring.iter().map(|p| p[1]).fold(f64::INFINITY, f64::min);
    let to_units = |p: [f64; 2]| {
        [
            round6((p[0] - min_x) / metres_per_unit),
            round6((p[1] - min_y) / metres_per_unit),
        ]
    };
    let floor: Vec<[f64; 2]> = ring.iter().map(|p| to_units(*p)).collect();
    let fw = floor.iter().map(|p| p[0]).fold(0.0, f64::max);
    let fh = floor.iter().map(|p| p[1]).fold(0.0, f64::max);
    let width = fw.ceil().max(2.0);
    let height = fh.ceil().max(2.0);
    if width > 4096.0 || height > 4096.0 {
        return Err(ImportError::new(
            "M005",
            path,
            format!("the plan is {width} x {height} units; a world is at most 4096 x 4096"),
        )
        .at(&src, verts_at));
    }
    if ring_area(&floor) < 1.0 {
        return Err(ImportError::new(
            "M005",
            path,
            "the floor polygon encloses less than one unit of area".into(),
        )
        .at(&src, verts_at));
    }
    let polygons = outside(&floor, width, height);

    let (regions, notes) = rooms(&plan.room_category, &src, &floor, [width, height], to_units);
    let name = plan
        .id
        .clone()
        .or_else(|| path.file_stem().map(|s| s.to_string_lossy().into_owned()));
    let file = WorldFile::of_polygons(name, width, height, metres_per_unit, polygons, regions);
    let mut provenance = format!(
        "Imported from the HouseExpo plan {} ({} vertices).\nThe world's (0, 0) is the plan's ({min_x}, {min_y}) m; 1 unit = {metres_per_unit} m. Outside the floor is solid.",
        path.display(),
        ring.len()
    );
    provenance.push_str(&Note::header_lines(&notes));
    Ok(super::ros::Imported {
        file,
        provenance,
        notes,
    })
}

/// A distinct room box of a plan: its corners in units, its region's kind, and the first label and
/// box (its index in the label's list, its corners in metres) that gave it, for a warning.
struct RoomBox<'p> {
    units: [f64; 4],
    kind: String,
    label: &'p str,
    index: usize,
    metres: [f64; 4],
}

/// The plan's rooms as regions: one per distinct box, clipped to the `floor` (within the world's `size`),
/// kind by priority, smallest first; and a note, where its label stands in `src`, of each box that gives
/// no region.
fn rooms(
    room_category: &BTreeMap<String, Vec<[f64; 4]>>,
    src: &str,
    floor: &[[f64; 2]],
    size: [f64; 2],
    to_units: impl Fn([f64; 2]) -> [f64; 2],
) -> (Vec<Region>, Vec<Note>) {
    let mut notes = Vec::new();
    let rooms_at = src.find("\"room_category\"").unwrap_or(0);
    let mut note = |label: &str, index: usize, b: &[f64; 4], why: &str| {
        let at = src[rooms_at..]
            .find(&format!("\"{label}\""))
            .map_or(rooms_at, |i| rooms_at + i);
        let (line, column) = super::line_col(src, at);
        notes.push(Note::left_out(
            line,
            column,
            format!(
                "room box {} of `{label}` ({b:?} m) {why}: no region for it",
                index + 1
            ),
        ));
    };
    let mut boxes: Vec<RoomBox> = Vec::new();
    for (label, list) in room_category {
        let kind = region_kind(label);
        for (index, b) in list.iter().enumerate() {
            if !b.iter().all(|v| v.is_finite()) {
                note(
                    label,
                    index,
                    b,
                    "has a coordinate that is not a finite number",
                );
                continue;
            }
            let (lo, hi) = (
                to_units([b[0].min(b[2]), b[1].min(b[3])]),
                to_units([b[0].max(b[2]), b[1].max(b[3])]),
            );
            let units = [lo[0], lo[1], hi[0], hi[1]];
            match boxes.iter_mut().find(|r| r.units == units) {
                Some(r) if priority(&kind) < priority(&r.kind) => r.kind = kind.clone(),
                Some(_) => {}
                None => boxes.push(RoomBox {
                    units,
                    kind: kind.clone(),
                    label,
                    index,
                    metres: *b,
                }),
            }
        }
    }
    let mut clipped: Vec<(f64, Vec<[f64; 2]>, String)> = Vec::new();
    for r in boxes {
        let [x0, y0, x1, y1] = r.units;
        let b = [x0.max(0.0), y0.max(0.0), x1.min(size[0]), y1.min(size[1])];
        let pts: Vec<[f64; 2]> = if b[0] < b[2] && b[1] < b[3] {
            clip_to_box(floor, b)
                .into_iter()
                .map(|p| [round6(p[0]), round6(p[1])])
                .collect()
        } else {
            Vec::new()
        };
        let area = if pts.len() >= 3 { ring_area(&pts) } else { 0.0 };
        let m = r.metres;
        if m[0] == m[2] || m[1] == m[3] {
            note(r.label, r.index, &m, "encloses no area");
        } else if area == 0.0 {
            note(r.label, r.index, &m, "lies outside the floor");
        } else if area < 0.5 {
            let why = format!("covers {area:.2} square units of the floor, less than half a unit");
            note(r.label, r.index, &m, &why);
        } else {
            clipped.push((area, pts, r.kind));
        }
    }
    clipped.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut count: BTreeMap<String, usize> = BTreeMap::new();
    let regions = clipped
        .into_iter()
        .map(|(_, points, kind)| {
            let n = count.entry(kind.clone()).or_insert(0);
            *n += 1;
            Region {
                name: format!("{kind} {n}"),
                kind,
                points,
            }
        })
        .collect();
    (regions, notes)
}

fn line_col_offset(src: &str, line: usize, col: usize) -> usize {
    let start: usize = src
        .split_inclusive('\n')
        .take(line.saturating_sub(1))
        .map(str::len)
        .sum();
    (start + col.saturating_sub(1)).min(src.len().saturating_sub(1))
}

/// The part of `[0, w] x [0, h]` outside `ring` (even-odd), as trapezoids.
pub fn outside(ring: &[[f64; 2]], w: f64, h: f64) -> Vec<Polygon> {
    let n = ring.len();
    let edges: Vec<([f64; 2], [f64; 2])> = (0..n)
        .map(|i| (ring[i], ring[(i + 1) % n]))
        .filter(|(a, b)| a[0] != b[0])
        .map(|(a, b)| if a[0] < b[0] { (a, b) } else { (b, a) })
        .collect();
    let mut xs: Vec<f64> = ring.iter().map(|p| p[0]).chain([0.0, w]).collect();
    // where two edges cross, a slab must end, so that inside a slab the edges keep their order
    for (k, e) in edges.iter().enumerate() {
        for f in &edges[k + 1..] {
            if let Some(x) = crossing_x(*e, *f) {
                xs.push(round6(x));
            }
        }
    }
    xs.sort_by(f64::total_cmp);
    xs.dedup();
    let y_at = |e: &([f64; 2], [f64; 2]), x: f64| {
        let t = (x - e.0[0]) / (e.1[0] - e.0[0]);
        round6(e.0[1] + t * (e.1[1] - e.0[1]))
    };
    let mut out = Vec::new();
    for s in xs.windows(2) {
        let (xa, xb) = (s[0], s[1]);
        if xb - xa < 1e-9 || xa < 0.0 || xb > w {
            continue;
        }
        let xm = 0.5 * (xa + xb);
        let mut cut: Vec<(f64, f64, f64)> = edges
            .iter()
            .filter(|e| e.0[0] <= xa && e.1[0] >= xb)
            .map(|e| {
                let t = (xm - e.0[0]) / (e.1[0] - e.0[0]);
                (e.0[1] + t * (e.1[1] - e.0[1]), y_at(e, xa), y_at(e, xb))
            })
            .collect();
        cut.sort_by(|a, b| a.0.total_cmp(&b.0));
        // bottom, cut 1, cut 2, ..., top: outside is [bottom, c1], [c2, c3], ..., [ck, top]
        let mut bounds = vec![(0.0, 0.0)];
        bounds.extend(cut.iter().map(|c| (c.1, c.2)));
        bounds.push((h, h));
        for pair in bounds.chunks(2) {
            let [(la, lb), (ha, hb)] = [pair[0], pair[pair.len() - 1]];
            if pair.len() < 2 {
                continue;
            }
            let mut pts = vec![[xa, la], [xb, lb], [xb, hb], [xa, ha]];
            pts.dedup();
            if pts.len() >= 3 && (ha - la).max(hb - lb) > 1e-9 && ring_area(&pts) > 1e-9 {
                if pts.len() == 4 && la == lb && ha == hb {
                    out.push(Polygon::from_box(xa, la, xb, ha));
                } else {
                    out.push(Polygon {
                        points: pts,
                        kind: None,
                        fragile: false,
                    });
                }
            }
        }
    }
    out
}

/// Where two edges (each with `a.x < b.x`) cross strictly inside both, if they do.
fn crossing_x(e: ([f64; 2], [f64; 2]), f: ([f64; 2], [f64; 2])) -> Option<f64> {
    let (p, r) = (e.0, [e.1[0] - e.0[0], e.1[1] - e.0[1]]);
    let (q, s) = (f.0, [f.1[0] - f.0[0], f.1[1] - f.0[1]]);
    let den = r[0] * s[1] - r[1] * s[0];
    if den.abs() < 1e-12 {
        return None;
    }
    let qp = [q[0] - p[0], q[1] - p[1]];
    let t = (qp[0] * s[1] - qp[1] * s[0]) / den;
    let u = (qp[0] * r[1] - qp[1] * r[0]) / den;
    (t > 1e-9 && t < 1.0 - 1e-9 && u > 1e-9 && u < 1.0 - 1e-9).then(|| p[0] + t * r[0])
}

/// `ring` clipped to the box `[x0, y0, x1, y1]` (Sutherland-Hodgman: exact for a convex clip region;
/// a non-convex ring may come out joined by zero-width seams, which the even-odd rule ignores).
pub fn clip_to_box(ring: &[[f64; 2]], b: [f64; 4]) -> Vec<[f64; 2]> {
    let mut pts = ring.to_vec();
    // each side: (inside test, intersection with the side's line)
    for side in 0..4 {
        if pts.is_empty() {
            break;
        }
        let inside = |p: &[f64; 2]| match side {
            0 => p[0] >= b[0],
            1 => p[0] <= b[2],
            2 => p[1] >= b[1],
            _ => p[1] <= b[3],
        };
        let cross = |p: [f64; 2], q: [f64; 2]| -> [f64; 2] {
            match side {
                0 | 1 => {
                    let x = if side == 0 { b[0] } else { b[2] };
                    let t = (x - p[0]) / (q[0] - p[0]);
                    [x, p[1] + t * (q[1] - p[1])]
                }
                _ => {
                    let y = if side == 2 { b[1] } else { b[3] };
                    let t = (y - p[1]) / (q[1] - p[1]);
                    [p[0] + t * (q[0] - p[0]), y]
                }
            }
        };
        let input = std::mem::take(&mut pts);
        for i in 0..input.len() {
            let cur = input[i];
            let prev = input[(i + input.len() - 1) % input.len()];
            match (inside(&prev), inside(&cur)) {
                (true, true) => pts.push(cur),
                (true, false) => pts.push(cross(prev, cur)),
                (false, true) => {
                    pts.push(cross(prev, cur));
                    pts.push(cur);
                }
                (false, false) => {}
            }
        }
    }
    pts.dedup();
    pts
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shape::ring_contains;
    use crate::Vec2;

    #[test]
    fn the_outside_of_a_polygon_is_covered_exactly_by_trapezoids() {
        // an L-shaped floor with a slit, and a bow tie that crosses itself
        let shapes: Vec<Vec<[f64; 2]>> = vec![
            vec![
                [0.0, 0.0],
                [10.0, 0.0],
                [10.0, 4.0],
                [5.0, 4.0],
                [5.0, 3.9],
                [9.0, 3.9],
                [9.0, 3.8],
                [4.0, 3.8],
                [4.0, 10.0],
                [0.0, 10.0],
            ],
            vec![[1.0, 1.0], [9.0, 9.0], [9.0, 1.0], [1.0, 9.0]],
            vec![[0.5, 0.2], [7.3, 1.1], [9.6, 8.8], [3.3, 5.5], [0.4, 9.9]],
        ];
        for ring in shapes {
            let solids = outside(&ring, 10.0, 10.0);
            for j in 0..97 {
                for i in 0..97 {
                    let p = Vec2::new(0.0513 + i as f64 * 0.1031, 0.0571 + j as f64 * 0.1029);
                    let n = ring.len();
                    let near_edge = (0..n).any(|k| {
                        let (a, b) = (ring[k], ring[(k + 1) % n]);
                        crate::geometry::segment_dist2(
                            Vec2::new(a[0], a[1]),
                            Vec2::new(b[0], b[1]),
                            p,
                        ) < 1e-8
                    });
                    if near_edge {
                        continue; // on the boundary either answer is right
                    }
                    let inside = ring_contains(&ring, p);
                    let covered = solids.iter().filter(|s| s.contains(p)).count();
                    assert_eq!(covered, usize::from(!inside), "{p:?} in {ring:?}");
                }
            }
        }
    }

    #[test]
    fn clipping_keeps_the_part_of_the_floor_in_the_box() {
        let l = vec![
            [0.0, 0.0],
            [10.0, 0.0],
            [10.0, 4.0],
            [4.0, 4.0],
            [4.0, 10.0],
            [0.0, 10.0],
        ];
        let c = clip_to_box(&l, [2.0, 2.0, 8.0, 8.0]);
        assert!((ring_area(&c) - (36.0 - 16.0)).abs() < 1e-9, "{c:?}");
        assert!(ring_contains(&c, Vec2::new(3.0, 7.0)) && !ring_contains(&c, Vec2::new(6.0, 6.0)));
    }
}
