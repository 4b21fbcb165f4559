//! The world file (WORLDS.md, TOML, `format = 1`): size, thick walls, solid circles, boxes and
//! polygons, regions and starts, read with every problem found at once, each with the byte span of
//! what is wrong (the caller turns spans into `path:line:column` and renders them).
//!
//! ```
//! let w = cleansweep_world::file::parse("format = 1\nwidth = 12\nheight = 8\n[[wall]]\npoints = [[6, 0], [6, 3]]\n").unwrap();
//! assert_eq!(w.world().unwrap().walls().len(), 1);
//! ```

mod cast;

use crate::actors::Cast;
use crate::generate::RoomSpec;
pub use crate::shape::Region;
use crate::shape::{Polygon, Wall};
use crate::{suggest, Circle, SolidInfo, Vec2, World, WorldError};
use std::ops::Range;
use toml_edit::{Document, Item, Table, Value};

/// One problem in a world file: where, what, and how to fix it.
#[derive(Clone, Debug, PartialEq)]
pub struct FileError {
    pub code: &'static str,
    pub span: Range<usize>,
    pub message: String,
    pub hint: Option<String>,
}

/// Every code a world file error can have, with its meaning.
pub const CODES: &[(&str, &str)] = &[
    ("W001", "not valid TOML"),
    ("W002", "unknown key or table"),
    ("W003", "a value of the wrong type or out of range"),
    ("W004", "a required key is missing"),
    (
        "W005",
        "the geometry is invalid (outside the room, too few points, a start inside a solid or on another)",
    ),
    (
        "W006",
        "not a world.json (a run directory's record of its world)",
    ),
];

/// A start position from the file (`heading` in radians, when given).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Start {
    pub at: Vec2,
    pub heading: Option<f64>,
}

/// What a world file describes.
#[derive(Clone, Debug, PartialEq)]
pub struct WorldFile {
    pub name: Option<String>,
    pub width: f64,
    pub height: f64,
    pub metres_per_unit: f64,
    pub seconds_per_time_unit: f64,
    pub circles: Vec<Circle>,
    /// What each circle is (`kind`, `fragile`), one per circle.
    pub circle_info: Vec<SolidInfo>,
    pub walls: Vec<Wall>,
    pub polygons: Vec<Polygon>,
    pub regions: Vec<Region>,
    pub starts: Vec<Start>,
    /// `[dock]`: where a robot recharges.
    pub dock: Option<Vec2>,
    /// `[generate]`: circles drawn from each run's seed like the paper's room, added where they fit.
    pub generate: Option<RoomSpec>,
    /// `[[person]]`, `[[pet]]`, `[[clutter]]`: the household's cast.
    pub cast: Cast,
}

impl WorldFile {
    /// An empty room of this size and scale (the default time unit), with only the given solid polygons and
    /// regions: what the importers make.
    pub fn of_polygons(
        name: Option<String>,
        width: f64,
        height: f64,
        metres_per_unit: f64,
        polygons: Vec<Polygon>,
        regions: Vec<Region>,
    ) -> WorldFile {
        WorldFile {
            name,
            width,
            height,
            metres_per_unit,
            seconds_per_time_unit: metres_per_unit / 0.3,
            circles: Vec::new(),
            circle_info: Vec::new(),
            walls: Vec::new(),
            polygons,
            regions,
            starts: Vec::new(),
            dock: None,
            generate: None,
            cast: Cast::default(),
        }
    }

    /// The world of a run with `seed`: [`WorldFile::world`] plus, with `[generate]`, the seed's circles.
    pub fn world_for_seed(&self, seed: u64) -> Result<World, WorldError> {
        let base = self.world()?;
        match &self.generate {
            None => Ok(base),
            Some(spec) => crate::generate::fill(&base, spec, seed, &self.start_points()),
        }
    }

    /// Where the file's `[[start]]`s put robots.
    pub fn start_points(&self) -> Vec<Vec2> {
        self.starts.iter().map(|s| s.at).collect()
    }

    /// Whether every robot position is reachable from every other by construction (only generated
    /// circles, no walls, polygons or fixed circles: see [`crate::generate`]).
    pub fn connected_by_construction(&self) -> bool {
        self.generate.is_some()
            && self.circles.is_empty()
            && self.walls.is_empty()
            && self.polygons.is_empty()
    }

    /// The fixed world it describes (without `[generate]`'s circles), checked and indexed.
    pub fn world(&self) -> Result<World, WorldError> {
        World::with_solids(
            self.width,
            self.height,
            self.circles.clone(),
            self.walls.clone(),
            self.polygons.clone(),
        )
        .and_then(|w| {
            w.with_circle_info(self.circle_info.clone())?
                .with_regions(self.regions.clone())
                .with_units(self.metres_per_unit, self.seconds_per_time_unit)?
                .with_dock(self.dock)?
                .with_cast(self.cast.clone())
        })
    }
}

