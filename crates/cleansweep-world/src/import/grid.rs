//! An occupancy grid (free, or not: occupied and unknown alike) made into a world: the floor is the
//! largest 4-connected free area of the grid (a robot placed anywhere else could not reach it), the
//! grid is cropped to that floor plus one pixel, and every other pixel becomes solid, merged into
//! boxes (runs along each row, stacked while the rows below repeat them).

use super::{round6, ImportError, Note};
use crate::file::WorldFile;
use crate::shape::Polygon;
use std::path::Path;

/// A grid of pixels, row 0 at the top (as images are stored); `free[j * nx + i]`.
pub struct Occupancy {
    pub nx: usize,
    pub ny: usize,
    pub free: Vec<bool>,
    /// How many of the free pixels are the grey (205, opaque) that ROS's map_saver writes for unknown
    /// space: a plain image's reading of a ROS map without its YAML counts them as floor.
    pub unknown_grey: usize,
}

/// Where the world's `(0, 0)` lies in the map, in pixels from the image's lower-left corner, and how
/// many pixels the world keeps: what an importer writes beside the world so a user can map back.
pub struct Crop {
    pub x0: usize,
    pub y0: usize,
    pub nx: usize,
    pub ny: usize,
}

/// The largest 4-connected set of free pixels, kept (the others are set to not free): its bounding box
/// (`i0, j0, i1, j1`, exclusive ends, image rows), and every other free area as its size in pixels and
/// its first pixel (row by row from the top left). `None` when nothing is free.
#[allow(clippy::type_complexity)] // one caller, which takes the tuple apart at once
fn keep_largest_floor(
    g: &mut Occupancy,
) -> Option<((usize, usize, usize, usize), Vec<(usize, usize)>)> {
    let (nx, ny) = (g.nx, g.ny);
    let mut label = vec![0u32; nx * ny];
    let mut best = (0u32, 0usize);
    // (label, size, first pixel) of every free area
    let mut areas: Vec<(u32, usize, usize)> = Vec::new();
    let mut next = 0u32;
    let mut stack = Vec::new();
    for start in 0..nx * ny {
        if !g.free[start] || label[start] != 0 {
            continue;
        }
        next += 1;
        let mut size = 0usize;
        label[start] = next;
        stack.push(start);
        while let Some(k) = stack.pop() {
            size += 1;
            let (i, j) = (k % nx, k / nx);
            let mut visit = |n: usize| {
                if g.free[n] && label[n] == 0 {
                    label[n] = next;
                    stack.push(n);
                }
            };
            if i > 0 {
                visit(k - 1);
            }
            if i + 1 < nx {
                visit(k + 1);
            }
            if j > 0 {
                visit(k - nx);
            }
            if j + 1 < ny {
                visit(k + nx);
            }
        }
        if size > best.1 {
            best = (next, size);
        }
        areas.push((next, size, start));
    }
    if best.1 == 0 {
        return None;
    }
    let (mut i0, mut j0, mut i1, mut j1) = (nx, ny, 0, 0);
    for (k, f) in g.free.iter_mut().enumerate() {
        *f = label[k] == best.0;
        if *f {
            let (i, j) = (k % nx, k / nx);
            i0 = i0.min(i);
            i1 = i1.max(i + 1);
            j0 = j0.min(j);
            j1 = j1.max(j + 1);
        }
    }
    let others = areas
        .into_iter()
        .filter(|a| a.0 != best.0)
        .map(|(_, size, first)| (size, first))
        .collect();
    Some(((i0, j0, i1, j1), others))
}

/// Every 8-connected group of solid pixels of at most `max_px` pixels that does not touch the grid's
/// edge, made free: the specks of noise inside the floor that a scan leaves (the floor is then still one
/// 4-connected area, since a speck's every neighbour is floor). How many groups, and their pixels.
fn drop_specks(g: &mut Occupancy, max_px: usize) -> (usize, usize) {
    if max_px == 0 {
        return (0, 0);
    }
    let (nx, ny) = (g.nx, g.ny);
    let mut seen = vec![false; nx * ny];
    let (mut specks, mut pixels) = (0, 0);
    let mut group = Vec::new();
    for start in 0..nx * ny {
        if g.free[start] || seen[start] {
            continue;
        }
        seen[start] = true;
        group.clear();
        group.push(start);
        let mut edge = false;
        let mut next = 0;
        while next < group.len() {
            let k = group[next];
            next += 1;
            let (i, j) = (k % nx, k / nx);
            edge |= i == 0 || j == 0 || i + 1 == nx || j + 1 == ny;
            for (di, dj) in [
                (-1, -1),
                (0, -1),
                (1, -1),
                (-1, 0),
                (1, 0),
                (-1, 1),
                (0, 1),
                (1, 1),
            ] {
                let (Some(a), Some(b)) = (i.checked_add_signed(di), j.checked_add_signed(dj))
                else {
                    continue;
                };
                let n = b * nx + a;
                if a < nx && b < ny && !g.free[n] && !seen[n] {
                    seen[n] = true;
                    group.push(n);
                }
            }
        }
        if !edge && group.len() <= max_px {
            specks += 1;
            pixels += group.len();
            for &k in &group {
                g.free[k] = true;
            }
        }
    }
    (specks, pixels)
}

