//! detect-dirt: the nearest dirty cell within a limited range, held as a goal once chosen.
//!
//! Three refinements over the literal reading, each from the prototype pitfalls of `SCHEMAS.md`:
//! 1. **Visibility** (`visible_only`, default on): a cell counts only if the robot's centre can drive in
//!    a straight line to the cell's approach point (the nearest position from which it is cleaned);
//!    otherwise move-to-goal would pin the robot against the obstacle between them.
//! 2. **Goal holding**: once chosen, the target is kept while it stays dirty, so the goal does not flip
//!    between two equidistant cells for ever.
//! 3. **Giving up**: after `give_up` cycles of pursuing one target it is dropped and ignored for
//!    `ignore_for` cycles.
//!
//! Beyond the paper, `by_path` measures "nearest" by the length of the path to the dirt through free
//! space (a Dijkstra search over the run's known map, see [`super::known_map`]) instead of the straight
//! distance: in a house, the dirt behind the wall is far, and the robot finishes the room it is in.
//!
//! The search visits the dirt grid's 8 x 8 blocks in rings around the robot and stops as soon as no
//! unvisited block can hold a nearer candidate, so its cost follows the dirt left near the robot rather
//! than the room's size (pitfall 8).

use super::known_map::with_scratch;
use crate::percept::{PerceptType, PerceptValue, Sensors};
use crate::spec::{InputSpec, ParamKind, ParamSpec, SchemaClass, SchemaKind, SchemaSpec};
use cleansweep_world::dirt::{BLOCK, SUPER};
use cleansweep_world::Vec2;
use std::cell::RefCell;

pub const SPEC: SchemaSpec = SchemaSpec {
    name: "detect_dirt",
    paper_name: "detect-dirt",
    kind: SchemaKind::DetectDirt,
    class: SchemaClass::Perceptual,
    doc: "Reports the nearest dirty cell within range (by centre distance) as a goal: the place the robot's centre must reach to clean it. Holds its target until it is clean or given up.",
    source: "paper section II (\"can only find dirt within a limited range\"); SCHEMAS.md pitfalls 1, 2, 8",
    params: &[
        ParamSpec { name: "range", kind: ParamKind::Real, default: 8.0, min: 0.0, max: 10_000.0, unit: "units", doc: "sensor range, centre to cell centre" },
        ParamSpec { name: "visible_only", kind: ParamKind::Bool, default: 1.0, min: 0.0, max: 1.0, unit: "", doc: "only dirt the robot can drive straight to" },
        ParamSpec { name: "give_up", kind: ParamKind::Int, default: 200.0, min: 1.0, max: 1e9, unit: "cycles", doc: "cycles of pursuit before a target is dropped" },
        ParamSpec { name: "ignore_for", kind: ParamKind::Int, default: 300.0, min: 0.0, max: 1e9, unit: "cycles", doc: "how long a dropped target is ignored" },
        ParamSpec { name: "claim_radius", kind: ParamKind::Real, default: 2.0, min: 0.0, max: 1000.0, unit: "units", doc: "with a team input: skip dirt this close to a teammate's claimed cell" },
        ParamSpec { name: "teammate_radius", kind: ParamKind::Real, default: 0.0, min: 0.0, max: 1000.0, unit: "units", doc: "with a team input: skip dirt this close to a teammate that is vacuuming" },
        ParamSpec { name: "by_path", kind: ParamKind::Bool, default: 0.0, min: 0.0, max: 1.0, unit: "", doc: "nearest by the length of the path to it through free space (the known map), not by straight distance; range bounds the path" },
        ParamSpec { name: "people_radius", kind: ParamKind::Real, default: 0.0, min: 0.0, max: 1000.0, unit: "units", doc: "skip dirt whose centre lies this close to a person's or pet's surface (a cat napping on it, someone at the sink: it is cleaned once they have gone), and let go of a target one comes this close to; 0: off" },
    ],
    inputs: &[InputSpec { name: "team", percept: Some(PerceptType::Team), required: false }],
    output: Some(PerceptType::Goal),
    effects: &[],
};

