//! ROS occupancy grids (map_server, Nav2 map_saver): `map.yaml` says which image, its resolution
//! (metres per pixel), the map-frame pose of the lower-left pixel (`origin`, reported, not needed by
//! the world: the world's `(0, 0)` is the lower-left corner of the floor's bounding box), `negate`,
//! `occupied_thresh`, `free_thresh` and `mode`. Pixels are read as map_server reads them: the mean of
//! the colour channels (alpha included in `trinary` mode), occupancy `p = (255 - mean) / 255`
//! (`mean / 255` with `negate`), occupied when `p > occupied_thresh`, free when `p < free_thresh`,
//! otherwise unknown; in `scale` mode a transparent pixel is unknown; in `raw` mode the value is the
//! occupancy in percent (above 100: unknown). Only free pixels are floor.

use super::grid::{to_world, Crop, Occupancy};
use super::{io_reason, read_text, ImportError};
use crate::file::WorldFile;
use crate::suggest;
use std::ops::Range;
use std::path::Path;
use yaml_rust2::{Yaml, YamlLoader};

/// How pixel values become occupancy (map_server's `mode`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Mode {
    Trinary,
    Scale,
    Raw,
}

/// How to read an image's pixels.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Thresholds {
    pub negate: bool,
    pub occupied: f64,
    pub free: f64,
    pub mode: Mode,
}

impl Default for Thresholds {
    /// map_server's defaults.
    fn default() -> Self {
        Thresholds {
            negate: false,
            occupied: 0.65,
            free: 0.196,
            mode: Mode::Trinary,
        }
    }
}

/// A map read from disk: the world, where it sits in the map, and what the map said.
pub struct Imported {
    pub file: WorldFile,
    /// A comment for the written world file: where this world came from.
    pub provenance: String,
    /// What the map held that the world leaves out, or reads in a way to check, and why (warnings: the
    /// import went on).
    pub notes: Vec<super::Note>,
}

const KEYS: &[&str] = &[
    "image",
    "resolution",
    "origin",
    "negate",
    "occupied_thresh",
    "free_thresh",
    "mode",
];

/// Where `key:` starts in the YAML text (flat map files: a key at the start of a line).
fn key_span(src: &str, key: &str) -> Range<usize> {
    let mut off = 0;
    for line in src.split_inclusive('\n') {
        let t = line.trim_start();
        if t.starts_with(key) && t[key.len()..].trim_start().starts_with(':') {
            let s = off + (line.len() - t.len());
            return s..s + key.len();
        }
        off += line.len();
    }
    0..0
}

fn number(v: &Yaml) -> Option<f64> {
    match v {
        Yaml::Real(s) => s.parse().ok().filter(|x: &f64| x.is_finite()),
        Yaml::Integer(i) => Some(*i as f64),
        _ => None,
    }
}