/// How many of the free areas apart from the floor are warned of one by one (the largest first); the
/// rest are counted in one more warning.
const AREAS_NAMED: usize = 5;

/// A warning for each free area apart from the floor that a robot could stand in (at least one square
/// unit: smaller ones are the specks of noise every scanned map has), the largest first: it became solid.
/// `pixel` is the pixel's side in units, `mpu` metres per unit; areas are `(pixels, first pixel)` of a
/// grid `nx` wide.
fn areas_left_out(mut others: Vec<(usize, usize)>, nx: usize, pixel: f64, mpu: f64) -> Vec<Note> {
    let units = |px: usize| px as f64 * pixel * pixel;
    others.retain(|&(px, _)| units(px) >= 1.0);
    // the largest first; of equals, the first met
    others.sort_by(|a, b| b.0.cmp(&a.0).then(a.1.cmp(&b.1)));
    let m2 = |px: usize| units(px) * mpu * mpu;
    let mut notes: Vec<Note> = others
        .iter()
        .take(AREAS_NAMED)
        .map(|&(px, first)| {
            let (column, row) = (first % nx, first / nx);
            let message = format!(
                "a free area of {px} pixels ({:.2} m²) that starts at pixel column {column}, row {row} from \
                 the top is not connected to the floor (the largest free area), so it is solid in the world; \
                 a door closed while mapping, or a gap narrower than a pixel, cuts a room off",
                m2(px)
            );
            Note::left_out(0, 0, message)
        })
        .collect();
    if others.len() > AREAS_NAMED {
        let rest = &others[AREAS_NAMED..];
        let px: usize = rest.iter().map(|a| a.0).sum();
        notes.push(Note::left_out(
            0,
            0,
            format!(
                "{} more free areas of at least a square unit ({px} pixels, {:.2} m², in all) are not \
                 connected to the floor, and are solid too",
                rest.len(),
                m2(px)
            ),
        ));
    }
    notes
}

