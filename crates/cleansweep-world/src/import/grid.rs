//! An occupancy grid (free, or not: occupied and unknown alike) made into a world: the floor is the
//! largest 4-connected free area of the grid (a robot placed anywhere else could not reach it), the
//! grid is cropped to that floor plus one pixel, and every other pixel becomes solid, merged into
//! boxes (runs along each row, stacked while the rows below repeat them).

use super::{round6, ImportError};
use crate::file::WorldFile;
use crate::shape::Polygon;
use std::path::Path;

/// A grid of pixels, row 0 at the top (as images are stored); `free[j * nx + i]`.
pub struct Occupancy {
    pub nx: usize,
    pub ny: usize,
    pub free: Vec<bool>,
}

/// Where the world's `(0, 0)` lies in the map, in pixels from the image's lower-left corner, and how
/// many pixels the world keeps: what an importer writes beside the world so a user can map back.
pub struct Crop {
    pub x0: usize,
    pub y0: usize,
    pub nx: usize,
    pub ny: usize,
}

/// The largest 4-connected set of free pixels (the others are set to not free), and its bounding box
/// (`i0, j0, i1, j1`, exclusive ends, image rows). `None` when nothing is free.
fn keep_largest_floor(g: &mut Occupancy) -> Option<(usize, usize, usize, usize)> {
    let (nx, ny) = (g.nx, g.ny);
    let mut label = vec![0u32; nx * ny];
    let mut best = (0u32, 0usize);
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
    Some((i0, j0, i1, j1))
}

/// The world of an occupancy grid whose pixels are `pixel` units wide, and where it came from in the
/// grid. `name` and `metres_per_unit` go into the world file.
pub fn to_world(
    mut g: Occupancy,
    pixel: f64,
    metres_per_unit: f64,
    name: Option<String>,
    path: &Path,
) -> Result<(WorldFile, Crop), ImportError> {
    let Some((i0, j0, i1, j1)) = keep_largest_floor(&mut g) else {
        return Err(ImportError::new(
            "M005",
            path,
            "the map has no free pixel: nothing is floor".into(),
        )
        .hint("check `negate` and the thresholds: free is light (occupancy below free_thresh)"));
    };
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
    Ok((file, crop))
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
        }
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
        let (f, crop) = to_world(g, 1.0, 0.34, None, Path::new("m")).unwrap();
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

    #[test]
    fn nothing_free_is_refused() {
        let e = to_world(grid(&["##", "##"]), 1.0, 0.34, None, Path::new("m.pgm"))
            .err()
            .unwrap();
        assert_eq!(e.code, "M005");
    }
}