const TOP: &[&str] = &[
    "format",
    "name",
    "width",
    "height",
    "metres_per_unit",
    "seconds_per_time_unit",
    "wall",
    "obstacle",
    "region",
    "start",
    "generate",
    "dock",
    "person",
    "pet",
    "clutter",
];

struct Reader {
    errors: Vec<FileError>,
    whole: Range<usize>,
}

impl Reader {
    fn err(
        &mut self,
        code: &'static str,
        span: Option<Range<usize>>,
        message: String,
        hint: Option<String>,
    ) {
        let span = span.unwrap_or_else(|| self.whole.clone());
        self.errors.push(FileError {
            code,
            span,
            message,
            hint,
        });
    }

    /// The keys of `t` that are not in `known` are errors, with a "did you mean".
    fn unknown_keys(&mut self, t: &Table, known: &[&str], what: &str) {
        for (k, _) in t.iter() {
            if !known.contains(&k) {
                let span = t.key(k).and_then(|key| key.span());
                let hint = suggest(k, known.iter().copied())
                    .map(|s| format!("did you mean `{s}`?"))
                    .or_else(|| Some(format!("{what} takes {}", known.join(", "))));
                self.err("W002", span, format!("unknown key `{k}` in {what}"), hint);
            }
        }
    }

    fn number(&mut self, t: &Table, key: &str, what: &str) -> Option<(f64, Option<Range<usize>>)> {
        let item = t.get(key)?;
        let span = item.span();
        match item.as_value() {
            Some(Value::Integer(i)) => Some((*i.value() as f64, span)),
            Some(Value::Float(f)) if f.value().is_finite() => Some((*f.value(), span)),
            _ => {
                self.err(
                    "W003",
                    span,
                    format!("`{key}` in {what} must be a number"),
                    None,
                );
                None
            }
        }
    }

    fn required_number(
        &mut self,
        t: &Table,
        key: &str,
        what: &str,
        table_span: Option<Range<usize>>,
    ) -> Option<(f64, Option<Range<usize>>)> {
        if t.get(key).is_none() {
            self.err("W004", table_span, format!("{what} needs `{key}`"), None);
            return None;
        }
        self.number(t, key, what)
    }

    fn string(&mut self, t: &Table, key: &str, what: &str) -> Option<String> {
        let item = t.get(key)?;
        match item.as_str() {
            Some(s) => Some(s.to_string()),
            None => {
                self.err(
                    "W003",
                    item.span(),
                    format!("`{key}` in {what} must be a string"),
                    None,
                );
                None
            }
        }
    }

    fn boolean(&mut self, t: &Table, key: &str, what: &str) -> Option<bool> {
        let item = t.get(key)?;
        match item.as_bool() {
            Some(b) => Some(b),
            None => {
                self.err(
                    "W003",
                    item.span(),
                    format!("`{key}` in {what} must be true or false"),
                    None,
                );
                None
            }
        }
    }

    /// A list of `[x, y]` points.
    fn points(&mut self, item: &Item, key: &str, what: &str, min: usize) -> Option<Vec<[f64; 2]>> {
        let span = item.span();
        let Some(arr) = item.as_array() else {
            self.err(
                "W003",
                span,
                format!("`{key}` in {what} must be a list of [x, y] points"),
                Some(format!("{key} = [[1, 2], [3, 4]]")),
            );
            return None;
        };
        let mut out = Vec::new();
        for v in arr.iter() {
            match v
                .as_array()
                .map(|p| p.iter().map(num).collect::<Option<Vec<f64>>>())
            {
                Some(Some(p)) if p.len() == 2 => out.push([p[0], p[1]]),
                _ => {
                    self.err(
                        "W003",
                        v.span(),
                        format!("a point of `{key}` in {what} must be [x, y], two numbers"),
                        None,
                    );
                    return None;
                }
            }
        }
        if out.len() < min {
            self.err(
                "W005",
                span,
                format!(
                    "`{key}` in {what} has {} point(s); it needs at least {min}",
                    out.len()
                ),
                None,
            );
            return None;
        }
        Some(out)
    }

    /// `[a, b, ...]`: exactly `n` numbers.
    fn numbers(
        &mut self,
        item: &Item,
        key: &str,
        what: &str,
        n: usize,
        form: &str,
    ) -> Option<Vec<f64>> {
        let got = item
            .as_array()
            .map(|a| a.iter().map(num).collect::<Option<Vec<f64>>>());
        match got {
            Some(Some(v)) if v.len() == n => Some(v),
            _ => {
                self.err(
                    "W003",
                    item.span(),
                    format!("`{key}` in {what} must be {form}"),
                    None,
                );
                None
            }
        }
    }

    fn tables<'t>(&mut self, doc: &'t Table, key: &str) -> Vec<(usize, &'t Table)> {
        match doc.get(key) {
            None => Vec::new(),
            Some(Item::ArrayOfTables(a)) => a.iter().enumerate().collect(),
            Some(other) => {
                self.err(
                    "W003",
                    other.span(),
                    format!("`{key}` must be a list of tables: [[{key}]]"),
                    Some(format!("write each one as [[{key}]] followed by its keys")),
                );
                Vec::new()
            }
        }
    }
}

