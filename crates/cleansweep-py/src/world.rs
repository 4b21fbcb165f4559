//! World files: read with every problem reported compiler style, and handed to runs.

use cleansweep_world::file::{self, WorldFile};
use pyo3::prelude::*;

/// A world read from a world file (WORLDS.md): its solids, regions and starts.
#[pyclass(name = "World", module = "cleansweep._core", frozen)]
#[derive(Clone)]
pub struct PyWorld {
    pub file: WorldFile,
    pub world: cleansweep_world::World,
}

#[pymethods]
impl PyWorld {
    /// The world's size, its solids and starts, as a dict of counts and values (for `world check`).
    fn describe(&self) -> String {
        serde_json::json!({
            "name": self.file.name,
            "width": self.file.width,
            "height": self.file.height,
            "walls": self.file.walls.len(),
            "circles": self.file.circles.len(),
            "polygons": self.file.polygons.len(),
            "regions": self.file.regions.iter().map(|r| serde_json::json!({"name": r.name, "kind": r.kind, "points": r.points})).collect::<Vec<_>>(),
            "starts": self.file.starts.iter().map(|s| [s.at.x, s.at.y]).collect::<Vec<_>>(),
            "metres_per_unit": self.file.metres_per_unit,
            "seconds_per_time_unit": self.file.seconds_per_time_unit,
            "generate": self.file.generate.as_ref().map(|g| serde_json::json!({
                "coverage": g.coverage, "r_min": g.r_min, "r_max": g.r_max, "min_gap": g.min_gap,
            })),
        })
        .to_string()
    }
    /// The world as world-file text (with `comment` as `#` lines on top): what reads back to this world.
    fn to_toml(&self, comment: &str) -> String {
        file::write(&self.file, comment)
    }
    fn __repr__(&self) -> String {
        format!(
            "<World {} {} x {}>",
            self.file.name.as_deref().unwrap_or("(unnamed)"),
            self.file.width,
            self.file.height
        )
    }
}

/// Read a world file: (world or None, diagnostics as JSON records, rendered diagnostics).
#[pyfunction]
pub fn compile_world(src: &str, path: &str) -> (Option<PyWorld>, String, String) {
    match file::parse(src) {
        Ok(f) => match f.world() {
            Ok(world) => (Some(PyWorld { file: f, world }), "[]".into(), String::new()),
            Err(e) => report(
                &[file::FileError {
                    code: "W005",
                    span: 0..0,
                    message: e.to_string(),
                    hint: None,
                }],
                path,
                src,
            ),
        },
        Err(errs) => report(&errs, path, src),
    }
}

fn report(errs: &[file::FileError], path: &str, src: &str) -> (Option<PyWorld>, String, String) {
    report_with(errs, file::CODES, path, src)
}

/// [`report`] for errors whose codes' meanings are in `codes` (a world file's, or a map importer's).
fn report_with(
    errs: &[file::FileError],
    codes: &[(&str, &str)],
    path: &str,
    src: &str,
) -> (Option<PyWorld>, String, String) {
    let ds: Vec<cleansweep_lang::Diagnostic> = errs
        .iter()
        .map(|e| {
            // (the code's meaning under the span: a span without a label is not underlined)
            let meaning = codes.iter().find(|(c, _)| *c == e.code).map(|(_, m)| *m);
            let d = cleansweep_lang::Diagnostic::error(e.code, e.message.clone(), e.span.clone())
                .with_hint_opt(e.hint.clone());
            match meaning {
                Some(m) => d.with_label(m),
                None => d,
            }
        })
        .collect();
    let recs: Vec<cleansweep_lang::Record> = ds
        .iter()
        .map(|d| cleansweep_lang::diagnostics::record(d, path, src))
        .collect();
    (
        None,
        serde_json::to_string(&recs).expect("records serialise"),
        cleansweep_lang::render_all(&ds, path, src),
    )
}