/// The world of an occupancy grid whose pixels are `pixel` units wide, where it came from in the grid,
/// and a note of each free area apart from the floor that a robot could stand in (see
/// [`areas_left_out`]). `name` and `metres_per_unit` go into the world file. With `despeckle` (square
/// metres, 0: none) the solid specks inside the floor of at most that area become floor, and a note says
/// how many.
pub fn to_world(
    mut g: Occupancy,
    pixel: f64,
    metres_per_unit: f64,
    name: Option<String>,
    path: &Path,
    despeckle: f64,
) -> Result<(WorldFile, Crop, Vec<Note>), ImportError> {
    if !(despeckle.is_finite() && despeckle >= 0.0) {
        return Err(ImportError::new(
            "M003",
            path,
            format!(
                "the despeckle area must be a number of square metres, 0 or more, got {despeckle}"
            ),
        ));
    }
    let Some(((i0, j0, i1, j1), others)) = keep_largest_floor(&mut g) else {
        return Err(ImportError::new(
            "M005",
            path,
            "the map has no free pixel: nothing is floor".into(),
        )
        .hint("check `negate` and the thresholds: free is light (occupancy below free_thresh)"));
    };
    let pixel_m2 = (pixel * metres_per_unit).powi(2);
    // (a hair over, so that an area of exactly so many pixels counts them all)
    let max_px = (despeckle / pixel_m2 * (1.0 + 1e-9))
        .floor()
        .min(g.free.len() as f64) as usize;
    let (specks, speck_px) = drop_specks(&mut g, max_px);
    // one pixel of solid around the floor, where the grid has it
    let (i0, j0) = (i0.saturating_sub(1), j0.saturating_sub(1));
    let (i1, j1) = ((i1 + 1).min(g.nx), (j1 + 1).min(g.ny));
    let (cx, cy) = (i1 - i0, j1 - j0);
    let width = (cx as f64 * pixel).ceil().max(2.0);
    let height = (cy as f64 * pixel).ceil().max(2.0);
    if width > 4096.0 || height > 4096.0 {
        return Err(ImportError::new(
            "M005",
            path,
            format!("the floor is {width} x {height} units; a world is at most 4096 x 4096"),
        )
        .hint("a larger metres_per_unit makes the units bigger"));
    }
    let at = |i: usize| round6(i as f64 * pixel);
    let mut boxes: Vec<[f64; 4]> = Vec::new();
    // runs of solid pixels per row, bottom row first; a run equal to one open in the row below grows it
    let mut open: Vec<(usize, usize, usize)> = Vec::new(); // (i_start, i_end, box index)
    for y in 0..cy {
        let row = j1 - 1 - y; // image row of world row y (image row 0 is the top)
        let mut runs = Vec::new();
        let mut i = 0;
        while i < cx {
            if g.free[row * g.nx + i0 + i] {
                i += 1;
                continue;
            }
            let s = i;
            while i < cx && !g.free[row * g.nx + i0 + i] {
                i += 1;
            }
            runs.push((s, i));
        }
        let mut still = Vec::with_capacity(runs.len());
        for (s, e) in runs {
            match open.iter().find(|o| o.0 == s && o.1 == e) {
                Some(&(_, _, b)) => {
                    boxes[b][3] = at(y + 1);
                    still.push((s, e, b));
                }
                None => {
                    boxes.push([at(s), at(y), at(e), at(y + 1)]);
                    still.push((s, e, boxes.len() - 1));
                }
            }
        }
        open = still;
    }
    let mut polygons: Vec<Polygon> = boxes
        .iter()
        .map(|b| Polygon::from_box(b[0], b[1], b[2], b[3]))
        .collect();
    // the strips the whole-unit room adds beyond the grid are solid too
    let (gx, gy) = (at(cx), at(cy));
    if gx < width {
        polygons.push(Polygon::from_box(gx, 0.0, width, height));
    }
    if gy < height {
        polygons.push(Polygon::from_box(0.0, gy, gx.min(width), height));
    }
    let file = WorldFile::of_polygons(name, width, height, metres_per_unit, polygons, Vec::new());
    let crop = Crop {
        x0: i0,
        y0: g.ny - j1,
        nx: cx,
        ny: cy,
    };
    let mut notes = areas_left_out(others, g.nx, pixel, metres_per_unit);
    if despeckle > 0.0 {
        let plural = |n: usize, what: &str| format!("{n} {what}{}", if n == 1 { "" } else { "s" });
        notes.push(Note::reading(format!(
            "{} of solid inside the floor, of at most {despeckle} m² ({}) each, became floor ({} in all): \
             the legs of a table or a chair can look like specks too",
            plural(specks, "speck"),
            plural(max_px, "pixel"),
            plural(speck_px, "pixel"),
        )));
    }
    Ok((file, crop, notes))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid(rows: &[&str]) -> Occupancy {
        Occupancy {
            nx: rows[0].len(),
            ny: rows.len(),
            free: rows
                .iter()
                .flat_map(|r| r.bytes().map(|b| b == b'.'))
                .collect(),
            unknown_grey: 0,
        }
    }

    #[test]
    fn specks_inside_the_floor_become_floor_and_nothing_else_does() {
        let rows = [
            "##########",
            "#........#",
            "#.#......#", // a one-pixel speck
            "#.....##.#", // a two-pixel speck
            "#........#",
            "#.......##", // a speck that touches the wall at a corner: part of the wall
            "#......#.#",
            "##########",
        ];
        let solid = |g: &Occupancy| g.free.iter().filter(|f| !**f).count();
        let mut g = grid(&rows);
        let before = solid(&g);
        assert_eq!(drop_specks(&mut g, 0), (0, 0));
        assert_eq!(drop_specks(&mut g, 1), (1, 1));
        assert!(g.free[2 * 10 + 2] && !g.free[3 * 10 + 6]);
        assert_eq!(drop_specks(&mut g, 5), (1, 2));
        assert_eq!(solid(&g), before - 3, "the wall and its corner speck stay");
        assert!(!g.free[6 * 10 + 7] && !g.free[5 * 10 + 8]);
        // through the import: 0.34 m pixels, so 0.2 m² is one pixel
        let (f, _, notes) = to_world(grid(&rows), 1.0, 0.34, None, Path::new("m"), 0.2).unwrap();
        let (g0, _, _) = to_world(grid(&rows), 1.0, 0.34, None, Path::new("m"), 0.0).unwrap();
        assert_eq!(g0.polygons.len() - f.polygons.len(), 1);
        assert_eq!(
            notes.last().unwrap().message,
            "1 speck of solid inside the floor, of at most 0.2 m² (1 pixel) each, became floor (1 pixel in \
             all): the legs of a table or a chair can look like specks too"
        );
        let bad = to_world(grid(&rows), 1.0, 0.34, None, Path::new("m"), -1.0);
        assert!(bad.is_err_and(|e| e.message.contains("despeckle")));
    }

    #[test]
    fn solids_become_few_boxes_and_the_floor_is_the_largest_free_area() {
        let g = grid(&[
            "##########",
            "#........#",
            "#..##....#",
            "#..##....#",
            "#........#",
            "##########",
            "#.#.......", // a second, smaller free area below the wall: not floor
        ]);
        let (f, crop, notes) = to_world(g, 1.0, 0.34, None, Path::new("m"), 0.0).unwrap();
        // the areas below the wall are told of, the larger first: 7 pixels at column 3, row 6; then 1
        assert_eq!(notes.len(), 2, "{notes:?}");
        assert!(notes[0].message.starts_with("a free area of 7 pixels (0.81 m²) that starts at pixel column 3, row 6 from the top"), "{}", notes[0].message);
        assert!(
            notes[1].message.starts_with(
                "a free area of 1 pixels (0.12 m²) that starts at pixel column 1, row 6"
            ),
            "{}",
            notes[1].message
        );
        assert_eq!((notes[0].line, notes[0].column), (0, 0));
        // cropped to the big floor plus one pixel: the bottom row is gone
        assert_eq!((crop.nx, crop.ny, crop.x0, crop.y0), (10, 6, 0, 1));
        assert_eq!((f.width, f.height), (10.0, 6.0));
        let w = f.world().unwrap();
        let solid = |x: f64, y: f64| w.inside_polygon(crate::Vec2::new(x, y));
        assert!(
            solid(3.5, 3.5) && solid(4.5, 2.5),
            "the pillar, rows 2-3 of the image"
        );
        assert!(!solid(1.5, 1.5) && !solid(8.5, 4.5));
        assert!(solid(0.5, 3.0) && solid(5.0, 0.5) && solid(5.0, 5.5));
        // the pillar is one box, the side walls one box each
        assert!(f.polygons.len() <= 6, "{}", f.polygons.len());
    }

    /// Specks smaller than a square unit are no warning; past five areas, the rest are counted in one.
    #[test]
    fn areas_cut_off_from_the_floor_are_told_of_the_largest_first() {
        let g = grid(&[
            "..........",
            "##########",
            ".#.#.#.#.#",
            ".#.#.#.#.#",
            "##########",
            "....#.....",
        ]);
        // half-unit pixels: a 2-pixel area is half a square unit (a speck), a 4-pixel one a whole unit
        let (_, _, notes) = to_world(g, 0.5, 0.34, None, Path::new("m"), 0.0).unwrap();
        let text: Vec<&str> = notes.iter().map(|n| n.message.as_str()).collect();
        assert_eq!(notes.len(), 2, "{text:?}");
        // the floor is the top row (10 pixels); below the second wall, 4 pixels left and 5 right
        assert!(
            text[0].starts_with("a free area of 5 pixels"),
            "{}",
            text[0]
        );
        assert!(
            text[1].starts_with("a free area of 4 pixels"),
            "{}",
            text[1]
        );
        // under a floor and a wall, `columns` columns of seven pixels each (1.75 square units each)
        let cut_off = |columns: usize| {
            let (floor, wall, column) = (
                ".".repeat(2 * columns),
                "#".repeat(2 * columns),
                ".#".repeat(columns),
            );
            let mut rows = vec![floor.as_str(), wall.as_str()];
            rows.extend(std::iter::repeat_n(column.as_str(), 7));
            to_world(grid(&rows), 0.5, 0.34, None, Path::new("m"), 0.0)
                .unwrap()
                .2
        };
        let notes = cut_off(5);
        assert_eq!(notes.len(), 5, "{notes:?}");
        let notes = cut_off(7);
        assert_eq!(notes.len(), AREAS_NAMED + 1, "{notes:?}");
        assert!(
            notes[AREAS_NAMED].message.starts_with(
                "2 more free areas of at least a square unit (14 pixels, 0.40 m², in all)"
            ),
            "{}",
            notes[AREAS_NAMED].message
        );
    }

    #[test]
    fn nothing_free_is_refused() {
        let e = to_world(
            grid(&["##", "##"]),
            1.0,
            0.34,
            None,
            Path::new("m.pgm"),
            0.0,
        )
        .err()
        .unwrap();
        assert_eq!(e.code, "M005");
    }
}