fn num(v: &Value) -> Option<f64> {
    match v {
        Value::Integer(i) => Some(*i.value() as f64),
        Value::Float(f) if f.value().is_finite() => Some(*f.value()),
        _ => None,
    }
}

/// Read a world file. Every problem is reported, not only the first.
pub fn parse(src: &str) -> Result<WorldFile, Vec<FileError>> {
    let doc = match Document::parse(src) {
        Ok(d) => d,
        Err(e) => {
            return Err(vec![FileError {
                code: "W001",
                span: e.span().unwrap_or(0..0),
                message: format!("not valid TOML: {}", e.message()),
                hint: None,
            }])
        }
    };
    let mut r = Reader {
        errors: Vec::new(),
        whole: 0..src.len().min(1),
    };
    let top = doc.as_table();
    r.unknown_keys(top, TOP, "the world file");
    match top.get("format") {
        None => r.err(
            "W004",
            Some(0..0),
            "the world file needs `format = 1` (the version of this format)".into(),
            Some("add `format = 1` as the first line".into()),
        ),
        Some(item) if item.as_integer() == Some(1) => {}
        Some(item) => r.err(
            "W003",
            item.span(),
            "`format` must be 1 (the only version so far)".into(),
            None,
        ),
    }
    let name = r.string(top, "name", "the world file");
    let size = |r: &mut Reader, key: &str| -> f64 {
        match r.required_number(top, key, "the world file", Some(0..0)) {
            Some((v, span)) => {
                if !(2.0..=4096.0).contains(&v) || v.fract() != 0.0 {
                    r.err(
                        "W003",
                        span,
                        format!("`{key}` must be a whole number of units in 2..=4096, got {v}"),
                        None,
                    );
                    0.0
                } else {
                    v
                }
            }
            None => 0.0,
        }
    };
    let width = size(&mut r, "width");
    let height = size(&mut r, "height");
    let metres_per_unit = match r.number(top, "metres_per_unit", "the world file") {
        Some((v, _)) if v > 0.0 => v,
        Some((v, span)) => {
            r.err(
                "W003",
                span,
                format!("`metres_per_unit` must be positive, got {v}"),
                None,
            );
            0.34
        }
        None => 0.34,
    };
    let seconds_per_time_unit = match r.number(top, "seconds_per_time_unit", "the world file") {
        Some((v, _)) if v > 0.0 => v,
        Some((v, span)) => {
            r.err(
                "W003",
                span,
                format!("`seconds_per_time_unit` must be positive, got {v}"),
                None,
            );
            metres_per_unit / 0.3
        }
        None => metres_per_unit / 0.3,
    };
    let room = |p: &[f64; 2]| (0.0..=width).contains(&p[0]) && (0.0..=height).contains(&p[1]);
    let sized = width > 0.0 && height > 0.0;

    let mut walls = Vec::new();
    for (k, t) in r.tables(top, "wall") {
        let what = format!("wall {}", k + 1);
        r.unknown_keys(t, &["points", "thickness"], &what);
        let thickness = match r.number(t, "thickness", &what) {
            Some((v, _)) if v > 0.0 && v <= 10.0 => v,
            Some((v, span)) => {
                r.err(
                    "W003",
                    span,
                    format!("`thickness` in {what} must be in (0, 10] units, got {v}"),
                    None,
                );
                continue;
            }
            None if t.get("thickness").is_some() => continue,
            None => 0.3,
        };
        let Some(item) = t.get("points") else {
            r.err(
                "W004",
                t.span(),
                format!("{what} needs `points`, a polyline"),
                Some("points = [[0, 5], [10, 5]]".into()),
            );
            continue;
        };
        if let Some(points) = r.points(item, "points", &what, 2) {
            if sized && !points.iter().all(room) {
                r.err(
                    "W005",
                    item.span(),
                    format!("{what} has a point outside the room [0, {width}] x [0, {height}]"),
                    None,
                );
                continue;
            }
            walls.push(Wall { points, thickness });
        }
    }

    let mut circles = Vec::new();
    let mut circle_info = Vec::new();
    let mut polygons = Vec::new();
    for (k, t) in r.tables(top, "obstacle") {
        let what = format!("obstacle {}", k + 1);
        r.unknown_keys(t, &["circle", "box", "polygon", "kind", "fragile"], &what);
        let kind = r.string(t, "kind", &what);
        let fragile = r.boolean(t, "fragile", &what).unwrap_or(false);
        let shapes: Vec<&str> = ["circle", "box", "polygon"]
            .into_iter()
            .filter(|s| t.get(s).is_some())
            .collect();
        if shapes.len() != 1 {
            r.err("W004", t.span(), format!("{what} needs exactly one of circle = [x, y, r], box = [x0, y0, x1, y1] or polygon = [[x, y], ...]; it has {}", if shapes.is_empty() { "none".to_string() } else { shapes.join(" and ") }), None);
            continue;
        }
        let item = t.get(shapes[0]).expect("present");
        match shapes[0] {
            "circle" => {
                if let Some(v) = r.numbers(item, "circle", &what, 3, "[x, y, r], three numbers") {
                    if v[2] <= 0.0 || (sized && !room(&[v[0], v[1]])) {
                        r.err("W005", item.span(), format!("{what}: a circle needs a positive radius and its centre in the room"), None);
                        continue;
                    }
                    circles.push(Circle {
                        x: v[0],
                        y: v[1],
                        r: v[2],
                    });
                    circle_info.push(SolidInfo { kind, fragile });
                }
            }
            "box" => {
                if let Some(v) = r.numbers(item, "box", &what, 4, "[x0, y0, x1, y1], four numbers")
                {
                    if v[0] >= v[2]
                        || v[1] >= v[3]
                        || (sized && !(room(&[v[0], v[1]]) && room(&[v[2], v[3]])))
                    {
                        r.err(
                            "W005",
                            item.span(),
                            format!("{what}: a box needs x0 < x1 and y0 < y1, inside the room"),
                            None,
                        );
                        continue;
                    }
                    let mut p = Polygon::from_box(v[0], v[1], v[2], v[3]);
                    p.kind = kind;
                    p.fragile = fragile;
                    polygons.push(p);
                }
            }
            _ => {
                if let Some(points) = r.points(item, "polygon", &what, 3) {
                    if sized && !points.iter().all(room) {
                        r.err(
                            "W005",
                            item.span(),
                            format!("{what} has a point outside the room"),
                            None,
                        );
                        continue;
                    }
                    polygons.push(Polygon {
                        points,
                        kind,
                        fragile,
                    });
                }
            }
        }
    }

    let mut regions = Vec::new();
    for (k, t) in r.tables(top, "region") {
        let what = format!("region {}", k + 1);
        r.unknown_keys(t, &["name", "kind", "box", "polygon"], &what);
        let name = r
            .string(t, "name", &what)
            .unwrap_or_else(|| format!("region {}", k + 1));
        let Some(kind) = r.string(t, "kind", &what) else {
            if t.get("kind").is_none() {
                r.err("W004", t.span(), format!("{what} needs `kind` (hallway, dining_room, kitchen, living_room, bedroom, bathroom, ...)"), None);
            }
            continue;
        };
        let points = match (t.get("box"), t.get("polygon")) {
            (Some(b), None) => r
                .numbers(b, "box", &what, 4, "[x0, y0, x1, y1], four numbers")
                .map(|v| Polygon::from_box(v[0], v[1], v[2], v[3]).points),
            (None, Some(p)) => r.points(p, "polygon", &what, 3),
            _ => {
                r.err("W004", t.span(), format!("{what} needs exactly one of box = [x0, y0, x1, y1] or polygon = [[x, y], ...]"), None);
                None
            }
        };
        if let Some(points) = points {
            if regions.iter().any(|r: &Region| r.name == name) {
                r.err(
                    "W005",
                    t.get("name").and_then(|i| i.span()).or(t.span()),
                    format!("{what}: another region is already named `{name}`"),
                    Some("give each region its own name".into()),
                );
                continue;
            }
            regions.push(Region { name, kind, points });
        }
    }

    let mut starts = Vec::new();
    for (k, t) in r.tables(top, "start") {
        let what = format!("start {}", k + 1);
        r.unknown_keys(t, &["x", "y", "heading"], &what);
        let x = r.required_number(t, "x", &what, t.span());
        let y = r.required_number(t, "y", &what, t.span());
        let heading = r.number(t, "heading", &what).map(|(v, _)| v);
        if let (Some((x, span)), Some((y, _))) = (x, y) {
            if sized && !room(&[x, y]) {
                r.err(
                    "W005",
                    span,
                    format!(
                        "{what} at ({x}, {y}) is outside the room [0, {width}] x [0, {height}]"
                    ),
                    None,
                );
                continue;
            }
            starts.push((
                Start {
                    at: Vec2::new(x, y),
                    heading,
                },
                span,
                what,
            ));
        }
    }

    let generate = top.get("generate").and_then(|item| {
        let what = "[generate]";
        let Some(t) = item.as_table() else {
            r.err(
                "W003",
                item.span(),
                "`generate` must be a table: [generate] with coverage, r_min, r_max, min_gap"
                    .into(),
                None,
            );
            return None;
        };
        r.unknown_keys(t, &["coverage", "r_min", "r_max", "min_gap"], what);
        let mut spec = RoomSpec {
            width,
            height,
            ..RoomSpec::paper()
        };
        let mut ok = true;
        let fields: [(&str, &mut f64, f64, f64, &str); 4] = [
            (
                "coverage",
                &mut spec.coverage,
                0.0,
                0.45,
                "a fraction of the room's area in [0, 0.45]",
            ),
            (
                "r_min",
                &mut spec.r_min,
                0.05,
                50.0,
                "a radius in [0.05, 50] units",
            ),
            (
                "r_max",
                &mut spec.r_max,
                0.05,
                50.0,
                "a radius in [0.05, 50] units",
            ),
            (
                "min_gap",
                &mut spec.min_gap,
                1.05,
                50.0,
                "a gap wider than the robot, in [1.05, 50] units",
            ),
        ];
        for (key, slot, lo, hi, what_range) in fields {
            if let Some((v, span)) = r.number(t, key, what) {
                if (lo..=hi).contains(&v) {
                    *slot = v;
                } else {
                    r.err(
                        "W003",
                        span,
                        format!("`{key}` in [generate] must be {what_range}, got {v}"),
                        None,
                    );
                    ok = false;
                }
            } else if t.get(key).is_some() {
                ok = false;
            }
        }
        if ok && spec.r_max < spec.r_min {
            r.err(
                "W003",
                t.get("r_max").and_then(|i| i.span()).or(item.span()),
                format!(
                    "[generate] needs r_min <= r_max, got {} > {}",
                    spec.r_min, spec.r_max
                ),
                None,
            );
            ok = false;
        }
        ok.then_some(spec)
    });

    let before_dock = r.errors.len();
    let dock = top.get("dock").and_then(|item| {
        let what = "[dock]";
        let Some(t) = item.as_table() else {
            r.err(
                "W003",
                item.span(),
                "`dock` must be a table: [dock] with x and y".into(),
                None,
            );
            return None;
        };
        r.unknown_keys(t, &["x", "y"], what);
        let x = r.required_number(t, "x", what, t.span());
        let y = r.required_number(t, "y", what, t.span());
        match (x, y) {
            (Some((x, span)), Some((y, _))) => {
                if sized && !room(&[x, y]) {
                    r.err(
                        "W005",
                        span,
                        format!("the dock at ({x}, {y}) is outside the room"),
                        None,
                    );
                    None
                } else {
                    Some((Vec2::new(x, y), span))
                }
            }
            _ => None,
        }
    });

    // (the dock's own mistakes leave the rest to be checked whole: the world is built without it)
    let after_dock = r.errors.len();
    let (cast, person_spans) = cast::read(&mut r, top, &room);

    let file = WorldFile {
        cast,
        dock: dock.as_ref().map(|d| d.0),
        generate,
        name,
        width,
        height,
        metres_per_unit,
        seconds_per_time_unit,
        circles,
        circle_info,
        walls,
        polygons,
        regions,
        starts: starts.iter().map(|(s, _, _)| *s).collect(),
    };
    // the geometry as a whole: a world that builds, starts where a robot fits
    if before_dock == 0 && r.errors.len() == after_dock {
        // the dock is checked apart below, where its span is known
        let without_dock = WorldFile {
            dock: None,
            cast: Cast::default(),
            ..file.clone()
        };
        match without_dock.world() {
            Err(e) => r.err("W005", Some(0..0), e.to_string(), None),
            Ok(w) => {
                if let Some(spec) = &file.generate {
                    // around the dock and the people's waypoints too, where those are sound (their own
                    // errors are reported below)
                    let full = file.world().unwrap_or_else(|_| w.clone());
                    if let Err(e) = crate::generate::fill(&full, spec, 0, &file.start_points()) {
                        let span = top.get("generate").and_then(|i| i.span());
                        r.err(
                            "W005",
                            span,
                            format!("[generate]: {e} around the fixed solids, clear of the starts, the dock and the people's waypoints"),
                            Some("lower `coverage`, or make room".into()),
                        );
                    }
                }
                if let Some((at, span)) = &dock {
                    if !w.robot_fits(*at, 0.0) {
                        r.err("W005", span.clone(), format!("the dock at ({}, {}) is inside a solid, a wall or the room's edge: a robot of radius {} does not fit there", at.x, at.y, w.robot_radius()), None);
                    }
                }
                // two robots may not start overlapping (what a run with as many robots refuses)
                let apart = 2.0 * w.robot_radius();
                for (k, (s, span, what)) in starts.iter().enumerate() {
                    if !w.robot_fits(s.at, 0.0) {
                        r.err("W005", span.clone(), format!("{what} at ({}, {}) is inside a solid, a wall or the room's edge: a robot of radius {} does not fit there", s.at.x, s.at.y, w.robot_radius()), None);
                    }
                    if let Some((q, _, other)) = starts[..k]
                        .iter()
                        .find(|(q, _, _)| (q.at - s.at).norm() < apart)
                    {
                        r.err("W005", span.clone(), format!("{what} at ({}, {}) overlaps {other} at ({}, {}): two robots of radius {} start at least {apart} apart, centre to centre", s.at.x, s.at.y, q.at.x, q.at.y, w.robot_radius()), Some("move one of them".into()));
                    }
                }
                let w = w.with_regions(file.regions.clone());
                for (who, why) in w.cast_problems(&file.cast) {
                    // "person k (...)" or "clutter k": point at that table
                    let k: usize = who
                        .split_whitespace()
                        .nth(1)
                        .and_then(|n| n.parse().ok())
                        .unwrap_or(1);
                    let span = if who.starts_with("person") {
                        person_spans.get(k - 1).cloned().flatten()
                    } else {
                        top.get("clutter")
                            .and_then(|i| i.as_array_of_tables())
                            .and_then(|a| a.get(k - 1))
                            .and_then(|t| t.span())
                    };
                    r.err("W005", span, format!("{who}: {why}"), None);
                }
            }
        }
    }
    if r.errors.is_empty() {
        Ok(file)
    } else {
        r.errors.sort_by_key(|e| (e.span.start, e.span.end));
        Err(r.errors)
    }
}

