//! The room: a walled rectangle `[0, width] x [0, height]` with circular obstacles, and the robot
//! body constants of `SIMULATION.md` (radius 0.5, swath 1.0, maximum speed 1.0 unit per time unit).

use crate::actors::Cast;
use crate::geometry::Vec2;
use crate::shape::{edges_of, Edge, Polygon, Region, Wall};
use serde::{Deserialize, Serialize};

/// A circular obstacle.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Circle {
    pub x: f64,
    pub y: f64,
    pub r: f64,
}

impl Circle {
    #[inline]
    pub fn centre(&self) -> Vec2 {
        Vec2::new(self.x, self.y)
    }
}

/// What a solid circle is (WORLDS.md: `kind`, `fragile`). The paper's circles are neither.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct SolidInfo {
    pub kind: Option<String>,
    pub fragile: bool,
}

/// A circle as `world.json` writes it: `x`, `y`, `r`, and `kind` and `fragile` when it has them.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CircleRecord {
    pub x: f64,
    pub y: f64,
    pub r: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub kind: Option<String>,
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub fragile: bool,
}

fn circle_key(c: &Circle) -> [u64; 3] {
    [c.x.to_bits(), c.y.to_bits(), c.r.to_bits()]
}

/// What can be wrong with a world.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum WorldError {
    #[error("world: {field} must be {what}, got {value}")]
    BadDimension {
        field: &'static str,
        what: &'static str,
        value: f64,
    },
    #[error("world: obstacle {index} at ({x}, {y}) with radius {r} {why}")]
    BadObstacle {
        index: usize,
        x: f64,
        y: f64,
        r: f64,
        why: &'static str,
    },
    #[error("world: {0}")]
    Other(String),
}

/// The obstacles that [`World::near`] gives, in `x` order: a unit square's short list (indices into
/// the obstacles sorted by `x`), or a run of those sorted obstacles (a wide list, or a strip).
#[derive(Clone, Debug)]
pub enum Near<'a> {
    Listed(std::slice::Iter<'a, u32>, &'a [Circle]),
    Strip(std::slice::Iter<'a, Circle>),
}

impl<'a> Iterator for Near<'a> {
    type Item = &'a Circle;

    #[inline]
    fn next(&mut self) -> Option<&'a Circle> {
        match self {
            Near::Listed(listed, by_x) => listed.next().map(|&k| &by_x[k as usize]),
            Near::Strip(strip) => strip.next(),
        }
    }

    #[inline]
    fn size_hint(&self) -> (usize, Option<usize>) {
        match self {
            Near::Listed(listed, _) => listed.size_hint(),
            Near::Strip(strip) => strip.size_hint(),
        }
    }
}

impl ExactSizeIterator for Near<'_> {}

/// A room with obstacles. Immutable during a run; the dirt lives in [`crate::DirtGrid`].
///
/// The fields are private and there is one way in, [`World::new`] (serde's `Deserialize` goes through it
/// too, via [`WorldData`]): the collision index is built from the obstacles once, and nothing can change
/// the obstacles afterwards, so a world can never disagree with its own index.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(try_from = "WorldData")]
pub struct World {
    width: f64,
    height: f64,
    cell_size: f64,
    robot_radius: f64,
    swath_width: f64,
    max_speed: f64,
    obstacles: Vec<Circle>,
    /// Per circle, what it is (empty: nothing is said of any).
    circle_info: Vec<SolidInfo>,
    /// The fragile circles' `(x, y, r)` bits, sorted: an impact asks whether the circle it met is fragile.
    fragile_circles: Vec<[u64; 3]>,
    /// Whether any polygon is fragile (so that a world without fragile solids is told at once).
    fragile_polygons: bool,
    walls: Vec<Wall>,
    polygons: Vec<Polygon>,
    /// Named areas (not solids); a point's region is the first listed that contains it.
    regions: Vec<Region>,
    /// Where a robot recharges (WORLDS.md `[dock]`), if anywhere.
    dock: Option<Vec2>,
    /// The people, pets and clutter of the household (WORLDS.md "Actors"); empty in the paper's room.
    cast: Cast,
    /// How big a unit is and how long a time unit lasts (WORLDS.md; for reports, not for the physics).
    metres_per_unit: f64,
    seconds_per_time_unit: f64,
    /// The walls' and polygons' edges ([`crate::shape`]), and per unit square the indices of those
    /// within [`EDGE_REACH`] of it (`edge_start[k]..edge_start[k + 1]` indexes `edge_local`).
    edges: Vec<Edge>,
    edge_start: Vec<u32>,
    edge_local: Vec<u32>,
    /// The same within [`WIDE_REACH`], built only for worlds with people or pets.
    wide_start: Vec<u32>,
    wide_local: Vec<u32>,
    /// The obstacles' lists within [`WIDE_REACH`], as `local` (only for worlds with people or pets).
    wide_circle_start: Vec<u32>,
    wide_circles: Vec<Circle>,

    /// Per unit square, the polygons whose bounding box covers it (`poly_start[k]..poly_start[k + 1]`
    /// indexes `poly_local`).
    poly_start: Vec<u32>,
    poly_local: Vec<u32>,
    /// The obstacles sorted by centre `x`, for range queries ([`World::near_x`]).
    by_x: Vec<Circle>,
    r_max: f64,
    /// Per unit square of the room, the obstacles whose disc grown by [`LOCAL_REACH`] touches it, as
    /// indices into `by_x` (compressed rows: `local_start[k]..local_start[k + 1]` indexes `local`). See
    /// [`World::near`]. (Indices, not copies: in a big room a square lists one or two circles, and
    /// 24-byte copies made the lists six times as big: 29 MB at 1024 x 1024.)
    local_start: Vec<u32>,
    local: Vec<u32>,
    /// The unit squares (and dirt cells) along `x` and `y`: the width and height as whole numbers, kept
    /// because a float's conversion to `usize` costs about ten instructions and the lookups ask often.
    squares: (usize, usize),
}

/// A world's defining data, as it is serialized: what [`World::new`] takes. Deserializing a [`World`]
/// reads this and builds the world (and its index) through the constructor.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct WorldData {
    pub width: f64,
    pub height: f64,
    #[serde(default = "one")]
    pub cell_size: f64,
    #[serde(default = "robot_radius")]
    pub robot_radius: f64,
    #[serde(default = "swath_width")]
    pub swath_width: f64,
    #[serde(default = "max_speed")]
    pub max_speed: f64,
    pub obstacles: Vec<CircleRecord>,
    #[serde(default)]
    pub walls: Vec<Wall>,
    #[serde(default)]
    pub polygons: Vec<Polygon>,
    #[serde(default)]
    pub regions: Vec<Region>,
    #[serde(default = "metres_per_unit")]
    pub metres_per_unit: f64,
    #[serde(default = "seconds_per_time_unit")]
    pub seconds_per_time_unit: f64,
    /// Where a robot recharges: `{"x", "y"}`, or null.
    #[serde(default)]
    pub dock: Option<Dock>,
    /// Extra: the people, pets and clutter as the world file gave them (what `--world run/world.json`
    /// runs again); the run's own record of them is world.json's `actors` and `clutter`.
    #[serde(default, skip_serializing_if = "Cast::is_empty")]
    pub cast: Cast,
}