/// The schema's memory.
#[derive(Clone, Debug, Default)]
pub struct State {
    /// The cell being pursued, and for how many cycles (as `u32`s: a world has fewer than 2^32 cells, and
    /// a run at most 10^8 cycles; the state is 40 bytes, a 48-byte block of the heap instead of 64).
    target: Option<u32>,
    pursued: u32,
    /// The cells given up on, each with the time until which it is ignored (as `u32`s: a run's cells and
    /// times fit, the engine's most time units being 10^8 and `ignore_for` at most 10^9; in a swarm's
    /// last crowd every robot gives up on a few cells, 8 bytes each instead of 16).
    ignored: Vec<(u32, u32)>,
}

impl State {
    /// A word of the state, read ([`crate::mind::Mind::touch`]).
    #[inline]
    pub fn touch(&self) -> u64 {
        u64::from(self.pursued)
    }
}

thread_local! {
    /// Each thread's candidates of a search (one search at a time on a thread; each starts with none).
    static CANDIDATES: RefCell<Vec<(f64, usize)>> = const { RefCell::new(Vec::new()) };
}

impl State {
    /// The cell being pursued, if any.
    pub fn target(&self) -> Option<usize> {
        self.target.map(|c| c as usize)
    }

    /// Whether `cell` is one given up on for now.
    fn ignores(&self, cell: usize) -> bool {
        self.ignored.iter().any(|&(c, _)| c as usize == cell)
    }

    /// Forget the cells whose time to be ignored is over at time `t`.
    fn forget_ignored_before(&mut self, t: u64) {
        self.ignored.retain(|&(_, until)| u64::from(until) > t);
    }
}

/// Whether every dirty cell in sight of the searches (not under clutter) is one this robot gave up on for
/// now: then no search can find anything, wherever the robot is (the searches would visit every cell to
/// say so).
fn all_dirt_ignored(s: &Sensors, st: &State) -> bool {
    let left = s.dirt.visible_dirty_cells();
    left <= st.ignored.len()
        && st
            .ignored
            .iter()
            .filter(|&&(c, _)| s.dirt.is_dirty(c as usize))
            .count()
            == left
}

fn visible(s: &Sensors, from: Vec2, to: Vec2) -> bool {
    s.world.sweep_clear(from, to, 1e-6)
}

/// `people_radius`, when it is on and there is someone about (asked once a search, not once a cell: a
/// world without people pays nothing for it).
fn people_radius(params: &[f64], s: &Sensors) -> Option<f64> {
    let r = params[7];
    (r > 0.0 && s.discs.iter().any(|d| d.is_actor())).then_some(r)
}

/// Whether the cell centred at `c` lies within `r` of a person's or pet's surface.
fn by_someone(s: &Sensors, r: f64, c: Vec2) -> bool {
    s.discs
        .iter()
        .any(|d| d.is_actor() && (d.c - c).norm2() <= (d.r + r) * (d.r + r))
}

/// Whether the cell centred at `c` is left to a teammate: near a claim of one, or near one that is
/// vacuuming.
fn left_to_team(params: &[f64], s: &Sensors, team: Option<&PerceptValue>, c: Vec2) -> bool {
    let Some(team) = team else { return false };
    let (claim_r, mate_r) = (params[4], params[5]);
    team.team().iter().any(|h| {
        let near_claim = h
            .claim
            .is_some_and(|k| (s.dirt.centre(k as usize) - c).norm2() <= claim_r * claim_r);
        let near_mate = mate_r > 0.0 && h.vacuuming && (h.position - c).norm2() <= mate_r * mate_r;
        near_claim || near_mate
    })
}

/// The nearest dirty, not ignored (and, if asked, visible) cell within range, by squared centre
/// distance; ties go to the lower cell index, so the choice is deterministic.
///
/// The search visits the dirt grid's 8 x 8 blocks in rings around the robot's block. Every cell of ring
/// `r + 1` lies at least `8 r + 0.5` away, so candidates nearer than that are final once ring `r` is in;
/// blocks (and rings) that cannot beat the best candidate so far are skipped.
fn search(
    params: &[f64],
    s: &Sensors,
    st: &mut State,
    team: Option<&PerceptValue>,
) -> Option<usize> {
    CANDIDATES.with(|cands| {
        let mut cands = cands.borrow_mut();
        cands.clear();
        search_among(params, s, st, team, &mut cands)
    })
}