/// Read a ROS `map.yaml` and its image into a world; `metres_per_unit` sets the scale, and the solid
/// specks inside the floor of at most `despeckle` square metres become floor (0: none).
pub fn ros_map(
    yaml_path: &Path,
    metres_per_unit: f64,
    despeckle: f64,
) -> Result<Imported, ImportError> {
    let src = read_text(yaml_path)?;
    let docs = YamlLoader::load_from_str(&src).map_err(|e| {
        let m = e.marker();
        ImportError::new("M002", yaml_path, format!("not valid YAML: {}", e.info()))
            // an error at the end of the text points at its last character
            .at(&src, {
                // the marker counts characters; spans are bytes
                let chars = src.trim_end().chars().count().saturating_sub(1);
                let i = src
                    .char_indices()
                    .nth(m.index().min(chars))
                    .map_or(0, |(b, _)| b);
                i..i + src[i..].chars().next().map_or(0, char::len_utf8)
            })
    })?;
    let bad = |key: &str, msg: String| {
        ImportError::new("M003", yaml_path, msg).at(&src, key_span(&src, key))
    };
    let Some(Yaml::Hash(h)) = docs.first() else {
        return Err(ImportError::new(
            "M003",
            yaml_path,
            "a map.yaml is a mapping of image, resolution, origin, ...".into(),
        )
        .at(&src, 0..src.len().min(1)));
    };
    let mut get = std::collections::HashMap::new();
    for (k, v) in h {
        let Some(k) = k.as_str() else { continue };
        if KEYS.contains(&k) {
            get.insert(k, v);
        } else if let Some(s) = suggest(k, KEYS.iter().copied()) {
            // an unknown key that looks like a misspelt known one; others (tools add their own) are ignored
            return Err(bad(k, format!("unknown key `{k}`")).hint(format!("did you mean `{s}`?")));
        }
    }
    let image = match get.get("image") {
        Some(Yaml::String(s)) => s.clone(),
        Some(_) => return Err(bad("image", "`image` must be a file name".into())),
        None => {
            return Err(ImportError::new(
                "M003",
                yaml_path,
                "the map.yaml needs `image`, the map's picture (PGM or PNG)".into(),
            )
            .at(&src, 0..0)
            .hint("image: map.pgm"))
        }
    };
    let resolution = match get.get("resolution").map(|v| number(v)) {
        Some(Some(r)) if r > 0.0 => r,
        Some(_) => {
            return Err(bad(
                "resolution",
                "`resolution` must be a positive number (metres per pixel)".into(),
            ))
        }
        None => {
            return Err(ImportError::new(
                "M003",
                yaml_path,
                "the map.yaml needs `resolution` (metres per pixel)".into(),
            )
            .at(&src, 0..0)
            .hint("resolution: 0.05"))
        }
    };
    let origin = match get.get("origin") {
        None => [0.0, 0.0, 0.0],
        Some(Yaml::Array(a)) if a.len() == 3 && a.iter().all(|v| number(v).is_some()) => [
            number(&a[0]).unwrap_or(0.0),
            number(&a[1]).unwrap_or(0.0),
            number(&a[2]).unwrap_or(0.0),
        ],
        Some(_) => {
            return Err(bad(
                "origin",
                "`origin` must be [x, y, yaw], three numbers".into(),
            ))
        }
    };
    let mut th = Thresholds::default();
    match get.get("negate") {
        None => {}
        Some(Yaml::Integer(0)) | Some(Yaml::Boolean(false)) => {}
        Some(Yaml::Integer(1)) | Some(Yaml::Boolean(true)) => th.negate = true,
        Some(_) => return Err(bad("negate", "`negate` must be 0 or 1".into())),
    }
    for (key, slot) in [
        ("occupied_thresh", &mut th.occupied),
        ("free_thresh", &mut th.free),
    ] {
        match get.get(key).map(|v| number(v)) {
            None => {}
            Some(Some(v)) if (0.0..=1.0).contains(&v) => *slot = v,
            Some(_) => return Err(bad(key, format!("`{key}` must be a number in [0, 1]"))),
        }
    }
    if th.free > th.occupied {
        return Err(bad(
            "free_thresh",
            format!(
                "`free_thresh` ({}) is above `occupied_thresh` ({})",
                th.free, th.occupied
            ),
        ));
    }
    th.mode = match get.get("mode") {
        None => Mode::Trinary,
        Some(Yaml::String(s)) if s == "trinary" => Mode::Trinary,
        Some(Yaml::String(s)) if s == "scale" => Mode::Scale,
        Some(Yaml::String(s)) if s == "raw" => Mode::Raw,
        Some(_) => return Err(bad("mode", "`mode` must be trinary, scale or raw".into())),
    };
    let image_path = yaml_path.parent().unwrap_or(Path::new(".")).join(&image);
    let bytes = std::fs::read(&image_path).map_err(|e| {
        bad(
            "image",
            format!(
                "cannot read the image {}: {}",
                image_path.display(),
                io_reason(&e)
            ),
        )
    })?;
    let grid = classify(&bytes, &image_path, &th)?;
    let (px_w, px_h) = (grid.nx, grid.ny);
    let name = yaml_path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned());
    let (file, crop, notes) = to_world(
        grid,
        resolution / metres_per_unit,
        metres_per_unit,
        name,
        yaml_path,
        despeckle,
    )?;
    let provenance = provenance(&format!("the ROS map {} ({image}, {px_w} x {px_h} pixels of {resolution} m, origin [{}, {}, {}])", yaml_path.display(), origin[0], origin[1], origin[2]), &crop, resolution, origin, metres_per_unit, &notes);
    Ok(Imported {
        file,
        provenance,
        notes,
    })
}

