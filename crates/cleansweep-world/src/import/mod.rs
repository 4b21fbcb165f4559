//! Maps people already have, read into world files (WORLDS.md, "Maps people already have"):
//!
//! - [`ros`]: ROS occupancy grids, a `map.yaml` and its PGM or PNG image (map_server / Nav2);
//! - [`ros::plain_image`]: a floor-plan picture with its scale given (dark is solid, light is floor);
//! - [`houseexpo`]: HouseExpo's JSON plans (one polygon of walkable space, rooms as labelled boxes).
//!
//! Each gives a [`WorldFile`], the same value a world file reads to, so that
//! `cleansweep world import SRC --out FILE.toml` ([`crate::file::write`]) and `--world SRC` agree.
//! Grids go through [`grid`]: the floor is the largest connected free area, everything else becomes
//! boxes.

// an import fails at most once, with the whole report (file, text, span, hint): its size does not matter
#![allow(clippy::result_large_err)]

pub mod grid;
pub mod houseexpo;
pub mod ros;

use std::ops::Range;
use std::path::{Path, PathBuf};

/// What went wrong reading a map, and where: the file, a byte span in it when the problem is in text
/// (`map.yaml`, HouseExpo JSON), and a hint.
#[derive(Clone, Debug, PartialEq)]
pub struct ImportError {
    pub code: &'static str,
    pub path: PathBuf,
    /// The file's text, when the span points into it.
    pub source: Option<String>,
    pub span: Option<Range<usize>>,
    pub message: String,
    pub hint: Option<String>,
}

/// Every code an import error can have, with its meaning.
pub const CODES: &[(&str, &str)] = &[
    ("M001", "the map file cannot be read"),
    ("M002", "not valid YAML or JSON"),
    ("M003", "a key is missing, unknown or has a bad value"),
    ("M004", "the image cannot be decoded"),
    (
        "M005",
        "the map has no floor a robot fits on, or is too big",
    ),
];

impl ImportError {
    pub(crate) fn new(code: &'static str, path: &Path, message: String) -> ImportError {
        ImportError {
            code,
            path: path.to_path_buf(),
            source: None,
            span: None,
            message,
            hint: None,
        }
    }
    pub(crate) fn at(mut self, source: &str, span: Range<usize>) -> ImportError {
        self.source = Some(source.to_string());
        self.span = Some(span);
        self
    }
    pub(crate) fn hint(mut self, hint: impl Into<String>) -> ImportError {
        self.hint = Some(hint.into());
        self
    }
}

impl std::fmt::Display for ImportError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let at = match (&self.source, &self.span) {
            (Some(src), Some(span)) => {
                let (line, col) = line_col(src, span.start);
                format!(":{line}:{col}")
            }
            _ => String::new(),
        };
        write!(
            f,
            "{}{at}: {} [{}]",
            self.path.display(),
            self.message,
            self.code
        )?;
        if let Some(h) = &self.hint {
            write!(f, " (hint: {h})")?;
        }
        Ok(())
    }
}

impl std::error::Error for ImportError {}

/// Something of the map that the world leaves out, or reads in a way the user may not mean: where it
/// stands in the map's text (1-based line and column; 0 and 0 for a picture, which has no text), and what
/// and why.
#[derive(Clone, Debug, PartialEq)]
pub struct Note {
    pub line: usize,
    pub column: usize,
    pub message: String,
    pub kind: NoteKind,
}

/// What a [`Note`] tells of: a part of the map the world leaves out, or a reading of it to check.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NoteKind {
    LeftOut,
    Reading,
}

impl Note {
    /// A part of the map left out of the world, at `line` and `column` of its text (0, 0: a picture).
    pub fn left_out(line: usize, column: usize, message: String) -> Note {
        Note {
            line,
            column,
            message,
            kind: NoteKind::LeftOut,
        }
    }

    /// A reading of a picture that may not be what its user means.
    pub fn reading(message: String) -> Note {
        Note {
            line: 0,
            column: 0,
            message,
            kind: NoteKind::Reading,
        }
    }

    /// In the compiler style: `path:line:column: warning: message` (`path: warning: message` without a
    /// place in a text).
    pub fn render(&self, path: &str) -> String {
        if self.line == 0 {
            format!("{path}: warning: {}", self.message)
        } else {
            format!(
                "{path}:{}:{}: warning: {}",
                self.line, self.column, self.message
            )
        }
    }

    /// The lines of a written world file's header that tell of `notes`, each after a newline.
    pub fn header_lines(notes: &[Note]) -> String {
        notes
            .iter()
            .map(|n| {
                let what = match n.kind {
                    NoteKind::LeftOut => "Left out",
                    NoteKind::Reading => "Note",
                };
                if n.line == 0 {
                    format!("\n{what}: {}", n.message)
                } else {
                    format!("\n{what} (line {}): {}", n.line, n.message)
                }
            })
            .collect()
    }
}

/// Line and column (from 1; the column in bytes) of the byte `offset` of `src`.
pub(crate) fn line_col(src: &str, offset: usize) -> (usize, usize) {
    let mut start = offset.min(src.len());
    while !src.is_char_boundary(start) {
        start -= 1;
    }
    let before = &src[..start];
    let line = before.matches('\n').count() + 1;
    let col = before.len() - before.rfind('\n').map_or(0, |i| i + 1) + 1;
    (line, col)
}

pub(crate) fn read_text(path: &Path) -> Result<String, ImportError> {
    let bytes = std::fs::read(path).map_err(|e| {
        ImportError::new(
            "M001",
            path,
            format!("cannot read the map: {}", io_reason(&e)),
        )
    })?;
    let mut text = String::from_utf8(bytes).map_err(|e| {
        // told where, in the text as far as it reads (the bad byte shown as a replacement mark)
        let at = e.utf8_error().valid_up_to();
        let byte = e.as_bytes()[at];
        let shown = String::from_utf8_lossy(e.as_bytes()).into_owned();
        ImportError::new(
            "M001",
            path,
            format!("not UTF-8 text (the byte 0x{byte:02x})"),
        )
        .hint("save the file as UTF-8")
        .at(&shown, at..at + '\u{fffd}'.len_utf8())
    })?;
    // a byte-order mark that an editor put at the start of the file is no part of the text
    if text.starts_with('\u{feff}') {
        text.drain(..3);
    }
    Ok(text)
}

pub(crate) fn io_reason(e: &std::io::Error) -> String {
    match e.kind() {
        std::io::ErrorKind::NotFound => "no such file".into(),
        std::io::ErrorKind::PermissionDenied => "permission denied".into(),
        _ => e.to_string(),
    }
}

/// `x` rounded to a millionth of a unit: imported coordinates are written and read back exactly
/// (`n / 1e6` is the double nearest the decimal the file shows).
pub(crate) fn round6(x: f64) -> f64 {
    (x * 1e6).round() / 1e6
}