/// [`search`], with `cands` (empty) to keep the candidates that still need a look at their visibility.
fn search_among(
    params: &[f64],
    s: &Sensors,
    st: &mut State,
    team: Option<&PerceptValue>,
    cands: &mut Vec<(f64, usize)>,
) -> Option<usize> {
    let range2 = params[0] * params[0];
    let visible_only = params[1] != 0.0;
    let p = s.position;
    let t = s.t;
    st.forget_ignored_before(t);
    if all_dirt_ignored(s, st) {
        return None;
    }
    let people = people_radius(params, s);
    let (nbx, nby) = s.dirt.blocks();
    let bsz = BLOCK as f64;
    let cx = ((p.x / bsz) as usize).min(nbx - 1);
    let cy = ((p.y / bsz) as usize).min(nby - 1);
    let max_ring = cx.max(nbx - 1 - cx).max(cy).max(nby - 1 - cy);
    let better = |a: (f64, usize), b: Option<(f64, usize)>| {
        b.is_none_or(|b| a.0 < b.0 || (a.0 == b.0 && a.1 < b.1))
    };
    let mut best: Option<(f64, usize)> = None;
    for r in 0..=max_ring {
        let inner = if r == 0 {
            0.0
        } else {
            (r - 1) as f64 * bsz + 0.5
        };
        if inner * inner > range2 || best.is_some_and(|b| inner * inner > b.0) {
            break;
        }
        let (x0, x1) = (cx.saturating_sub(r), (cx + r).min(nbx - 1));
        let (y0, y1) = (cy.saturating_sub(r), (cy + r).min(nby - 1));
        let mut visit = |bx: usize, by: usize| {
            if !s.dirt.block_has_dirt(bx, by) {
                return;
            }
            // lower bound of the squared distance to the block's cell centres
            let dx = ((bx as f64 * bsz + 0.5) - p.x)
                .max(0.0)
                .max(p.x - ((bx + 1) as f64 * bsz - 0.5));
            let dy = ((by as f64 * bsz + 0.5) - p.y)
                .max(0.0)
                .max(p.y - ((by + 1) as f64 * bsz - 0.5));
            let lb2 = dx * dx + dy * dy;
            if lb2 > range2 || (!visible_only && best.is_some_and(|b| lb2 > b.0)) {
                return;
            }
            for (cell, centre) in s.dirt.dirty_in_block(bx, by) {
                let d2 = (centre - p).norm2();
                if d2 > range2
                    || st.ignores(cell)
                    || left_to_team(params, s, team, centre)
                    || people.is_some_and(|r| by_someone(s, r, centre))
                {
                    continue;
                }
                if visible_only {
                    cands.push((d2, cell));
                } else if better((d2, cell), best) {
                    best = Some((d2, cell));
                }
            }
        };
        // the blocks of ring `r` (the square's border, clipped to the grid), each once: the choice is the
        // nearest (then lowest-index) cell, whatever the order the blocks are looked at in
        // (a run of blocks steps over a clean super-block at once: eight blocks for one look)
        let dirt = s.dirt;
        let mut row = |x0: usize, x1: usize, by: usize| {
            let mut bx = x0;
            while bx <= x1 {
                if dirt.super_has_dirt(bx, by) {
                    visit(bx, by);
                    bx += 1;
                } else {
                    bx = (bx / SUPER + 1) * SUPER;
                }
            }
        };
        if r == 0 {
            row(cx, cx, cy);
        } else {
            let (top, bottom) = (cy >= r, cy + r < nby);
            if top {
                row(x0, x1, cy - r);
            }
            if bottom {
                row(x0, x1, cy + r);
            }
            let (ya, yb) = (y0 + usize::from(top), y1 - usize::from(bottom));
            for bx in [cx.checked_sub(r), Some(cx + r).filter(|&b| b < nbx)]
                .into_iter()
                .flatten()
            {
                let mut by = ya;
                while by <= yb {
                    if dirt.super_has_dirt(bx, by) {
                        row(bx, bx, by);
                        by += 1;
                    } else {
                        by = (by / SUPER + 1) * SUPER;
                    }
                }
            }
        }
        if !visible_only {
            continue;
        }
        let bound = r as f64 * bsz + 0.5;
        // settle every candidate nearer than anything in the rings not yet visited
        loop {
            let nearest = cands.iter().enumerate().fold(
                None,
                |acc: Option<(usize, (f64, usize))>, (k, &c)| {
                    if better(c, acc.map(|a| a.1)) {
                        Some((k, c))
                    } else {
                        acc
                    }
                },
            );
            let Some((k, (d2, cell))) = nearest else {
                break;
            };
            if d2 > bound * bound && r < max_ring {
                break;
            }
            let approach = s.dirt.approach(cell).expect("dirty cells are cleanable");
            if visible(s, p, approach) {
                return Some(cell);
            }
            cands.swap_remove(k);
        }
    }
    best.map(|(_, cell)| cell)
}