/// A plain floor-plan image (PNG, PGM, PPM), `resolution` metres per pixel: dark is solid, light is
/// floor (`threshold`: the occupancy `1 - brightness` above which a pixel is solid; transparent is solid);
/// `despeckle` as for [`ros_map`].
pub fn plain_image(
    path: &Path,
    resolution: f64,
    threshold: f64,
    metres_per_unit: f64,
    despeckle: f64,
) -> Result<Imported, ImportError> {
    if !(resolution.is_finite() && resolution > 0.0) {
        return Err(ImportError::new(
            "M003",
            path,
            format!(
                "the resolution must be a positive number of metres per pixel, got {resolution}"
            ),
        ));
    }
    let bytes = std::fs::read(path).map_err(|e| {
        ImportError::new(
            "M001",
            path,
            format!("cannot read the image: {}", io_reason(&e)),
        )
    })?;
    let th = Thresholds {
        negate: false,
        occupied: threshold,
        free: threshold,
        mode: Mode::Scale,
    };
    let grid = classify(&bytes, path, &th)?;
    let (px_w, px_h) = (grid.nx, grid.ny);
    let grey = unknown_grey_read_as_floor(path, &grid, threshold);
    let name = path.file_stem().map(|s| s.to_string_lossy().into_owned());
    let (file, crop, mut notes) = to_world(
        grid,
        resolution / metres_per_unit,
        metres_per_unit,
        name,
        path,
        despeckle,
    )?;
    notes.splice(0..0, grey);
    let provenance = provenance(
        &format!(
            "the image {} ({px_w} x {px_h} pixels of {resolution} m)",
            path.display()
        ),
        &crop,
        resolution,
        [0.0, 0.0, 0.0],
        metres_per_unit,
        &notes,
    );
    Ok(Imported {
        file,
        provenance,
        notes,
    })
}

/// The grey that ROS's map_saver writes for unknown space (occupancy 0.196, under the plain image's
/// threshold of 0.5).
const UNKNOWN_GREY: u8 = 205;

/// A warning when at least a hundredth of a plain image is map_saver's unknown grey read as floor: a ROS
/// map imported without its YAML, whose unknown space (often most of the picture, all round the rooms)
/// would be floor joined to the rooms. Which YAML to import instead, when one lies beside the image.
fn unknown_grey_read_as_floor(
    path: &Path,
    grid: &Occupancy,
    threshold: f64,
) -> Option<super::Note> {
    let all = grid.nx * grid.ny;
    if grid.unknown_grey == 0 || grid.unknown_grey * 100 < all {
        return None;
    }
    let yaml = ["yaml", "yml"]
        .iter()
        .map(|ext| path.with_extension(ext))
        .find(|p| p.is_file());
    let instead = match yaml {
        Some(y) => format!(
            "import {} instead (it says which pixels are unknown)",
            y.display()
        ),
        None => "if the image came with a map.yaml, import that instead".to_string(),
    };
    Some(super::Note::reading(format!(
        "{} pixels ({:.0}% of the image) are the grey {UNKNOWN_GREY} that ROS's map_saver writes for \
         unknown space, read as floor (their darkness, 0.196, is under --threshold {threshold}): {instead}; \
         to read them as solid, pass --threshold 0.19",
        grid.unknown_grey,
        100.0 * grid.unknown_grey as f64 / all as f64
    )))
}