/// A dock's place, as world.json writes it.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Dock {
    pub x: f64,
    pub y: f64,
}

/// A household robot vacuum's diameter, in metres (WORLDS.md's default unit).
pub const METRES_PER_UNIT: f64 = 0.34;

fn metres_per_unit() -> f64 {
    METRES_PER_UNIT
}
fn seconds_per_time_unit() -> f64 {
    METRES_PER_UNIT / 0.3
}

fn one() -> f64 {
    1.0
}
fn robot_radius() -> f64 {
    ROBOT_RADIUS
}
fn swath_width() -> f64 {
    SWATH_WIDTH
}
fn max_speed() -> f64 {
    MAX_SPEED
}

impl TryFrom<WorldData> for World {
    type Error = WorldError;
    fn try_from(d: WorldData) -> Result<World, WorldError> {
        let body = [
            ("cell_size", d.cell_size, 1.0),
            ("robot_radius", d.robot_radius, ROBOT_RADIUS),
            ("swath_width", d.swath_width, SWATH_WIDTH),
            ("max_speed", d.max_speed, MAX_SPEED),
        ];
        for (field, value, fixed) in body {
            if value != fixed {
                return Err(WorldError::Other(format!(
                    "{field} is fixed at {fixed} by the contract (SIMULATION.md), got {value}"
                )));
            }
        }
        let circles = d
            .obstacles
            .iter()
            .map(|c| Circle {
                x: c.x,
                y: c.y,
                r: c.r,
            })
            .collect();
        let info = d
            .obstacles
            .into_iter()
            .map(|c| SolidInfo {
                kind: c.kind,
                fragile: c.fragile,
            })
            .collect();
        World::with_solids(d.width, d.height, circles, d.walls, d.polygons).and_then(|w| {
            w.with_circle_info(info)?
                .with_regions(d.regions)
                .with_units(d.metres_per_unit, d.seconds_per_time_unit)?
                .with_dock(d.dock.map(|k| Vec2::new(k.x, k.y)))?
                .with_cast(d.cast)
        })
    }
}

/// Serialised as its [`WorldData`], made from a borrow: serde's `into` would clone the whole world first,
/// its collision index with it (hundreds of MB in a 4096-unit building).
impl Serialize for World {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        WorldData::from(self).serialize(serializer)
    }
}

impl From<&World> for WorldData {
    fn from(w: &World) -> WorldData {
        WorldData {
            width: w.width,
            height: w.height,
            cell_size: w.cell_size,
            robot_radius: w.robot_radius,
            swath_width: w.swath_width,
            max_speed: w.max_speed,
            obstacles: w
                .obstacles
                .iter()
                .enumerate()
                .map(|(k, c)| {
                    let info = w.circle_info.get(k).cloned().unwrap_or_default();
                    CircleRecord {
                        x: c.x,
                        y: c.y,
                        r: c.r,
                        kind: info.kind,
                        fragile: info.fragile,
                    }
                })
                .collect(),
            walls: w.walls.clone(),
            polygons: w.polygons.clone(),
            regions: w.regions.clone(),
            metres_per_unit: w.metres_per_unit,
            seconds_per_time_unit: w.seconds_per_time_unit,
            dock: w.dock.map(|p| Dock { x: p.x, y: p.y }),
            cast: w.cast.clone(),
        }
    }
}

/// The edges [`World::near_edges`] yields: a square's short list, or every edge whose box grown by the
/// reach holds the point.
pub enum NearEdges<'a> {
    Listed {
        indices: std::slice::Iter<'a, u32>,
        edges: &'a [Edge],
    },
    Scan {
        edges: std::slice::Iter<'a, Edge>,
        p: Vec2,
        reach: f64,
    },
}

impl<'a> Iterator for NearEdges<'a> {
    type Item = &'a Edge;

    #[inline]
    fn next(&mut self) -> Option<&'a Edge> {
        match self {
            NearEdges::Listed { indices, edges } => indices.next().map(|&i| &edges[i as usize]),
            NearEdges::Scan { edges, p, reach } => edges.find(|e| {
                let g = *reach + e.half;
                p.x >= e.a.x.min(e.b.x) - g
                    && p.x <= e.a.x.max(e.b.x) + g
                    && p.y >= e.a.y.min(e.b.y) - g
                    && p.y <= e.a.y.max(e.b.y) + g
            }),
        }
    }
}

/// The largest reach that [`World::near`] answers from its per-square lists.
pub const LOCAL_REACH: f64 = 2.5;

/// Lists per square (a unit square of the world, a bucket of the team's grid), as compressed rows (where each square's list starts, one more for the end, and
/// the lists one after another): `visit(put)` calls `put(square, item)` for every item of every square,
/// in the order the lists keep. It is called twice, to count and then to fill in place, so that no square
/// gets a list of its own while they are built (a big room has a million squares).
pub(crate) fn square_lists<T: Copy + Default>(
    squares: usize,
    visit: impl Fn(&mut dyn FnMut(usize, T)),
) -> (Vec<u32>, Vec<T>) {
    let (mut start, mut lists) = (Vec::new(), Vec::new());
    square_lists_into(squares, visit, &mut start, &mut lists);
    (start, lists)
}

/// [`square_lists`] into `start` and `lists`, whose memory is reused (the team's grid rebuilds them every
/// tick). Each square's start serves as its cursor while the lists are filled, and is then moved back
/// one square: no other list is made.
pub(crate) fn square_lists_into<T: Copy + Default>(
    squares: usize,
    visit: impl Fn(&mut dyn FnMut(usize, T)),
    start: &mut Vec<u32>,
    lists: &mut Vec<T>,
) {
    start.clear();
    start.resize(squares + 1, 0);
    visit(&mut |k, _| start[k + 1] += 1);
    for k in 0..squares {
        start[k + 1] += start[k];
    }
    lists.clear();
    lists.resize(start[squares] as usize, T::default());
    // start[k] runs through square k's places; when all are filled it stands at square k + 1's start
    visit(&mut |k, item| {
        lists[start[k] as usize] = item;
        start[k] += 1;
    });
    start.copy_within(..squares, 1);
    start[0] = 0;
}