/// Read a map into a world (`kind`: `ros`, `image` or `houseexpo`): (world or None, the world file's
/// text, diagnostics as JSON records, rendered diagnostics, notes of what it left out). The GIL is
/// released while it reads.
#[pyfunction]
#[pyo3(signature = (kind, path, metres_per_unit, resolution=None, threshold=0.5, despeckle=0.0))]
#[allow(clippy::result_large_err)] // one import, one report
pub fn import_map(
    py: Python<'_>,
    kind: &str,
    path: &str,
    metres_per_unit: f64,
    resolution: Option<f64>,
    threshold: f64,
    despeckle: f64,
) -> PyResult<Imported> {
    use cleansweep_world::import;
    let p = std::path::PathBuf::from(path);
    if !(metres_per_unit.is_finite() && metres_per_unit > 0.0) {
        return Err(crate::errors::ConfigError::new_err(format!(
            "metres_per_unit must be a positive number, got {metres_per_unit}"
        )));
    }
    if !(0.0..=1.0).contains(&threshold) {
        return Err(crate::errors::ConfigError::new_err(format!(
            "the threshold must be in [0, 1], got {threshold}"
        )));
    }
    if !(despeckle.is_finite() && despeckle >= 0.0) {
        return Err(crate::errors::ConfigError::new_err(format!(
            "despeckle must be an area in square metres, 0 or more, got {despeckle}"
        )));
    }
    if kind == "houseexpo" && despeckle > 0.0 {
        return Err(crate::errors::ConfigError::new_err(
            "despeckle is for occupancy grids and images; a HouseExpo plan has no specks",
        ));
    }
    let got = py.detach(|| match kind {
        "ros" => import::ros::ros_map(&p, metres_per_unit, despeckle),
        "houseexpo" => import::houseexpo::houseexpo(&p, metres_per_unit),
        "image" => import::ros::plain_image(
            &p,
            resolution.unwrap_or(f64::NAN),
            threshold,
            metres_per_unit,
            despeckle,
        ),
        other => Err(import::ImportError {
            code: "M003",
            path: p.clone(),
            source: None,
            span: None,
            message: format!("unknown map kind `{other}`"),
            hint: None,
        }),
    });
    let imported = match got {
        Ok(i) => i,
        Err(e) => {
            let (_, recs, rendered) = match (&e.source, &e.span) {
                (Some(src), Some(span)) => report_with(
                    &[file::FileError {
                        code: e.code,
                        span: span.clone(),
                        message: e.message.clone(),
                        hint: e.hint.clone(),
                    }],
                    import::CODES,
                    path,
                    src,
                ),
                _ => (
                    None,
                    whole_file(e.code, &e.message, path, e.hint.as_deref()),
                    format!("{e}\n"),
                ),
            };
            return Ok((None, String::new(), recs, rendered, Vec::new()));
        }
    };
    let text = file::write(&imported.file, &imported.provenance);
    match imported.file.world() {
        Ok(world) => Ok((
            Some(PyWorld {
                file: imported.file,
                world,
            }),
            text,
            "[]".into(),
            String::new(),
            imported.notes.iter().map(|n| n.render(path)).collect(),
        )),
        Err(e) => Ok((
            None,
            String::new(),
            whole_file("M005", &e.to_string(), path, None),
            format!("{path}: {e} [M005]\n"),
            Vec::new(),
        )),
    }
}

/// An import's answer: the world (or none), its world file's text, diagnostics as JSON records, rendered
/// diagnostics, and the notes of what the map held that the world leaves out.
type Imported = (Option<PyWorld>, String, String, String, Vec<String>);

/// A diagnostic record about a whole file (line and column 0: no place in a text).
fn whole_file(code: &str, message: &str, path: &str, hint: Option<&str>) -> String {
    serde_json::json!([{
        "code": code, "severity": "error", "message": message, "path": path,
        "line": 0, "column": 0, "end_line": 0, "end_column": 0, "label": null, "hint": hint,
    }])
    .to_string()
}

/// Read a run directory's `world.json` as a world (its geometry, regions and scale; the starts are drawn
/// from each run's seed, so a run of the same seed and behavior in a world without given starts repeats
/// exactly): (world or None, diagnostics as JSON records, rendered diagnostics).
#[pyfunction]
pub fn world_from_json(src: &str, path: &str) -> (Option<PyWorld>, String, String) {
    match serde_json::from_str::<cleansweep_world::World>(src) {
        Ok(world) => {
            let file = WorldFile {
                name: None,
                width: world.width(),
                height: world.height(),
                metres_per_unit: world.metres_per_unit(),
                seconds_per_time_unit: world.seconds_per_time_unit(),
                circles: world.obstacles().to_vec(),
                circle_info: (0..world.obstacles().len())
                    .map(|k| world.circle_info(k))
                    .collect(),
                walls: world.walls().to_vec(),
                polygons: world.polygons().to_vec(),
                regions: world.regions().to_vec(),
                starts: Vec::new(),
                dock: world.dock(),
                generate: None,
                cast: world.cast().clone(),
            };
            (Some(PyWorld { file, world }), "[]".into(), String::new())
        }
        Err(e) => {
            // serde_json counts lines and columns from 1; point at that character
            let line_start: usize = src
                .split_inclusive('\n')
                .take(e.line().saturating_sub(1))
                .map(str::len)
                .sum();
            let at = (line_start + e.column().saturating_sub(1)).min(src.len().saturating_sub(1));
            report(
                &[file::FileError {
                    code: "W006",
                    span: at..(at + 1).min(src.len()),
                    message: format!("not a world.json: {e}"),
                    hint: Some(
                        "a run directory's world.json, as cleansweep run --out writes it".into(),
                    ),
                }],
                path,
                src,
            )
        }
    }
}

/// The length of coverage planner `kind`'s path (0: boustrophedon, 1: spanning tree) in the world of a
/// world.json, from `(x, y)`: what a perfect follower of the plan drives (`cleansweep compare`'s limit).
#[pyfunction]
pub fn coverage_plan_length(
    py: Python<'_>,
    world_json: &str,
    kind: u32,
    x: f64,
    y: f64,
) -> PyResult<f64> {
    use cleansweep_behavior::perceptual::coverage::{length, plan, Planner};
    use cleansweep_behavior::perceptual::known_map::NavGrid;
    let world: cleansweep_world::World = serde_json::from_str(world_json)
        .map_err(|e| pyo3::exceptions::PyValueError::new_err(format!("not a world.json: {e}")))?;
    let kind = if kind == 0 {
        Planner::Boustrophedon
    } else {
        Planner::SpanningTree
    };
    let start = cleansweep_world::Vec2::new(x, y);
    Ok(py.detach(|| {
        let grid = NavGrid::build(&world, 0.5);
        length(start, &plan(&world, &grid, kind, start))
    }))
}