/// The header's account of where the world lies in the map: the kept pixels' lower-left corner in the
/// map's frame (the crop's offset turned by the origin's yaw, as map_server places the image) and, for a
/// turned map, that the world's axes are the image's, not the map's.
fn provenance(
    what: &str,
    crop: &Crop,
    resolution: f64,
    origin: [f64; 3],
    mpu: f64,
    notes: &[super::Note],
) -> String {
    let (dx, dy) = (crop.x0 as f64 * resolution, crop.y0 as f64 * resolution);
    // libm, not the platform's: the header is the same text on every machine
    let (sin, cos) = libm::sincos(origin[2]);
    let turned = if origin[2] == 0.0 {
        String::new()
    } else {
        format!(
            "; the world's x axis (along the image's rows) is the map's turned by {} rad",
            super::round6(origin[2])
        )
    };
    let mut text = format!(
        "Imported from {what}.\nThe world's (0, 0) is the map's ({}, {}) m (pixel column {}, row {} from the bottom){turned}; {} x {} pixels kept, 1 unit = {mpu} m.",
        super::round6(origin[0] + cos * dx - sin * dy),
        super::round6(origin[1] + sin * dx + cos * dy),
        crop.x0,
        crop.y0,
        crop.nx,
        crop.ny
    );
    text.push_str(&super::Note::header_lines(notes));
    text
}

/// Decode an image and read each pixel as free or not, map_server's way (see the module).
pub fn classify(bytes: &[u8], path: &Path, th: &Thresholds) -> Result<Occupancy, ImportError> {
    let img = image::load_from_memory(bytes).map_err(|e| {
        ImportError::new("M004", path, format!("cannot decode the image: {e}"))
            .hint("a map image is a PGM or PNG (grey, colour or with alpha)")
    })?;
    let (nx, ny) = (img.width() as usize, img.height() as usize);
    if nx == 0 || ny == 0 {
        return Err(ImportError::new("M004", path, "the image is empty".into()));
    }
    if nx.saturating_mul(ny) > 200_000_000 {
        return Err(ImportError::new(
            "M005",
            path,
            format!("the image has {nx} x {ny} pixels, more than 200 million"),
        ));
    }
    let color = img.color();
    let has_alpha = color.has_alpha();
    // map_server averages the image's channels: one for grey, three for colour, plus alpha in trinary mode
    let colour_channels = if color.channel_count() >= 3 { 3.0 } else { 1.0 };
    let with_alpha = has_alpha && th.mode == Mode::Trinary;
    let rgba = img.to_rgba8();
    let mut unknown_grey = 0;
    let free = rgba
        .pixels()
        .map(|p| {
            let [r, g, b, a] = p.0;
            let colour = if colour_channels == 3.0 {
                r as f64 + g as f64 + b as f64
            } else {
                r as f64
            };
            let mean = if with_alpha {
                (colour + a as f64) / (colour_channels + 1.0)
            } else {
                colour / colour_channels
            };
            let mean = if th.negate { 255.0 - mean } else { mean };
            if has_alpha && th.mode == Mode::Scale && a == 0 {
                return false;
            }
            let free = match th.mode {
                Mode::Raw => mean <= 100.0 && mean / 100.0 < th.free,
                _ => (255.0 - mean) / 255.0 < th.free,
            };
            unknown_grey += usize::from(
                free && [r, g, b, a] == [UNKNOWN_GREY, UNKNOWN_GREY, UNKNOWN_GREY, 255],
            );
            free
        })
        .collect();
    Ok(Occupancy {
        nx,
        ny,
        free,
        unknown_grey,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid(unknown_grey: usize) -> Occupancy {
        Occupancy {
            nx: 100,
            ny: 100,
            free: vec![true; 10_000],
            unknown_grey,
        }
    }

    #[test]
    fn unknown_grey_is_warned_of_from_a_hundredth_of_the_image() {
        let path = Path::new("/nowhere/map.pgm");
        assert!(unknown_grey_read_as_floor(path, &grid(0), 0.5).is_none());
        assert!(unknown_grey_read_as_floor(path, &grid(99), 0.5).is_none());
        let note =
            unknown_grey_read_as_floor(path, &grid(100), 0.5).expect("a hundredth is told of");
        assert_eq!(note.kind, crate::import::NoteKind::Reading);
        assert!(note
            .message
            .starts_with("100 pixels (1% of the image) are the grey 205"));
        assert!(note
            .message
            .contains("if the image came with a map.yaml, import that instead"));
    }
}