/// Call `f(k)` for each unit square `k` (row-major over `nx` x `ny`) that circle `o` grown by `reach`
/// touches.
/// Square `k`'s list in compressed rows: `start[k]..start[k + 1]` indexes `list`.
#[inline(always)]
fn row<'a, T>(start: &[u32], list: &'a [T], k: usize) -> &'a [T] {
    &list[start[k] as usize..start[k + 1] as usize]
}

fn squares_touched(o: &Circle, reach: f64, nx: usize, ny: usize, mut f: impl FnMut(usize)) {
    let grown = o.r + reach;
    let i0 = ((o.x - grown).floor().max(0.0) as usize).min(nx);
    let i1 = ((o.x + grown).ceil().max(0.0) as usize).min(nx);
    let j0 = ((o.y - grown).floor().max(0.0) as usize).min(ny);
    let j1 = ((o.y + grown).ceil().max(0.0) as usize).min(ny);
    for j in j0..j1 {
        for i in i0..i1 {
            // distance from the centre to the unit square [i, i+1] x [j, j+1]
            let dx = (i as f64 - o.x).max(0.0).max(o.x - (i + 1) as f64);
            let dy = (j as f64 - o.y).max(0.0).max(o.y - (j + 1) as f64);
            if dx * dx + dy * dy <= grown * grown {
                f(j * nx + i);
            }
        }
    }
}

/// The largest reach that [`World::near_edges`] answers from its per-square lists: what motion (a radius
/// and a move of at most 1, which rounding may make a hair longer) and find-obstacle (range 1) need. Shorter than [`LOCAL_REACH`] because an edge
/// test costs more than a circle test and a polygon has many edges.
pub const EDGE_REACH: f64 = 1.6;
/// The reach of the wider lists for people and pets: a person's radius and a sub-step of two units.
pub const WIDE_REACH: f64 = 2.8;

/// The spacing of the points whose squares [`World::sweep_clear`] looks at (at most
/// `2 * (EDGE_REACH - robot_radius)`).
pub const SIGHT_STEP: f64 = 2.0;

/// The robot body constants of the contract.
pub const ROBOT_RADIUS: f64 = 0.5;
pub const SWATH_WIDTH: f64 = 1.0;
pub const MAX_SPEED: f64 = 1.0;

impl World {
    /// An empty walled room of whole-unit size.
    pub fn empty(width: f64, height: f64) -> Result<World, WorldError> {
        World::new(width, height, Vec::new())
    }

    /// A room with the given obstacles, checked.
    pub fn new(width: f64, height: f64, obstacles: Vec<Circle>) -> Result<World, WorldError> {
        World::with_solids(width, height, obstacles, Vec::new(), Vec::new())
    }

    /// A room with circles, thick walls and solid polygons, checked and indexed.
    pub fn with_solids(
        width: f64,
        height: f64,
        obstacles: Vec<Circle>,
        walls: Vec<Wall>,
        polygons: Vec<Polygon>,
    ) -> Result<World, WorldError> {
        let mut w = World {
            width,
            height,
            cell_size: 1.0,
            robot_radius: ROBOT_RADIUS,
            swath_width: SWATH_WIDTH,
            max_speed: MAX_SPEED,
            by_x: Vec::new(),
            r_max: 0.0,
            local_start: Vec::new(),
            local: Vec::new(),
            squares: (width as usize, height as usize),
            obstacles,
            circle_info: Vec::new(),
            fragile_circles: Vec::new(),
            fragile_polygons: polygons.iter().any(|p| p.fragile),
            edges: crate::shape::edges_of(&walls, &polygons),
            walls,
            polygons,
            regions: Vec::new(),
            dock: None,
            cast: Cast::default(),
            metres_per_unit: METRES_PER_UNIT,
            seconds_per_time_unit: METRES_PER_UNIT / 0.3,
            edge_start: Vec::new(),
            edge_local: Vec::new(),
            wide_start: Vec::new(),
            wide_local: Vec::new(),
            wide_circle_start: Vec::new(),
            wide_circles: Vec::new(),
            poly_start: Vec::new(),
            poly_local: Vec::new(),
        };
        w.validate()?;
        w.by_x = w.obstacles.clone();
        w.by_x
            .sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
        w.r_max = w.obstacles.iter().map(|o| o.r).fold(0.0, f64::max);
        w.build_local();
        w.build_edge_index();
        w.build_polygon_index();
        Ok(w)
    }

    /// The room's width (units).
    #[inline]
    pub fn width(&self) -> f64 {
        self.width
    }
    /// The room's height (units).
    #[inline]
    pub fn height(&self) -> f64 {
        self.height
    }
    /// The dirt grid's cell side (1 unit).
    #[inline]
    pub fn cell_size(&self) -> f64 {
        self.cell_size
    }
    /// The robot's radius (0.5 units).
    #[inline]
    pub fn robot_radius(&self) -> f64 {
        self.robot_radius
    }
    /// The vacuum's swath (1 unit wide, centred on the robot).
    #[inline]
    pub fn swath_width(&self) -> f64 {
        self.swath_width
    }
    /// The maximum speed (1 unit per time unit).
    #[inline]
    pub fn max_speed(&self) -> f64 {
        self.max_speed
    }
    /// The obstacles, in the order they were given.
    #[inline]
    pub fn obstacles(&self) -> &[Circle] {
        &self.obstacles
    }
    /// The thick walls.
    #[inline]
    pub fn walls(&self) -> &[Wall] {
        &self.walls
    }
    /// The solid polygons.
    #[inline]
    pub fn polygons(&self) -> &[Polygon] {
        &self.polygons
    }
    /// The same world with named regions (they are not solids: nothing to index).
    /// The same world with what each circle is (one entry per circle, in order).
    pub fn with_circle_info(mut self, info: Vec<SolidInfo>) -> Result<World, WorldError> {
        if !info.is_empty() && info.len() != self.obstacles.len() {
            return Err(WorldError::Other(format!(
                "{} circle descriptions for {} circles",
                info.len(),
                self.obstacles.len()
            )));
        }
        self.fragile_circles = self
            .obstacles
            .iter()
            .zip(&info)
            .filter(|(_, i)| i.fragile)
            .map(|(c, _)| circle_key(c))
            .collect();
        self.fragile_circles.sort_unstable();
        self.circle_info = if info.iter().all(|i| *i == SolidInfo::default()) {
            Vec::new()
        } else {
            info
        };
        Ok(self)
    }

    /// What circle `k` is (its kind, whether it is fragile).
    pub fn circle_info(&self, k: usize) -> SolidInfo {
        self.circle_info.get(k).cloned().unwrap_or_default()
    }