/// The grid spacing of the search by path (the planner's default).
const PATH_SPACING: f64 = 0.5;

/// The dirty, not ignored, not left-to-a-teammate cell whose approach point is nearest by path (within
/// `range` units of path); among the cells cleaned from one grid cell, the lowest index. Falls back to
/// the straight-distance search where the robot is off the grid.
fn search_by_path(
    params: &[f64],
    s: &Sensors,
    st: &mut State,
    team: Option<&PerceptValue>,
) -> Option<usize> {
    if s.dirt.all_clean() {
        return None;
    }
    let t = s.t;
    st.forget_ignored_before(t);
    if all_dirt_ignored(s, st) {
        return None;
    }
    let grid = s.map.floor_grid(s.world, s.dirt, PATH_SPACING);
    let index = s.map.dirt_index(s.world, s.dirt, PATH_SPACING);
    let Some(from) = grid.nearest_on_floor(s.position) else {
        return search(params, s, st, team);
    };
    let people = people_radius(params, s);
    let wanted = |cell: usize| {
        s.dirt.is_dirty(cell)
            && !st.ignores(cell)
            && !left_to_team(params, s, team, s.dirt.centre(cell))
            && !people.is_some_and(|r| by_someone(s, r, s.dirt.centre(cell)))
    };
    let mut chosen = None;
    let (_, cut) = with_scratch(&grid, |scratch| {
        grid.nearest_by_path(scratch, from, params[0], |k| {
            chosen = index
                .cells(k)
                .iter()
                .map(|&c| c as usize)
                .find(|&c| wanted(c));
            chosen.is_some()
        })
    });
    // dirt that no path of the known map reaches at all (a sliver the grid's sampling cut off, a robot in
    // another part of the map): the straight-distance search still finds it
    match chosen {
        None if !cut => search(params, s, st, team),
        c => c,
    }
}

