//! What an agent observes, laid out in one flat row of `f32`s, and a picture of the room.
//!
//! The row is, in order: the dirt patch (`patch x patch`: 1 where a cleanable cell is still dirty),
//! the obstacle patch (1 where a cell cannot be cleaned: under a solid, outside the room or out of
//! reach), both centred on the agent's cell, aligned with the world's axes, row index growing with
//! `y`; the heading as `(cos, sin)`; every percept of the agent's behavior as a number
//! as last sensed ([`cleansweep_behavior::Mind::percept_numbers`]); and, when asked, one row per teammate of what was last
//! heard from it: `(heard, dx, dy, vacuuming)`, `dx, dy` from the agent to where the message was sent.

use crate::policy::Exchange;
use cleansweep_sim::Sim;

/// Where each part of an observation row lies.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Layout {
    /// The patches' side, in cells (odd, so the agent's cell is the centre).
    pub patch: usize,
    /// How many percepts the behavior has.
    pub percepts: usize,
    /// Teammates whose messages are in the row (0: none).
    pub messages: usize,
}

impl Layout {
    pub fn cells(&self) -> usize {
        self.patch * self.patch
    }
    /// The offsets of the dirt patch, obstacle patch, heading, percepts and messages, and the row's length.
    pub fn offsets(&self) -> [usize; 6] {
        let c = self.cells();
        let heading = 2 * c;
        let percepts = heading + 2;
        let messages = percepts + self.percepts;
        [
            0,
            c,
            heading,
            percepts,
            messages,
            messages + 4 * self.messages,
        ]
    }
    pub fn len(&self) -> usize {
        self.offsets()[5]
    }
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Write agent `a`'s observation of `sim` into `out` (`self.len()` values).
    pub fn write(&self, sim: &Sim<'_>, a: usize, ex: &Exchange, out: &mut [f32]) {
        let o = sim.observe();
        let [_, obstacles, heading, percepts, messages, _] = self.offsets();
        let (nx, ny) = o.world.cells();
        let p = o.positions[a];
        let r = (self.patch / 2) as i64;
        let (ci, cj) = (p.x.floor() as i64, p.y.floor() as i64);
        let cleanable = sim.cleanable();
        let (dirt, rest) = out.split_at_mut(obstacles);
        let blocked = &mut rest[..self.cells()];
        for row in 0..self.patch {
            let j = cj + row as i64 - r;
            for col in 0..self.patch {
                let i = ci + col as i64 - r;
                let k = row * self.patch + col;
                let inside = i >= 0 && j >= 0 && (i as usize) < nx && (j as usize) < ny;
                if inside && cleanable.is_cleanable(i as usize, j as usize) {
                    let cell = j as usize * nx + i as usize;
                    dirt[k] = f32::from(u8::from(o.dirt.is_dirty(cell)));
                    blocked[k] = 0.0;
                } else {
                    dirt[k] = 0.0;
                    blocked[k] = 1.0;
                }
            }
        }
        out[heading] = o.headings[a].x as f32;
        out[heading + 1] = o.headings[a].y as f32;
        for (slot, v) in out[percepts..messages]
            .iter_mut()
            .zip(ex.percepts.iter().chain(std::iter::repeat(&0.0)))
        {
            *slot = *v as f32;
        }
        if self.messages > 0 {
            let m = &mut out[messages..messages + 4 * self.messages];
            m.iter_mut().for_each(|x| *x = 0.0);
            for h in &ex.heard {
                let s = h.sender as usize;
                let row = if s < a { s } else { s.wrapping_sub(1) };
                if s == a || row >= self.messages {
                    continue;
                }
                let d = h.position - p;
                m[4 * row..4 * row + 4].copy_from_slice(&[
                    1.0,
                    d.x as f32,
                    d.y as f32,
                    f32::from(u8::from(h.vacuuming)),
                ]);
            }
        }
    }
}

/// The room as an RGB picture, `scale` pixels per cell, north up: cells that cannot be cleaned dark,
/// dirty cells tan, clean cells white, each robot a red disc with a black line along its heading.
/// Returns `(height, width, pixels)`, the pixels row-major, 3 bytes each.
pub fn render(sim: &Sim<'_>, scale: usize) -> (usize, usize, Vec<u8>) {
    let o = sim.observe();
    let (nx, ny) = o.world.cells();
    let (w, h) = (nx * scale, ny * scale);
    let mut px = vec![0u8; w * h * 3];
    let cleanable = sim.cleanable();
    for j in 0..ny {
        for i in 0..nx {
            let rgb: [u8; 3] = if !cleanable.is_cleanable(i, j) {
                [70, 70, 75]
            } else if o.dirt.is_dirty(j * nx + i) {
                [205, 175, 125]
            } else {
                [248, 248, 245]
            };
            for y in 0..scale {
                let row = h - 1 - (j * scale + y);
                for x in 0..scale {
                    let k = (row * w + i * scale + x) * 3;
                    px[k..k + 3].copy_from_slice(&rgb);
                }
            }
        }
    }
    let rad = o.world.robot_radius() * scale as f64;
    for (p, hd) in o.positions.iter().zip(o.headings) {
        let (cx, cy) = (p.x * scale as f64, p.y * scale as f64);
        let lo_x = (cx - rad).floor().max(0.0) as usize;
        let hi_x = ((cx + rad).ceil() as usize).min(w);
        let lo_y = (cy - rad).floor().max(0.0) as usize;
        let hi_y = ((cy + rad).ceil() as usize).min(h);
        for y in lo_y..hi_y {
            for x in lo_x..hi_x {
                let (dx, dy) = (x as f64 + 0.5 - cx, y as f64 + 0.5 - cy);
                if dx * dx + dy * dy <= rad * rad {
                    // along the heading, within a pixel of its line: the heading mark
                    let along = dx * hd.x + dy * hd.y;
                    let across = (dx * hd.y - dy * hd.x).abs();
                    let rgb = if along > 0.0 && across < 0.75 {
                        [20, 20, 20]
                    } else {
                        [210, 40, 40]
                    };
                    let k = ((h - 1 - y) * w + x) * 3;
                    px[k..k + 3].copy_from_slice(&rgb);
                }
            }
        }
    }
    (h, w, px)
}
