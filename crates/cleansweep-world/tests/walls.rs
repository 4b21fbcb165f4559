//! Walls and polygons in the world: what is cleanable (not inside a solid, reachable through doors the
//! robot fits through) and where each cell is cleaned from.

use cleansweep_world::cleanable::{Cleanable, CLEANABLE_TOLERANCE};
use cleansweep_world::shape::{Polygon, Wall};
use cleansweep_world::{Circle, Vec2, World};

/// Three rooms side by side: a door 1.9 wide between the first two (the robot, 1 wide, fits through
/// its 1.6 clear of the wall ends' thickness) and one 1.2 wide between the second and the third (0.9
/// clear: it does not); a table and a chair leg in the first.
fn flat() -> World {
    World::with_solids(
        30.0,
        10.0,
        vec![Circle {
            x: 4.0,
            y: 7.0,
            r: 0.3,
        }],
        vec![
            Wall {
                points: vec![[10.0, 0.0], [10.0, 4.0]],
                thickness: 0.3,
            },
            Wall {
                points: vec![[10.0, 5.9], [10.0, 10.0]],
                thickness: 0.3,
            },
            Wall {
                points: vec![[20.0, 0.0], [20.0, 5.0]],
                thickness: 0.3,
            },
            Wall {
                points: vec![[20.0, 6.2], [20.0, 10.0]],
                thickness: 0.3,
            },
        ],
        vec![Polygon::from_box(2.0, 2.0, 5.0, 4.0)],
    )
    .unwrap()
}

#[test]
fn cleanable_cells_are_outside_solids_and_reachable_through_doors_that_fit() {
    let w = flat();
    let c = Cleanable::compute(&w, &[Vec2::new(1.0, 1.0)]);
    assert!(!c.is_cleanable(3, 3), "under the table top");
    assert!(
        c.is_cleanable(0, 0) && c.is_cleanable(15, 5),
        "the first two rooms"
    );
    for j in 0..10 {
        for i in 21..30 {
            assert!(
                !c.is_cleanable(i, j),
                "cell ({i}, {j}) is behind a door narrower than the robot"
            );
        }
    }
    // every approach point is a place the robot fits, within the tolerance of its cell's centre
    let limit = w.swath_width() / 2.0 - CLEANABLE_TOLERANCE;
    let mut n = 0;
    for j in 0..10 {
        for i in 0..30 {
            if let Some(p) = c.approach.get(j * 30 + i) {
                n += 1;
                assert!(w.robot_fits(p, 1e-9), "approach {p:?} of cell ({i}, {j})");
                assert!((p - Vec2::new(i as f64 + 0.5, j as f64 + 0.5)).norm() <= limit + 1e-12);
            }
        }
    }
    // two rooms of 10 x 10 less the table (6 cells) and the cells along the walls
    assert!((150..=200).contains(&n), "{n} cleanable cells");
}

#[test]
fn a_world_with_walls_comes_back_through_serde_whole() {
    let w = flat();
    let back: World = serde_json::from_str(&serde_json::to_string(&w).unwrap()).unwrap();
    assert_eq!(back, w);
    assert_eq!(back.edges().len(), w.edges().len());
    assert!(
        !back.robot_fits(Vec2::new(10.3, 2.0), 0.0),
        "the wall is still there"
    );
    let bad = r#"{"width": 10, "height": 10, "obstacles": [], "walls": [{"points": [[1, 1]], "thickness": 0.3}]}"#;
    assert!(serde_json::from_str::<World>(bad)
        .unwrap_err()
        .to_string()
        .contains("a wall needs at least 2"));
}

mod short_lists_agree_with_the_reference {
    use super::*;
    use proptest::prelude::*;