pub fn sense(
    params: &[f64],
    s: &Sensors,
    st: &mut State,
    team: Option<&PerceptValue>,
    out: &mut PerceptValue,
) {
    let give_up = params[2] as u64;
    let ignore_for = params[3] as u64;
    if let Some(cell) = st.target() {
        // a teammate with a lower id claiming the same area keeps it (two that chose at once settle)
        let yield_to_team = team.is_some_and(|t| {
            let c = s.dirt.centre(cell);
            t.team().iter().any(|h| {
                h.sender < s.me
                    && h.claim.is_some_and(|k| {
                        (s.dirt.centre(k as usize) - c).norm2() <= params[4] * params[4]
                    })
            })
        });
        // (someone near is asked last: a cleaned target or one left to the team needs no look at them)
        let someone_near =
            || people_radius(params, s).is_some_and(|r| by_someone(s, r, s.dirt.centre(cell)));
        if !s.dirt.is_dirty(cell) || yield_to_team || someone_near() {
            st.target = None;
        } else if u64::from(st.pursued) >= give_up {
            st.target = None;
            if ignore_for > 0 {
                let until = (s.t + ignore_for).min(u64::from(u32::MAX));
                st.ignored.push((cell as u32, until as u32));
            }
        }
    }
    if st.target.is_none() {
        st.target = if params[6] != 0.0 {
            search_by_path(params, s, st, team)
        } else {
            search(params, s, st, team)
        }
        .map(|c| c as u32);
        st.pursued = 0;
    }
    st.pursued = st.pursued.saturating_add(1);
    let goal = st
        .target()
        .map(|c| s.dirt.approach(c).expect("dirty cells are cleanable") - s.position);
    *out = PerceptValue::goal_at(goal, st.target());
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A swarm keeps one of these a robot: the pursued cell and its count in `u32`s keep it at 40 bytes.
    #[test]
    fn the_search_state_is_small() {
        assert_eq!(std::mem::size_of::<State>(), 40);
    }
    use crate::perceptual::known_map::KnownMap;
    use cleansweep_world::cleanable::Cleanable;
    use cleansweep_world::{Circle, DirtGrid, World};

    fn setup(obstacles: Vec<Circle>) -> (World, DirtGrid) {
        let w = World::new(32.0, 32.0, obstacles).unwrap();
        let d = DirtGrid::new(&Cleanable::compute(&w, &[Vec2::new(1.0, 1.0)]));
        (w, d)
    }

    #[test]
    fn by_path_prefers_the_dirt_in_this_room_to_the_dirt_behind_the_wall() {
        use cleansweep_world::shape::Wall;
        // a wall at x = 10 with a door at its top end (y 28-32)
        let w = World::with_solids(
            32.0,
            32.0,
            vec![],
            vec![Wall {
                points: vec![[10.0, 0.0], [10.0, 28.0]],
                thickness: 0.3,
            }],
            vec![],
        )
        .unwrap();
        let mut d = DirtGrid::new(&Cleanable::compute(&w, &[Vec2::new(5.0, 5.0)]));
        // dirt 3 units away behind the wall, and 6 units away on this side of it
        clean_all_but(&mut d, &[(11, 5), (2, 10)]);
        let map = crate::perceptual::known_map::KnownMap::default();
        let s = Sensors::alone(&w, &d, &map, Vec2::new(8.5, 5.5), Vec2::from_angle(0.0));
        let pick = |by_path: f64| {
            let mut st = State::default();
            let mut out = PerceptValue::default();
            sense(
                &[1000.0, 0.0, 200.0, 300.0, 2.0, 0.0, by_path, 0.0],
                &s,
                &mut st,
                None,
                &mut out,
            );
            out.goal_cell()
        };
        assert_eq!(
            pick(0.0),
            Some(5 * 32 + 11),
            "straight distance: behind the wall"
        );
        assert_eq!(pick(1.0), Some(10 * 32 + 2), "by path: this room first");
        // a path longer than the range finds nothing
        let mut st = State::default();
        let mut out = PerceptValue::default();
        sense(
            &[3.0, 0.0, 200.0, 300.0, 2.0, 0.0, 1.0, 0.0],
            &s,
            &mut st,
            None,
            &mut out,
        );
        assert_eq!(out.goal_cell(), None);
    }

    fn clean_all_but(d: &mut DirtGrid, keep: &[(usize, usize)]) {
        for j in 0..32 {
            for i in 0..32 {
                if !keep.contains(&(i, j)) {
                    let c = Vec2::new(i as f64 + 0.5, j as f64 + 0.5);
                    // clean exactly this cell (a zero-length segment at its centre reaches only it)
                    d.clean_segment(c, c, 0.5);
                }
            }
        }
    }

    /// Brute force reference: the nearest dirty visible cell, ties to the lowest index.
    fn brute(w: &World, d: &DirtGrid, p: Vec2, range: f64, visible_only: bool) -> Option<usize> {
        let map = KnownMap::default();
        let s = Sensors::alone(w, d, &map, p, Vec2::from_angle(0.0));
        (0..32 * 32)
            .filter(|&c| d.is_dirty(c))
            .map(|c| ((d.centre(c) - p).norm2(), c))
            .filter(|(dist2, c)| {
                *dist2 <= range * range
                    && (!visible_only || visible(&s, p, d.approach(*c).unwrap()))
            })
            .min_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)))
            .map(|(_, c)| c)
    }

    #[test]
    fn finds_the_nearest_within_range_only() {
        let (w, mut d) = setup(vec![]);
        clean_all_but(&mut d, &[(20, 20), (10, 3)]);
        let mut st = State::default();
        let mut out = PerceptValue::default();
        let params = [5.0, 1.0, 200.0, 300.0, 2.0, 0.0, 0.0, 0.0];
        let map = KnownMap::default();
        let s = Sensors::alone(&w, &d, &map, Vec2::new(8.0, 3.5), Vec2::from_angle(0.0));
        sense(&params, &s, &mut st, None, &mut out);
        assert_eq!(out.goal_cell(), Some(3 * 32 + 10));
        assert_eq!(out.goal(), Some(Vec2::new(2.5, 0.0)));
        let mut st = State::default();
        sense(
            &[2.0, 1.0, 200.0, 300.0, 2.0, 0.0, 0.0, 0.0],
            &s,
            &mut st,
            None,
            &mut out,
        );
        assert_eq!(out.goal(), None, "2.5 away is out of a range of 2");
    }

    #[test]
    fn dirt_by_a_person_or_pet_waits_until_they_have_gone() {
        use cleansweep_world::actors::{Disc, DiscKind};
        let (w, mut d) = setup(vec![]);
        clean_all_but(&mut d, &[(10, 3), (20, 3)]);
        let map = KnownMap::default();
        let mut s = Sensors::alone(&w, &d, &map, Vec2::new(8.0, 3.5), Vec2::from_angle(0.0));
        // a cat napping by the nearer cell (its surface 1.2 from the cell's centre), a shoe as near the other
        // (clutter is not someone)
        let discs = [
            Disc {
                c: Vec2::new(10.5, 5.2),
                r: 0.5,
                kind: DiscKind::Pet,
            },
            Disc {
                c: Vec2::new(20.5, 5.1),
                r: 0.4,
                kind: DiscKind::Clutter,
            },
        ];
        s.discs = &discs;
        let with = |radius: f64| [30.0, 1.0, 200.0, 300.0, 2.0, 0.0, 0.0, radius];
        for (by_path, radius, cell) in [
            (0.0, 0.0, 3 * 32 + 10),
            (0.0, 1.1, 3 * 32 + 10),
            (0.0, 1.3, 3 * 32 + 20),
            (1.0, 1.1, 3 * 32 + 10),
            (1.0, 1.3, 3 * 32 + 20),
        ] {
            let mut params = with(radius);
            params[6] = by_path;
            let mut out = PerceptValue::default();
            sense(&params, &s, &mut State::default(), None, &mut out);
            assert_eq!(out.goal_cell(), Some(cell), "people_radius {radius}");
        }
        // a target held while the cat walks up to it is let go, and the other is taken
        let mut st = State::default();
        let mut out = PerceptValue::default();
        let none: [Disc; 0] = [];
        s.discs = &none;
        sense(&with(1.3), &s, &mut st, None, &mut out);
        assert_eq!(out.goal_cell(), Some(3 * 32 + 10));
        s.discs = &discs;
        s.t = 1;
        sense(&with(1.3), &s, &mut st, None, &mut out);
        assert_eq!(out.goal_cell(), Some(3 * 32 + 20));
        // it is not given up on: once the cat has gone, the next search takes it again
        assert!(
            st.ignored.is_empty(),
            "a cell by someone is not given up on"
        );
        let mut d2 = d.clone();
        clean_all_but(&mut d2, &[(10, 3)]);
        let mut s2 = Sensors::alone(&w, &d2, &map, Vec2::new(8.0, 3.5), Vec2::from_angle(0.0));
        s2.t = 2;
        sense(&with(1.3), &s2, &mut st, None, &mut out);
        assert_eq!(out.goal_cell(), Some(3 * 32 + 10));
    }

    #[test]
    fn dirt_behind_an_obstacle_is_not_visible() {
        let (w, mut d) = setup(vec![Circle {
            x: 10.0,
            y: 10.0,
            r: 2.0,
        }]);
        clean_all_but(&mut d, &[(13, 10), (2, 20)]);
        let map = KnownMap::default();
        let s = Sensors::alone(&w, &d, &map, Vec2::new(6.0, 10.5), Vec2::from_angle(0.0));
        let mut out = PerceptValue::default();
        sense(
            &[30.0, 1.0, 200.0, 300.0, 2.0, 0.0, 0.0, 0.0],
            &s,
            &mut State::default(),
            None,
            &mut out,
        );
        assert_eq!(
            out.goal_cell(),
            Some(20 * 32 + 2),
            "the nearer cell at (13, 10) is hidden"
        );
        sense(
            &[30.0, 0.0, 200.0, 300.0, 2.0, 0.0, 0.0, 0.0],
            &s,
            &mut State::default(),
            None,
            &mut out,
        );
        assert_eq!(
            out.goal_cell(),
            Some(10 * 32 + 13),
            "without visibility it is taken"
        );
    }

    #[test]
    fn holds_its_target_then_gives_up() {
        let (w, mut d) = setup(vec![]);
        clean_all_but(&mut d, &[(5, 5), (9, 5)]);
        let params = [30.0, 1.0, 3.0, 10.0, 2.0, 0.0, 0.0, 0.0];
        let mut st = State::default();
        let mut out = PerceptValue::default();
        let map = KnownMap::default();
        let mut s = Sensors::alone(&w, &d, &map, Vec2::new(4.5, 5.5), Vec2::from_angle(0.0));
        sense(&params, &s, &mut st, None, &mut out);
        assert_eq!(out.goal_cell(), Some(5 * 32 + 5));
        // the robot moves nearer to the other cell: the target is held
        s.position = Vec2::new(9.0, 5.5);
        s.t = 1;
        sense(&params, &s, &mut st, None, &mut out);
        assert_eq!(out.goal_cell(), Some(5 * 32 + 5));
        s.t = 2;
        sense(&params, &s, &mut st, None, &mut out);
        s.t = 3;
        sense(&params, &s, &mut st, None, &mut out);
        assert_eq!(out.goal_cell(), Some(5 * 32 + 9), "given up after 3 cycles");
    }

    #[test]
    fn indexed_search_matches_brute_force() {
        let (w, mut d) = setup(vec![
            Circle {
                x: 10.0,
                y: 10.0,
                r: 2.0,
            },
            Circle {
                x: 20.0,
                y: 22.0,
                r: 3.0,
            },
        ]);
        // a scattered dirt pattern
        let keep: Vec<(usize, usize)> = (0..32 * 32)
            .filter(|k| (k * 7919) % 13 == 0)
            .map(|k| (k % 32, k / 32))
            .collect();
        clean_all_but(&mut d, &keep);
        for (k, p) in [
            (1.0, 1.0),
            (12.8, 10.0),
            (20.0, 18.0),
            (30.0, 30.0),
            (16.0, 2.0),
        ]
        .iter()
        .enumerate()
        {
            let p = Vec2::new(p.0, p.1);
            for range in [3.0, 7.5, 100.0] {
                let map = KnownMap::default();
                let s = Sensors::alone(&w, &d, &map, p, Vec2::from_angle(0.0));
                let mut out = PerceptValue::default();
                sense(
                    &[range, 1.0, 200.0, 300.0, 2.0, 0.0, 0.0, 0.0],
                    &s,
                    &mut State::default(),
                    None,
                    &mut out,
                );
                assert_eq!(
                    out.goal_cell(),
                    brute(&w, &d, p, range, true),
                    "case {k}, range {range}"
                );
                sense(
                    &[range, 0.0, 200.0, 300.0, 2.0, 0.0, 0.0, 0.0],
                    &s,
                    &mut State::default(),
                    None,
                    &mut out,
                );
                assert_eq!(
                    out.goal_cell(),
                    brute(&w, &d, p, range, false),
                    "case {k}, range {range}, all"
                );
            }
        }
    }
}
