//! Strongly mixed radii (the graded particle distributions of the Re = 100 cylinder): the
//! cells are then sized by the small radii and each cell scans only the cells its own and
//! its neighbours' largest radii can reach. The lists must still equal the brute force
//! exactly, for radii 2-3x apart in bands (graded), for radii spread over 20x (where the
//! block reach is capped), across periodic edges and with exact ties on a lattice.

use proptest::prelude::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use throughflow_neighbors::{brute_force_neighbor_list, NeighborList, NeighborSearch, SearchBox};

/// A 2D box periodic in y (as the cylinder channel), with points on rows whose spacing
/// grows from `fine` at the centre line to `ratio * fine` at the edges, and radius 2x the
/// local spacing; `jitter` moves points by that fraction of their spacing.
fn graded_rows(seed: u64, ratio: f64, jitter: f64) -> (SearchBox<2>, Vec<[f64; 2]>, Vec<f64>) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let sbox = SearchBox::new([-3.0, -2.0], [3.0, 2.0], [false, true]).unwrap();
    let fine = 0.06;
    let (mut points, mut radii) = (Vec::new(), Vec::new());
    let mut y: f64 = -2.0;
    while y < 2.0 {
        let s = fine * (1.0 + (ratio - 1.0) * (y.abs() / 2.0).min(1.0));
        let mut x = -3.0;
        while x < 3.0 {
            let mut p = [
                x + jitter * s * rng.random_range(-0.5..0.5),
                y + jitter * s * rng.random_range(-0.5..0.5),
            ];
            sbox.wrap(&mut p);
            points.push(p);
            radii.push(2.0 * s);
            x += s;
        }
        y += s;
    }
    (sbox, points, radii)
}

fn assert_matches<const D: usize>(sbox: &SearchBox<D>, points: &[[f64; D]], radii: &[f64]) {
    let expected = brute_force_neighbor_list(sbox, points, radii).unwrap();
    let mut got = NeighborList::default();
    NeighborSearch::new()
        .update(sbox, points, radii, &mut got)
        .unwrap();
    for i in 0..points.len() {
        assert_eq!(got.neighbors(i), expected.neighbors(i), "point {i}");
    }
}

#[test]
fn graded_rows_match_brute_force() {
    for (seed, ratio, jitter) in [(1, 3.0, 0.0), (2, 3.0, 0.3), (3, 2.0, 0.0), (4, 5.0, 0.2)] {
        let (sbox, points, radii) = graded_rows(seed, ratio, jitter);
        assert_matches(&sbox, &points, &radii);
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    /// Random clouds with radii spread over up to 20x, any periodic axes, 1-3 D.
    #[test]
    fn spread_radii_match_brute_force(seed in 0u64..1_000_000, spread in 2.0f64..20.0,
                                      mask in 0u32..8, dim in 1usize..=3) {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        match dim {
            1 => check_cloud::<1>(&mut rng, spread, mask, 300),
            2 => check_cloud::<2>(&mut rng, spread, mask, 600),
            _ => check_cloud::<3>(&mut rng, spread, mask, 900),
        }
    }
}

fn check_cloud<const D: usize>(rng: &mut ChaCha8Rng, spread: f64, mask: u32, n: usize) {
    let periodic: [bool; D] = std::array::from_fn(|a| mask & (1 << a) != 0);
    let sbox = SearchBox::new([0.0; D], [2.0; D], periodic).unwrap();
    let points: Vec<[f64; D]> = (0..n)
        .map(|_| std::array::from_fn(|_| rng.random_range(0.0..2.0)))
        .collect();
    let r_max = 0.45;
    let radii: Vec<f64> = (0..n)
        .map(|_| r_max / rng.random_range(1.0..=spread))
        .collect();
    assert_matches(&sbox, &points, &radii);
}