    /// A 40 x 30 room of random circles, walls (some thick) and polygons (boxes and triangles).
    fn world(seed: &[f64]) -> World {
        let mut k = 0;
        let mut next = || {
            k += 1;
            seed[k % seed.len()] * (1.0 + (k as f64 * 0.618).fract())
        };
        let circles = (0..12)
            .map(|_| Circle {
                x: 2.0 + next() * 36.0 % 36.0,
                y: 2.0 + next() * 26.0 % 26.0,
                r: 0.2 + next() % 2.0,
            })
            .collect();
        let walls = (0..6)
            .map(|_| Wall {
                points: vec![
                    [next() * 40.0 % 40.0, next() * 30.0 % 30.0],
                    [next() * 40.0 % 40.0, next() * 30.0 % 30.0],
                ],
                thickness: 0.1 + next() % 3.0,
            })
            .collect();
        let mut polygons: Vec<Polygon> = (0..5)
            .map(|_| {
                let (x, y) = (next() * 34.0 % 34.0, next() * 24.0 % 24.0);
                Polygon::from_box(x, y, x + 0.5 + next() % 5.0, y + 0.5 + next() % 5.0)
            })
            .collect();
        polygons.push(Polygon {
            points: vec![[3.0, 20.0], [12.0, 21.0], [6.0, 28.0]],
            kind: None,
            fragile: false,
        });
        World::with_solids(40.0, 30.0, circles, walls, polygons).unwrap()
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]
        #[test]
        fn sweep_clear_and_inside_polygon(seed in proptest::collection::vec(0.0f64..1.0, 8..16),
                                          pts in proptest::collection::vec((0.0f64..40.0, 0.0f64..30.0), 40)) {
            let w = world(&seed);
            for pair in pts.chunks(2) {
                let (a, b) = (Vec2::new(pair[0].0, pair[0].1), Vec2::new(pair[1].0, pair[1].1));
                // long and short segments alike
                let c = a + (b - a) * 0.07;
                for (p, q) in [(a, b), (a, c)] {
                    prop_assert_eq!(w.sweep_clear(p, q, 1e-6), w.sweep_clear_scan(p, q, 1e-6), "{:?} -> {:?}", p, q);
                }
                let brute = w.polygons().iter().any(|poly| poly.contains(a));
                prop_assert_eq!(w.inside_polygon(a), brute);
                // every solid within a robot radius of the segment is visited
                let (mut circles, mut edges) = (Vec::new(), Vec::new());
                w.visit_near_segment(a, b, |o| { circles.push(*o); true }, |e| { edges.push(*e); true });
                for o in w.obstacles() {
                    let near = cleansweep_world::geometry::segment_dist2(a, b, o.centre()).sqrt() <= o.r + 0.5;
                    prop_assert!(!near || circles.contains(o), "{:?} near {:?} -> {:?} missed", o, a, b);
                }
                for e in w.edges() {
                    let near = e.dist2_to_segment(a, b).sqrt() <= e.half + 0.5;
                    prop_assert!(!near || edges.contains(e), "{:?} near {:?} -> {:?} missed", e, a, b);
                }
            }
        }
    }
}

/// The grid of where a disc fits, marked solid by solid, says at every cell what asking `fits` says:
/// for the robot's radius and a person's, with and without slack, in the three rooms, in a room of
/// many small circles (some at the room's edges) and in one of polygons of every shape (a triangle, a
/// tilted square, an L, one crossing itself, one against two walls of the room).
#[test]
fn the_fit_grid_answers_as_fits_at_every_cell() {
    let shape = |points: &[[f64; 2]]| Polygon {
        points: points.to_vec(),
        kind: None,
        fragile: false,
    };
    let shapes = World::with_solids(
        24.0,
        14.0,
        Vec::new(),
        Vec::new(),
        vec![
            shape(&[[1.2, 1.1], [6.3, 1.7], [3.1, 5.9]]),
            shape(&[[10.0, 1.0], [13.1, 4.0], [10.0, 7.05], [6.95, 4.0]]),
            shape(&[
                [15.0, 2.0],
                [21.0, 2.0],
                [21.0, 3.5],
                [16.5, 3.5],
                [16.5, 8.0],
                [15.0, 8.0],
            ]),
            shape(&[[2.0, 8.0], [7.0, 12.5], [7.0, 8.0], [2.0, 12.5]]),
            shape(&[[18.0, 10.0], [24.0, 10.5], [24.0, 14.0], [17.5, 13.0]]),
        ],
    )
    .unwrap();
    let mut circles = Vec::new();
    for k in 0..40 {
        let t = k as f64;
        circles.push(Circle {
            x: (t * 7.3) % 19.0 + 0.5,
            y: (t * 3.1) % 13.0 + 0.5,
            r: 0.15 + (k % 5) as f64 * 0.2,
        });
    }
    let dotted = World::new(20.0, 14.0, circles).unwrap();
    for world in [flat(), dotted, shapes] {
        for (h, r, slack) in [
            (0.5, 0.5, -0.05),
            (0.5, 0.6, -0.05),
            (0.25, 0.5, 0.0),
            (1.0, 0.8, 0.1),
        ] {
            let grid = world.fits_grid(h, r, slack);
            let nx = (world.width() / h).floor() as usize;
            let ny = (world.height() / h).floor() as usize;
            assert_eq!(grid.len(), nx * ny);
            for j in 0..ny {
                for i in 0..nx {
                    let p = Vec2::new((i as f64 + 0.5) * h, (j as f64 + 0.5) * h);
                    assert_eq!(
                        grid[j * nx + i],
                        world.fits(p, r, slack),
                        "cell ({i}, {j}) at {p:?}, h {h}, r {r}, slack {slack}"
                    );
                }
            }
        }
    }
}