    /// Whether `c` (one of the world's circles) is fragile.
    #[inline]
    pub fn is_fragile(&self, c: &Circle) -> bool {
        !self.fragile_circles.is_empty()
            && self.fragile_circles.binary_search(&circle_key(c)).is_ok()
    }

    /// The gap from `p` to the surface of the nearest fragile solid (a circle or polygon marked `fragile`)
    /// whose surface lies within `reach` of `p`, if any; `None` at once in a world without fragile solids.
    pub fn fragile_within(&self, p: Vec2, reach: f64) -> Option<f64> {
        if self.fragile_circles.is_empty() && !self.fragile_polygons {
            return None;
        }
        let mut best: Option<f64> = None;
        let mut keep = |gap: f64| {
            if gap <= reach && best.is_none_or(|b| gap < b) {
                best = Some(gap);
            }
        };
        if !self.fragile_circles.is_empty() {
            for o in self.near(p, reach) {
                if self.is_fragile(o) {
                    keep((p - o.centre()).norm() - o.r);
                }
            }
        }
        if self.fragile_polygons {
            for e in self.near_edges(p, reach).filter(|e| e.fragile) {
                keep((p - e.nearest(p)).norm() - e.half);
            }
        }
        best
    }

    /// The same world with a dock at `at` (a robot must fit there), or none.
    pub fn with_dock(mut self, at: Option<Vec2>) -> Result<World, WorldError> {
        if let Some(p) = at {
            if !(p.x.is_finite() && p.y.is_finite() && self.robot_fits(p, 0.0)) {
                return Err(WorldError::Other(format!(
                    "the dock at ({}, {}) is where a robot does not fit",
                    p.x, p.y
                )));
            }
        }
        self.dock = at;
        Ok(self)
    }

    /// Where a robot recharges, if anywhere.
    #[inline]
    pub fn dock(&self) -> Option<Vec2> {
        self.dock
    }

    /// The household's people, pets and clutter (empty in the paper's room).
    #[inline]
    pub fn cast(&self) -> &Cast {
        &self.cast
    }

    /// The same world with its cast, checked against its walls and regions.
    pub fn with_cast(mut self, cast: Cast) -> Result<World, WorldError> {
        if let Some((who, why)) = self.cast_problems(&cast).into_iter().next() {
            return Err(WorldError::Other(format!("{who}: {why}")));
        }
        self.set_cast(cast);
        Ok(self)
    }

    /// What is wrong with `cast` in this world, as `(which, why)`: a route's waypoint where the person does
    /// not fit, a leg that crosses (or brushes) a wall, a clutter region that does not exist.
    pub fn cast_problems(&self, cast: &Cast) -> Vec<(String, String)> {
        let world = self;
        let mut out = Vec::new();
        let walls = edges_of(world.walls(), &[]);
        for (k, p) in cast.people.iter().enumerate() {
            let who = format!("person {} (`{}`)", k + 1, p.name);
            let at = |q: &[f64; 2]| Vec2::new(q[0], q[1]);
            for (i, q) in p.route.iter().enumerate() {
                if !world.fits(at(q), p.radius, 0.0) {
                    out.push((
                        who.clone(),
                        format!(
                            "waypoint {} ({}, {}) is where a person of radius {} does not fit",
                            i + 1,
                            q[0],
                            q[1],
                            p.radius
                        ),
                    ));
                }
            }
            let n = p.route.len();
            for i in 0..if n > 1 { n } else { 0 } {
                let (a, b) = (at(&p.route[i]), at(&p.route[(i + 1) % n]));
                if let Some(e) = walls.iter().find(|e| {
                    let reach = e.half + p.radius;
                    e.dist2_to_segment(a, b) < reach * reach
                }) {
                    out.push((
                        who.clone(),
                        format!(
                            "the leg from waypoint {} to {} ({}, {}) -> ({}, {}) crosses or brushes the wall through ({}, {}); legs are walked straight, so route the person through the door with a waypoint on each side",
                            i + 1,
                            (i + 1) % n + 1,
                            a.x,
                            a.y,
                            b.x,
                            b.y,
                            e.a.x,
                            e.a.y
                        ),
                    ));
                }
            }
        }
        for (k, c) in cast.clutter.iter().enumerate() {
            if let Some(r) = &c.region {
                if !world.regions().iter().any(|g| &g.name == r) {
                    let names: Vec<&str> =
                        world.regions().iter().map(|g| g.name.as_str()).collect();
                    out.push((
                        format!("clutter {}", k + 1),
                        format!(
                            "no region is named `{r}` (the world has {})",
                            if names.is_empty() {
                                "none".to_string()
                            } else {
                                names.join(", ")
                            }
                        ),
                    ));
                }
            }
        }
        out
    }

    pub(crate) fn set_cast(&mut self, cast: Cast) {
        let moving = cast.actor_count() > 0;
        self.cast = cast;
        if moving {
            self.build_wide_index();
        }
    }

    pub fn with_regions(mut self, regions: Vec<Region>) -> World {
        self.regions = regions;
        self
    }