/// The world file text of `f` (format 1), with `comment` as `#` lines at the top: what an importer
/// writes. Reading the text back gives `f` again ([`parse`]); numbers are written in their shortest form
/// that reads back to the same value.
pub fn write(f: &WorldFile, comment: &str) -> String {
    use std::fmt::Write;
    let pts = |ps: &[[f64; 2]]| {
        let items: Vec<String> = ps.iter().map(|p| format!("[{}, {}]", p[0], p[1])).collect();
        format!("[{}]", items.join(", "))
    };
    // a JSON string is a TOML basic string (the same escapes)
    let quote = |s: &str| serde_json::to_string(s).expect("a string serialises");
    let mut out = String::new();
    for line in comment.lines() {
        let _ = writeln!(out, "# {line}");
    }
    let _ = writeln!(out, "format = 1");
    if let Some(n) = &f.name {
        let _ = writeln!(out, "name = {}", quote(n));
    }
    let _ = writeln!(out, "width = {}\nheight = {}", f.width, f.height);
    let _ = writeln!(
        out,
        "metres_per_unit = {}\nseconds_per_time_unit = {}",
        f.metres_per_unit, f.seconds_per_time_unit
    );
    for w in &f.walls {
        let _ = writeln!(
            out,
            "\n[[wall]]\npoints = {}\nthickness = {}",
            pts(&w.points),
            w.thickness
        );
    }
    let meta = |out: &mut String, kind: &Option<String>, fragile: bool| {
        if let Some(k) = kind {
            let _ = writeln!(out, "kind = {}", quote(k));
        }
        if fragile {
            let _ = writeln!(out, "fragile = true");
        }
    };
    for (k, c) in f.circles.iter().enumerate() {
        let _ = writeln!(out, "\n[[obstacle]]\ncircle = [{}, {}, {}]", c.x, c.y, c.r);
        if let Some(i) = f.circle_info.get(k) {
            meta(&mut out, &i.kind, i.fragile);
        }
    }
    for p in &f.polygons {
        match p.as_box() {
            Some(b) => {
                let _ = writeln!(
                    out,
                    "\n[[obstacle]]\nbox = [{}, {}, {}, {}]",
                    b[0], b[1], b[2], b[3]
                );
            }
            None => {
                let _ = writeln!(out, "\n[[obstacle]]\npolygon = {}", pts(&p.points));
            }
        }
        meta(&mut out, &p.kind, p.fragile);
    }
    for r in &f.regions {
        let _ = writeln!(
            out,
            "\n[[region]]\nname = {}\nkind = {}\npolygon = {}",
            quote(&r.name),
            quote(&r.kind),
            pts(&r.points)
        );
    }
    for st in &f.starts {
        let _ = writeln!(out, "\n[[start]]\nx = {}\ny = {}", st.at.x, st.at.y);
        if let Some(h) = st.heading {
            let _ = writeln!(out, "heading = {h}");
        }
    }
    if let Some(d) = f.dock {
        let _ = writeln!(out, "\n[dock]\nx = {}\ny = {}", d.x, d.y);
    }
    if let Some(g) = &f.generate {
        let _ = writeln!(
            out,
            "\n[generate]\ncoverage = {}\nr_min = {}\nr_max = {}\nmin_gap = {}",
            g.coverage, g.r_min, g.r_max, g.min_gap
        );
    }
    for p in &f.cast.people {
        let _ = writeln!(
            out,
            "\n[[person]]\nname = {}\nradius = {}\nspeed = {}\nroute = {}\npause = [{}, {}]",
            quote(&p.name),
            p.radius,
            p.speed,
            pts(&p.route),
            p.pause[0],
            p.pause[1]
        );
    }
    for p in &f.cast.pets {
        let _ = writeln!(
            out,
            "\n[[pet]]\nname = {}\nkind = \"{}\"\nradius = {}\nspeed = {}",
            quote(&p.name),
            p.species.name(),
            p.radius,
            p.speed
        );
    }
    for c in &f.cast.clutter {
        let _ = writeln!(
            out,
            "\n[[clutter]]\nkind = {}\ncount = {}\nradius = {}\nappear = [{}, {}]",
            quote(&c.kind),
            c.count,
            c.radius,
            c.appear[0],
            c.appear[1]
        );
        if let Some(s) = c.stay {
            let _ = writeln!(out, "stay = [{}, {}]", s[0], s[1]);
        }
        if let Some(r) = &c.region {
            let _ = writeln!(out, "region = {}", quote(r));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    const TWO_ROOMS: &str = r#"format = 1
name = "two rooms and a hall"
width = 40
height = 30

[[wall]]
points = [[20, 0], [20, 12]]
thickness = 0.3
[[wall]]
points = [[20, 15], [20, 30]]

[[obstacle]]
circle = [10, 12, 0.4]
kind = "chair_leg"
fragile = true
[[obstacle]]
box = [24, 14, 30, 18]
kind = "table"

[[region]]
name = "hall"
kind = "hallway"
box = [0, 0, 20, 4]

[[start]]
x = 2
y = 2
heading = 0.0
"#;

    #[test]
    fn the_documented_example_reads() {
        let f = parse(TWO_ROOMS).unwrap();
        assert_eq!(
            (f.width, f.height, f.name.as_deref()),
            (40.0, 30.0, Some("two rooms and a hall"))
        );
        assert_eq!(f.walls.len(), 2);
        assert_eq!(f.walls[1].thickness, 0.3, "the default thickness");
        assert_eq!(
            f.circles,
            vec![Circle {
                x: 10.0,
                y: 12.0,
                r: 0.4
            }]
        );
        assert_eq!(f.polygons[0].kind.as_deref(), Some("table"));
        assert_eq!(f.regions[0].kind, "hallway");
        assert_eq!(
            f.starts,
            vec![Start {
                at: Vec2::new(2.0, 2.0),
                heading: Some(0.0)
            }]
        );
        assert!((f.seconds_per_time_unit - 0.34 / 0.3).abs() < 1e-12);
        let w = f.world().unwrap();
        assert!(
            !w.robot_fits(Vec2::new(20.2, 5.0), 0.0) && w.robot_fits(Vec2::new(20.0, 13.5), 0.0),
            "the door at y 12-15"
        );
    }

    fn codes(src: &str) -> Vec<(&'static str, String)> {
        parse(src)
            .unwrap_err()
            .into_iter()
            .map(|e| (e.code, e.message))
            .collect()
    }

    #[test]
    fn every_mistake_is_reported_at_once_with_where() {
        let src = "format = 1\nwidth = 40\nheigth = 30\n[[wall]]\npoints = [[1, 1]]\n[[obstacle]]\ncircle = [1, 2]\n[[start]]\nx = 1\n";
        let errs = parse(src).unwrap_err();
        let msgs: Vec<String> = errs
            .iter()
            .map(|e| format!("{} {}", e.code, e.message))
            .collect();
        assert!(
            msgs.iter().any(|m| m.contains("W002 unknown key `heigth`")),
            "{msgs:?}"
        );
        assert!(
            msgs.iter()
                .any(|m| m.contains("W004 the world file needs `height`")),
            "{msgs:?}"
        );
        assert!(
            msgs.iter()
                .any(|m| m.contains("W005 `points` in wall 1 has 1 point(s)")),
            "{msgs:?}"
        );
        assert!(
            msgs.iter()
                .any(|m| m.contains("W003 `circle` in obstacle 1 must be [x, y, r]")),
            "{msgs:?}"
        );
        assert!(
            msgs.iter().any(|m| m.contains("W004 start 1 needs `y`")),
            "{msgs:?}"
        );
        let typo = errs.iter().find(|e| e.message.contains("heigth")).unwrap();
        assert_eq!(&src[typo.span.clone()], "heigth");
        assert_eq!(typo.hint.as_deref(), Some("did you mean `height`?"));
    }

    #[test]
    fn bad_toml_bad_format_and_starts_inside_solids_are_refused() {
        assert_eq!(codes("format = 1\nwidth = [\n")[0].0, "W001");
        assert!(codes("format = 2\nwidth = 10\nheight = 10\n")[0]
            .1
            .contains("`format` must be 1"));
        let inside = "format = 1\nwidth = 10\nheight = 10\n[[obstacle]]\nbox = [2, 2, 5, 5]\n[[start]]\nx = 3\ny = 3\n";
        let e = codes(inside);
        assert!(
            e[0].0 == "W005" && e[0].1.contains("start 1 at (3, 3) is inside a solid"),
            "{e:?}"
        );
        assert!(codes("width = 10\nheight = 10\n")[0]
            .1
            .contains("needs `format = 1`"));
    }

    #[test]
    fn starts_that_overlap_are_refused_at_the_second() {
        let src = "format = 1\nwidth = 10\nheight = 10\n[[start]]\nx = 3\ny = 3\n[[start]]\nx = 7\ny = 3\n[[start]]\nx = 3.6\ny = 3.5\n";
        let errs = parse(src).unwrap_err();
        assert_eq!(errs.len(), 1, "{errs:?}");
        assert_eq!(errs[0].code, "W005");
        assert!(
            errs[0]
                .message
                .contains("start 3 at (3.6, 3.5) overlaps start 1 at (3, 3)"),
            "{errs:?}"
        );
        // the error points at the third start
        assert_eq!(&src[errs[0].span.clone()], "3.6", "{errs:?}");
        // a robot's width apart is fine
        let ok = "format = 1\nwidth = 10\nheight = 10\n[[start]]\nx = 3\ny = 3\n[[start]]\nx = 4\ny = 3\n";
        assert!(parse(ok).is_ok());
    }

    /// A dock outside the room does not hide the whole file's other mistakes: the world is checked
    /// whole without it, so a start inside a solid and a person's leg through a wall are reported too.
    #[test]
    fn a_dock_outside_the_room_and_the_rest_are_reported_at_once() {
        let src = "format = 1\nwidth = 10\nheight = 10\n[[wall]]\npoints = [[0, 5], [10, 5]]\n[[obstacle]]\nbox = [6, 6, 8, 8]\n[[start]]\nx = 7\ny = 7\n[[person]]\nname = \"a\"\nroute = [[1, 1], [9, 9]]\n[dock]\nx = 20\ny = 1\n";
        let e = codes(src);
        let has =
            |code: &str, needle: &str| e.iter().any(|(c, m)| *c == code && m.contains(needle));
        assert!(
            has("W005", "the dock at (20, 1) is outside the room"),
            "{e:?}"
        );
        assert!(has("W005", "start 1 at (7, 7) is inside a solid"), "{e:?}");
        assert!(has("W005", "crosses or brushes the wall"), "{e:?}");
        // a mistake elsewhere still stops the whole-world checks (they would build a broken world)
        let broken = src.replace("box = [6, 6, 8, 8]", "box = [6, 6, 8]");
        let e = codes(&broken);
        assert!(
            e.iter().any(|(c, _)| *c == "W003") && !e.iter().any(|(_, m)| m.contains("crosses")),
            "{e:?}"
        );
    }

    #[test]
    fn generate_at_the_paper_size_is_the_paper_room() {
        let f =
            parse("format = 1\nwidth = 64\nheight = 64\n[generate]\ncoverage = 0.15\n").unwrap();
        assert!(f.connected_by_construction());
        for seed in 0..5 {
            assert_eq!(
                f.world_for_seed(seed).unwrap(),
                crate::generate::paper_room(seed)
            );
        }
    }

    #[test]
    fn generated_circles_keep_their_gap_from_walls_and_solids() {
        let src = "format = 1\nwidth = 40\nheight = 30\n[[wall]]\npoints = [[20, 0], [20, 22]]\n[[obstacle]]\nbox = [4, 4, 12, 10]\n[[obstacle]]\ncircle = [30, 20, 2]\n[generate]\ncoverage = 0.1\n";
        let f = parse(src).unwrap();
        assert!(!f.connected_by_construction());
        for seed in 0..10 {
            let w = f.world_for_seed(seed).unwrap();
            assert_eq!(
                w.obstacles()[0],
                Circle {
                    x: 30.0,
                    y: 20.0,
                    r: 2.0
                },
                "the fixed circle first"
            );
            assert!(w.obstacles().len() > 10);
            for c in &w.obstacles()[1..] {
                for e in w.edges() {
                    let d = e.dist2(c.centre()).sqrt() - e.half - c.r;
                    assert!(d >= 1.2 - 1e-9, "seed {seed}: {c:?} {d} from an edge");
                }
                assert!(!w.inside_polygon(c.centre()));
                for o in w.obstacles() {
                    if o != c {
                        assert!((o.centre() - c.centre()).norm() - o.r - c.r >= 1.2 - 1e-9);
                    }
                }
            }
        }
    }

    #[test]
    fn a_bad_generate_table_is_reported() {
        let e =
            codes("format = 1\nwidth = 20\nheight = 20\n[generate]\ncoverage = 0.9\nr_mni = 1\n");
        assert!(
            e.iter()
                .any(|(c, m)| *c == "W003" && m.contains("`coverage` in [generate] must be")),
            "{e:?}"
        );
        assert!(
            e.iter().any(|(c, m)| *c == "W002" && m.contains("`r_mni`")),
            "{e:?}"
        );
        let e = codes("format = 1\nwidth = 20\nheight = 20\n[generate]\nr_min = 2\nr_max = 1\n");
        assert!(e[0].1.contains("r_min <= r_max"), "{e:?}");
        let full = "format = 1\nwidth = 10\nheight = 10\n[[obstacle]]\nbox = [1, 1, 9, 9]\n[generate]\ncoverage = 0.3\n";
        let e = codes(full);
        assert!(e[0].0 == "W005" && e[0].1.contains("[generate]"), "{e:?}");
    }
}
