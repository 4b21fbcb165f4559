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
    let ds: Vec<cleansweep_lang::Diagnostic> = errs
        .iter()
        .map(|e| {
            cleansweep_lang::Diagnostic::error(e.code, e.message.clone(), e.span.clone())
                .with_hint_opt(e.hint.clone())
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