    /// The same world with its scale: metres per unit, seconds per time unit (both positive).
    pub fn with_units(
        mut self,
        metres_per_unit: f64,
        seconds_per_time_unit: f64,
    ) -> Result<World, WorldError> {
        for (field, v) in [
            ("metres_per_unit", metres_per_unit),
            ("seconds_per_time_unit", seconds_per_time_unit),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(WorldError::BadDimension {
                    field,
                    what: "a positive number",
                    value: v,
                });
            }
        }
        self.metres_per_unit = metres_per_unit;
        self.seconds_per_time_unit = seconds_per_time_unit;
        Ok(self)
    }

    /// Metres per unit (default 0.34, a household robot vacuum's diameter).
    #[inline]
    pub fn metres_per_unit(&self) -> f64 {
        self.metres_per_unit
    }

    /// Seconds per time unit (default `metres_per_unit / 0.3`: a vacuum at 0.3 m/s).
    #[inline]
    pub fn seconds_per_time_unit(&self) -> f64 {
        self.seconds_per_time_unit
    }

    /// The named regions, in the order given.
    #[inline]
    pub fn regions(&self) -> &[Region] {
        &self.regions
    }

    /// The index of the first region containing `p`, if any.
    pub fn region_at(&self, p: Vec2) -> Option<usize> {
        self.regions.iter().position(|r| r.contains(p))
    }

    /// Every edge of the walls and polygons.
    #[inline]
    pub fn edges(&self) -> &[Edge] {
        &self.edges
    }

    /// The edges whose surface may lie within `reach` of `p`: the short list of `p`'s unit square
    /// for `reach <= EDGE_REACH`, else every edge whose box comes that near.
    pub fn near_edges(&self, p: Vec2, reach: f64) -> NearEdges<'_> {
        let (start, lists) = if reach <= EDGE_REACH {
            (&self.edge_start, &self.edge_local)
        } else {
            (&self.wide_start, &self.wide_local)
        };
        let listed = self
            .square(p)
            .filter(|_| reach <= WIDE_REACH && !start.is_empty());
        if let Some(k) = listed {
            NearEdges::Listed {
                indices: row(start, lists, k).iter(),
                edges: &self.edges,
            }
        } else {
            NearEdges::Scan {
                edges: self.edges.iter(),
                p,
                reach,
            }
        }
    }

    /// Whether a robot's disc can sweep straight from `a` to `b` without touching a circle or a wall's or
    /// polygon's edge (`slack` of tolerance; the room's walls are not checked). The one line-of-sight
    /// query: detect-dirt's `visible_only` and the planner's "in plain view" both use it.
    ///
    /// Inside the room it looks only at the unit squares of points every [`SIGHT_STEP`] along the
    /// segment: a solid within a robot radius of the segment is within `robot_radius + SIGHT_STEP / 2`
    /// (at most [`EDGE_REACH`]) of one of those points, so it is in that point's short lists. The cost
    /// grows with the segment's length and the solids near it, not with the world's size.
    pub fn sweep_clear(&self, a: Vec2, b: Vec2, slack: f64) -> bool {
        let rr = self.robot_radius;
        self.visit_near_segment(
            a,
            b,
            |o| {
                let reach = o.r + rr - slack;
                crate::geometry::segment_dist2(a, b, o.centre()) >= reach * reach
            },
            |e| {
                let reach = e.half + rr - slack;
                e.dist2_to_segment(a, b) >= reach * reach
            },
        )
    }

    /// Visit every circle and edge that may come within a robot radius of the segment `a`-`b` (some more
    /// than once), until a visitor returns `false`; returns whether none did. Inside the room it looks only
    /// at the short lists of the unit squares of points every [`SIGHT_STEP`] along the segment (see
    /// [`World::sweep_clear`]); a segment that leaves the room gets every solid of its strip.
    pub fn visit_near_segment(
        &self,
        a: Vec2,
        b: Vec2,
        mut circle: impl FnMut(&Circle) -> bool,
        mut edge: impl FnMut(&Edge) -> bool,
    ) -> bool {
        if self.square(a).is_none() || self.square(b).is_none() || self.local_start.is_empty() {
            let rr = self.robot_radius;
            return self
                .near_x(a.x.min(b.x) - rr, a.x.max(b.x) + rr)
                .iter()
                .all(&mut circle)
                && self.edges.iter().all(&mut edge);
        }
        let steps = ((b - a).norm() / SIGHT_STEP).ceil().max(1.0) as usize;
        let (nx, ny) = self.squares;
        let mut last = usize::MAX;
        for k in 0..=steps {
            let q = a + (b - a) * (k as f64 / steps as f64);
            let sq = ((q.y as u32 as usize).min(ny - 1)) * nx + (q.x as u32 as usize).min(nx - 1);
            if sq == last {
                continue;
            }
            last = sq;
            if !row(&self.local_start, &self.local, sq)
                .iter()
                .all(|&k| circle(&self.by_x[k as usize]))
            {
                return false;
            }
            if !self.edge_start.is_empty() {
                let listed = row(&self.edge_start, &self.edge_local, sq);
                if !listed.iter().all(|&i| edge(&self.edges[i as usize])) {
                    return false;
                }
            }
        }
        true
    }

    /// [`World::sweep_clear`] by looking at every solid near the segment's strip: the reference the
    /// short-list version is tested against, and the answer for segments leaving the room.
    pub fn sweep_clear_scan(&self, a: Vec2, b: Vec2, slack: f64) -> bool {
        let rr = self.robot_radius;
        self.near_x(a.x.min(b.x) - rr, a.x.max(b.x) + rr)
            .iter()
            .all(|o| {
                let reach = o.r + rr - slack;
                crate::geometry::segment_dist2(a, b, o.centre()) >= reach * reach
            })
            && self.edges.iter().all(|e| {
                let reach = e.half + rr - slack;
                e.dist2_to_segment(a, b) >= reach * reach
            })
    }

    /// Whether `p` is inside a solid polygon (looking only at the polygons whose box covers `p`'s unit
    /// square).
    pub fn inside_polygon(&self, p: Vec2) -> bool {
        let Some(k) = self.square(p).filter(|_| !self.poly_start.is_empty()) else {
            return self.polygons.iter().any(|poly| poly.contains(p));
        };
        row(&self.poly_start, &self.poly_local, k)
            .iter()
            .any(|&i| self.polygons[i as usize].contains(p))
    }

    fn build_polygon_index(&mut self) {
        if self.polygons.is_empty() {
            return;
        }
        let (nx, ny) = self.cells();
        let mut counts = vec![0u32; nx * ny];
        let boxes: Vec<(usize, usize, usize, usize)> = self
            .polygons
            .iter()
            .map(|poly| {
                let (lo, hi) = poly.bounds();
                let (x0, y0, x1, y1) = (lo.x, lo.y, hi.x, hi.y);
                let i0 = (x0.floor().max(0.0) as usize).min(nx);
                let i1 = ((x1.floor() as usize) + 1).min(nx);
                let j0 = (y0.floor().max(0.0) as usize).min(ny);
                let j1 = ((y1.floor() as usize) + 1).min(ny);
                (i0, i1, j0, j1)
            })
            .collect();
        for &(i0, i1, j0, j1) in &boxes {
            for j in j0..j1 {
                for c in &mut counts[j * nx + i0..j * nx + i1] {
                    *c += 1;
                }
            }
        }
        self.poly_start = Vec::with_capacity(nx * ny + 1);
        let mut total = 0u32;
        for c in &counts {
            self.poly_start.push(total);
            total += c;
        }
        self.poly_start.push(total);
        self.poly_local = vec![0; total as usize];
        let mut fill = self.poly_start[..nx * ny].to_vec();
        for (k, &(i0, i1, j0, j1)) in boxes.iter().enumerate() {
            for j in j0..j1 {
                for i in i0..i1 {
                    let f = &mut fill[j * nx + i];
                    self.poly_local[*f as usize] = k as u32;
                    *f += 1;
                }
            }
        }
    }

    fn build_edge_index(&mut self) {
        (self.edge_start, self.edge_local) = self.edge_lists(EDGE_REACH);
    }

    /// Per unit square, the edges within `reach` of it, as compressed rows (`start`, `local`).
    fn edge_lists(&self, reach: f64) -> (Vec<u32>, Vec<u32>) {
        let (nx, ny) = self.cells();
        square_lists(nx * ny, |put| {
            for (k, e) in self.edges.iter().enumerate() {
                let g = e.half + reach;
                let i0 = ((e.a.x.min(e.b.x) - g).floor().max(0.0) as usize).min(nx);
                let i1 = ((e.a.x.max(e.b.x) + g).ceil().max(0.0) as usize).min(nx);
                let j0 = ((e.a.y.min(e.b.y) - g).floor().max(0.0) as usize).min(ny);
                let j1 = ((e.a.y.max(e.b.y) + g).ceil().max(0.0) as usize).min(ny);
                for j in j0..j1 {
                    for i in i0..i1 {
                        // the square's centre within g + half its diagonal of the segment
                        let c = Vec2::new(i as f64 + 0.5, j as f64 + 0.5);
                        let reach = g + std::f64::consts::FRAC_1_SQRT_2;
                        if e.dist2(c) <= reach * reach {
                            put(j * nx + i, k as u32);
                        }
                    }
                }
            }
        })
    }

    /// Build the wider per-square edge and obstacle lists that people and pets use (they move farther
    /// per sub-step than a robot per time unit: see [`WIDE_REACH`]). Only worlds with actors pay for them.
    pub(crate) fn build_wide_index(&mut self) {
        if !self.edges.is_empty() {
            (self.wide_start, self.wide_local) = self.edge_lists(WIDE_REACH);
        }
        (self.wide_circle_start, self.wide_circles) = self.circle_lists(WIDE_REACH, |_, o| *o);
    }

    fn validate(&self) -> Result<(), WorldError> {
        for (field, v) in [("width", self.width), ("height", self.height)] {
            if !(v.is_finite() && (2.0..=4096.0).contains(&v) && v.fract() == 0.0) {
                return Err(WorldError::BadDimension {
                    field,
                    what: "a whole number of units in 2..=4096",
                    value: v,
                });
            }
        }
        for (index, o) in self.obstacles.iter().enumerate() {
            let bad = |why| WorldError::BadObstacle {
                index,
                x: o.x,
                y: o.y,
                r: o.r,
                why,
            };
            if !(o.x.is_finite() && o.y.is_finite() && o.r.is_finite()) {
                return Err(bad("is not finite"));
            }
            if o.r <= 0.0 {
                return Err(bad("has a radius that is not positive"));
            }
            if o.x < 0.0 || o.y < 0.0 || o.x > self.width || o.y > self.height {
                return Err(bad("has its centre outside the room"));
            }
        }
        let inside = |p: &[f64; 2]| {
            p[0].is_finite()
                && p[1].is_finite()
                && (0.0..=self.width).contains(&p[0])
                && (0.0..=self.height).contains(&p[1])
        };
        // a wall's or polygon's points: enough of them, all in the room
        let points = |what: &str, k: usize, pts: &[[f64; 2]], least: usize| {
            if pts.len() < least {
                return Err(WorldError::Other(format!(
                    "{what} {k} has {} point(s); a {what} needs at least {least}",
                    pts.len()
                )));
            }
            match pts.iter().find(|p| !inside(p)) {
                Some(p) => Err(WorldError::Other(format!(
                    "{what} {k} has the point ({}, {}) outside the room",
                    p[0], p[1]
                ))),
                None => Ok(()),
            }
        };
        for (k, w) in self.walls.iter().enumerate() {
            points("wall", k, &w.points, 2)?;
            if !(w.thickness.is_finite() && w.thickness > 0.0 && w.thickness <= 10.0) {
                return Err(WorldError::Other(format!(
                    "wall {k} has thickness {}; it must be in (0, 10]",
                    w.thickness
                )));
            }
        }
        for (k, poly) in self.polygons.iter().enumerate() {
            points("polygon", k, &poly.points, 3)?;
        }
        Ok(())
    }

    fn build_local(&mut self) {
        (self.local_start, self.local) = self.circle_lists(LOCAL_REACH, |k, _| k);
    }

    /// Per unit square, `item(k, circle)` for each obstacle (`by_x[k]`, in `x` order) whose disc grown
    /// by `reach` touches it (compressed rows).
    fn circle_lists<T: Copy + Default>(
        &self,
        reach: f64,
        item: impl Fn(u32, &Circle) -> T,
    ) -> (Vec<u32>, Vec<T>) {
        let (nx, ny) = self.cells();
        square_lists(nx * ny, |put| {
            for (k, o) in self.by_x.iter().enumerate() {
                squares_touched(o, reach, nx, ny, |sq| put(sq, item(k as u32, o)));
            }
        })
    }

    /// Read where `p`'s unit square's short lists start (`lists` false), or the first entries of those
    /// lists and the first circle's record (`lists` true: the starts are read by then), so that they are
    /// in the caches when a robot there senses: a hint, changing nothing.
    #[inline]
    pub fn touch(&self, p: Vec2, lists: bool) {
        let Some(k) = self.square(p) else {
            return;
        };
        let word = if lists {
            let circle = row(&self.local_start, &self.local, k)
                .first()
                .map_or(0, |&c| self.by_x[c as usize].r.to_bits() as u32);
            let edge = if self.edge_start.is_empty() {
                0
            } else {
                row(&self.edge_start, &self.edge_local, k)
                    .first()
                    .copied()
                    .unwrap_or(0)
            };
            circle ^ edge
        } else {
            self.local_start.get(k).copied().unwrap_or(0)
                ^ self.edge_start.get(k).copied().unwrap_or(0)
        };
        std::hint::black_box(word);
    }

    /// Every obstacle that could lie within `reach` of the point `p` (its surface nearer than `reach`),
    /// in `x` order. For `reach <= LOCAL_REACH` this is the short list of `p`'s unit square; in a world
    /// with people or pets, for `reach <= WIDE_REACH` the wider list of that square; otherwise the strip
    /// query [`World::near_x`].
    #[inline]
    pub fn near(&self, p: Vec2, reach: f64) -> Near<'_> {
        match self.square(p) {
            Some(k) if reach <= LOCAL_REACH && !self.local_start.is_empty() => {
                Near::Listed(row(&self.local_start, &self.local, k).iter(), &self.by_x)
            }
            Some(k)
                if reach > LOCAL_REACH
                    && reach <= WIDE_REACH
                    && !self.wide_circle_start.is_empty() =>
            {
                Near::Strip(row(&self.wide_circle_start, &self.wide_circles, k).iter())
            }
            _ => Near::Strip(self.near_x(p.x - reach, p.x + reach).iter()),
        }
    }

    /// The wide lists of `p`'s unit square, which people's and pets' sub-steps read: the obstacles, and
    /// the edges as indices into [`World::edges`], that may lie within [`WIDE_REACH`] of it (what
    /// [`World::near`] and [`World::near_edges`] give for that reach, in the same order). `None` outside
    /// the room, or in a world without people or pets (no wide lists).
    #[inline]
    pub fn wide_lists(&self, p: Vec2) -> Option<(&[Circle], &[u32])> {
        let k = self
            .square(p)
            .filter(|_| !self.wide_circle_start.is_empty())?;
        let circles = row(&self.wide_circle_start, &self.wide_circles, k);
        let edges = if self.wide_start.is_empty() {
            &[][..]
        } else {
            row(&self.wide_start, &self.wide_local, k)
        };
        Some((circles, edges))
    }

    /// The obstacles that may reach into the strip `lo <= x <= hi` (their centre lies within the largest
    /// radius of it), in `x` order. Every geometric query of the engine goes through this: a query
    /// about a short stretch looks at a few obstacles, not all of them.
    #[inline]
    pub fn near_x(&self, lo: f64, hi: f64) -> &[Circle] {
        let a = self.by_x.partition_point(|o| o.x < lo - self.r_max);
        let b = self.by_x.partition_point(|o| o.x <= hi + self.r_max);
        &self.by_x[a..b.max(a)]
    }

    /// The index of the unit square of `p` (row by row from the origin), or `None` for a point outside
    /// the room.
    // (a float to `u32` is three instructions, to `usize` eleven: widths are whole and at most 4096, so
    // the two agree on every point of the room)
    #[inline(always)]
    fn square(&self, p: Vec2) -> Option<usize> {
        let inside = p.x >= 0.0 && p.y >= 0.0 && p.x < self.width && p.y < self.height;
        inside.then(|| (p.y as u32 as usize) * self.squares.0 + p.x as u32 as usize)
    }

    /// Number of dirt cells along x and y.
    #[inline]
    pub fn cells(&self) -> (usize, usize) {
        self.squares
    }

    /// The box that the robot's centre may occupy.
    #[inline]
    pub fn centre_box(&self) -> (Vec2, Vec2) {
        let r = self.robot_radius;
        (Vec2::new(r, r), Vec2::new(self.width - r, self.height - r))
    }

    /// Whether a robot centred at `p` overlaps no wall and no obstacle (with `slack` of tolerance).
    pub fn robot_fits(&self, p: Vec2, slack: f64) -> bool {
        self.fits(p, self.robot_radius, slack)
    }

    /// [`World::fits`] at the centre of every cell of a grid of spacing `h` (cell `(i, j)` centred at
    /// `((i + 0.5) h, (j + 0.5) h)`, row-major over `floor(width / h)` x `floor(height / h)` cells): the
    /// same answers, found by marking the cells each solid covers rather than asking every cell about
    /// every solid near it.
    pub fn fits_grid(&self, h: f64, r: f64, slack: f64) -> Vec<bool> {
        let nx = (self.width / h).floor() as usize;
        let ny = (self.height / h).floor() as usize;
        let at = |i: usize, j: usize| Vec2::new((i as f64 + 0.5) * h, (j as f64 + 0.5) * h);
        let (lo, hi) = (Vec2::new(r, r), Vec2::new(self.width - r, self.height - r));
        let mut free = vec![false; nx * ny];
        for j in 0..ny {
            for i in 0..nx {
                let p = at(i, j);
                free[j * nx + i] = !(p.x < lo.x - slack
                    || p.y < lo.y - slack
                    || p.x > hi.x + slack
                    || p.y > hi.y + slack);
            }
        }
        // the cells whose centre may lie within `g` of the box [x0, x1] x [y0, y1]
        let span = |a: f64, b: f64, g: f64, n: usize| {
            let i0 = (((a - g) / h - 0.5).floor().max(0.0) as usize).min(n);
            let i1 = ((((b + g) / h - 0.5).ceil() + 1.0).max(0.0) as usize).min(n);
            i0..i1
        };
        for o in &self.obstacles {
            let reach = o.r + r - slack;
            for j in span(o.y, o.y, reach, ny) {
                for i in span(o.x, o.x, reach, nx) {
                    let k = j * nx + i;
                    if free[k] && (at(i, j) - o.centre()).norm2() < reach * reach {
                        free[k] = false;
                    }
                }
            }
        }
        if self.edges.is_empty() {
            return free;
        }
        for e in &self.edges {
            let reach = e.half + r - slack;
            for j in span(e.a.y.min(e.b.y), e.a.y.max(e.b.y), reach, ny) {
                for i in span(e.a.x.min(e.b.x), e.a.x.max(e.b.x), reach, nx) {
                    let k = j * nx + i;
                    if free[k] && e.dist2(at(i, j)) < reach * reach {
                        free[k] = false;
                    }
                }
            }
        }
        // a point inside a polygon lies within its box: each polygon looks only at the cells there
        for poly in &self.polygons {
            let (lo, hi) = poly.bounds();
            for j in span(lo.y, hi.y, 0.0, ny) {
                for i in span(lo.x, hi.x, 0.0, nx) {
                    let k = j * nx + i;
                    if free[k] && poly.contains(at(i, j)) {
                        free[k] = false;
                    }
                }
            }
        }
        free
    }

    /// Whether a disc of radius `r` centred at `p` overlaps no wall and no obstacle (with `slack` of
    /// tolerance).
    pub fn fits(&self, p: Vec2, r: f64, slack: f64) -> bool {
        let (lo, hi) = (Vec2::new(r, r), Vec2::new(self.width - r, self.height - r));
        if p.x < lo.x - slack || p.y < lo.y - slack || p.x > hi.x + slack || p.y > hi.y + slack {
            return false;
        }
        self.near(p, r).all(|o| {
            let reach = o.r + r - slack;
            (p - o.centre()).norm2() >= reach * reach
        }) && (self.edges.is_empty()
            || self.near_edges(p, r).all(|e| {
                let reach = e.half + r - slack;
                e.dist2(p) >= reach * reach
            }) && !self.inside_polygon(p))
    }

    /// Fraction of the room's area covered by the union of the obstacles, measured on a
    /// `samples_per_unit`-fine raster (exact in the limit; 16 per unit is within 0.05 points here).
    pub fn obstacle_coverage(&self, samples_per_unit: usize) -> f64 {
        let n = samples_per_unit.max(1);
        let nx = self.width as usize * n;
        let ny = self.height as usize * n;
        let h = 1.0 / n as f64;
        let mut covered = 0usize;
        for j in 0..ny {
            let y = (j as f64 + 0.5) * h;
            for i in 0..nx {
                let x = (i as f64 + 0.5) * h;
                if self
                    .obstacles
                    .iter()
                    .any(|o| (o.x - x).powi(2) + (o.y - y).powi(2) < o.r * o.r)
                {
                    covered += 1;
                }
            }
        }
        covered as f64 / (nx * ny) as f64
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rejects_bad_rooms() {
        assert!(World::empty(0.0, 10.0).is_err());
        assert!(World::empty(10.5, 10.0).is_err());
        assert!(World::new(
            10.0,
            10.0,
            vec![Circle {
                x: 20.0,
                y: 1.0,
                r: 1.0
            }]
        )
        .is_err());
        assert!(World::new(
            10.0,
            10.0,
            vec![Circle {
                x: 2.0,
                y: 1.0,
                r: -1.0
            }]
        )
        .is_err());
        assert!(World::new(
            10.0,
            10.0,
            vec![Circle {
                x: 2.0,
                y: 2.0,
                r: 1.0
            }]
        )
        .is_ok());
    }

    #[test]
    fn a_points_square_is_its_row_and_column() {
        let w = World::empty(37.0, 23.0).unwrap();
        let (xs, ys) = (
            [0.0, 1e-12, 0.5, 1.0, 17.999, 36.0, 37.0 - 1e-9],
            [0.0, 0.3, 1.0, 22.5, 23.0 - 1e-9],
        );
        for &x in &xs {
            for &y in &ys {
                let k = w.square(Vec2::new(x, y));
                assert_eq!(
                    k,
                    Some((y.floor() as usize) * 37 + x.floor() as usize),
                    "({x}, {y})"
                );
            }
        }
        let last = w.square(Vec2::new(37.0 - 1e-9, 23.0 - 1e-9));
        assert_eq!(last, Some(37 * 23 - 1), "the last square of the room");
    }

    #[test]
    fn near_x_finds_every_obstacle_reaching_the_strip() {
        let obs: Vec<Circle> = (0..30)
            .map(|k| Circle {
                x: (k * 7 % 29) as f64 + 1.0,
                y: (k % 5) as f64 * 3.0 + 2.0,
                r: 0.5 + (k % 3) as f64,
            })
            .collect();
        let w = World::new(32.0, 20.0, obs.clone()).unwrap();
        for lo in 0..30 {
            let (lo, hi) = (lo as f64, lo as f64 + 1.5);
            let got = w.near_x(lo, hi);
            for o in &obs {
                if o.x + o.r >= lo && o.x - o.r <= hi {
                    assert!(got.contains(o), "{o:?} missing for [{lo}, {hi}]");
                }
            }
        }
    }

    /// Forty circles of four sizes scattered over a 32 x 20 room, some overlapping.
    fn scattered() -> Vec<Circle> {
        (0..40)
            .map(|k| Circle {
                x: (k * 7 % 31) as f64 + 0.5,
                y: (k * 5 % 19) as f64 + 0.7,
                r: 0.3 + (k % 4) as f64 * 0.6,
            })
            .collect()
    }

    #[test]
    fn near_finds_every_obstacle_within_reach() {
        let obs = scattered();
        let w = World::new(32.0, 20.0, obs.clone()).unwrap();
        for k in 0..500 {
            let p = Vec2::new((k * 37 % 320) as f64 / 10.0, (k * 53 % 200) as f64 / 10.0);
            for reach in [0.5, 1.5, 2.5, 4.0] {
                let got: Vec<&Circle> = w.near(p, reach).collect();
                for o in &obs {
                    if (p - o.centre()).norm() <= o.r + reach {
                        assert!(got.contains(&o), "{o:?} missing near {p:?} within {reach}");
                    }
                }
            }
        }
    }

    #[test]
    fn near_edges_finds_every_edge_within_reach() {
        use crate::shape::{Polygon, Wall};
        let mut w = World::with_solids(
            32.0,
            20.0,
            scattered(),
            vec![Wall {
                points: vec![[10.0, 0.0], [10.0, 8.0], [22.5, 8.0], [22.5, 14.0]],
                thickness: 0.3,
            }],
            vec![Polygon {
                points: vec![[3.0, 13.0], [7.5, 14.2], [5.0, 18.0]],
                kind: None,
                fragile: false,
            }],
        )
        .unwrap();
        w.build_wide_index();
        for k in 0..700 {
            let p = Vec2::new((k * 37 % 320) as f64 / 10.0, (k * 53 % 200) as f64 / 10.0);
            for reach in [0.3, 1.0, EDGE_REACH, 2.0, WIDE_REACH, 4.0] {
                let got: Vec<Edge> = w.near_edges(p, reach).copied().collect();
                for e in w.edges() {
                    if e.dist2(p).sqrt() - e.half <= reach {
                        assert!(got.contains(e), "{e:?} missing near {p:?} within {reach}");
                    }
                }
            }
        }
    }

    #[test]
    fn a_world_through_serde_collides_exactly_like_the_original() {
        let obs = scattered();
        let w = World::new(32.0, 20.0, obs).unwrap();
        let back: World = serde_json::from_str(&serde_json::to_string(&w).unwrap()).unwrap();
        assert_eq!(back, w, "the index is rebuilt, not lost");
        for k in 0..2000 {
            let p = Vec2::new((k * 37 % 320) as f64 / 10.0, (k * 53 % 200) as f64 / 10.0);
            assert_eq!(back.robot_fits(p, 0.0), w.robot_fits(p, 0.0), "at {p:?}");
            assert!(back.near(p, 1.0).eq(w.near(p, 1.0)));
        }
        // a blocked point stays blocked after the round trip
        let o = w.obstacles()[0];
        assert!(!back.robot_fits(o.centre(), 0.0));
        // a serialized world with a bad obstacle is refused, as World::new refuses it
        let bad = r#"{"width": 10, "height": 10, "obstacles": [{"x": 20, "y": 1, "r": 1}]}"#;
        let e = serde_json::from_str::<World>(bad).unwrap_err().to_string();
        assert!(e.contains("outside the room"), "{e}");
        let body = r#"{"width": 10, "height": 10, "robot_radius": 2, "obstacles": []}"#;
        assert!(serde_json::from_str::<World>(body).is_err());
    }

    #[test]
    fn robot_fits_respects_walls_and_obstacles() {
        let w = World::new(
            10.0,
            10.0,
            vec![Circle {
                x: 5.0,
                y: 5.0,
                r: 1.0,
            }],
        )
        .unwrap();
        assert!(w.robot_fits(Vec2::new(0.5, 0.5), 0.0));
        assert!(!w.robot_fits(Vec2::new(0.4, 5.0), 0.0));
        assert!(!w.robot_fits(Vec2::new(6.4, 5.0), 0.0));
        assert!(w.robot_fits(Vec2::new(6.5, 5.0), 1e-12));
    }
}
