//! The Verlet skin (`set_skin`, `update_labelled`): whatever the points do between updates,
//! the lists are the exact ones (equal to the brute force and to a fresh search), and so are
//! `for_each_within`'s matches; and small moves do re-filter instead of rebuilding.

mod common;

use common::{make_case, Layout};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use throughflow_neighbors::{
    brute_force_neighbor_list, NeighborError, NeighborList, NeighborSearch, SearchBox,
};

/// Move every point by up to `step` per axis (wrapped on periodic axes).
fn jiggle<const D: usize>(
    rng: &mut ChaCha8Rng,
    sbox: &SearchBox<D>,
    points: &mut [[f64; D]],
    step: f64,
) {
    for x in points.iter_mut() {
        for v in x.iter_mut() {
            *v += rng.random_range(-step..step);
        }
        sbox.wrap(x);
    }
}

/// Lists and a sample of `for_each_within` queries of `search` against the brute force and
/// a fresh search of the same points.
fn assert_exact<const D: usize>(
    search: &NeighborSearch<D>,
    lists: &NeighborList,
    sbox: &SearchBox<D>,
    points: &[[f64; D]],
    radii: &[f64],
) {
    let expected = brute_force_neighbor_list(sbox, points, radii).unwrap();
    assert_eq!(*lists, expected, "lists differ from the brute force");
    let mut fresh = NeighborSearch::new();
    let mut fresh_lists = NeighborList::default();
    fresh.update(sbox, points, radii, &mut fresh_lists).unwrap();
    assert_eq!(search.max_radius(), fresh.max_radius());
    for x in points.iter().step_by(7) {
        let radius = 1.3 * search.max_radius();
        let (mut got, mut want) = (Vec::new(), Vec::new());
        search.for_each_within(x, radius, |j, d, r| got.push((j, d, r)));
        fresh.for_each_within(x, radius, |j, d, r| want.push((j, d, r)));
        assert_eq!(got, want, "for_each_within differs from a fresh search's");
    }
}

fn run_sequence<const D: usize>(seed: u64, periodic_mask: u32, variable: bool) -> (usize, usize) {
    let case = make_case::<D>(
        seed,
        600,
        periodic_mask,
        Layout::Lattice { jitter: 0.3 },
        variable,
        20.0,
    );
    let (sbox, mut points, mut radii) = (case.sbox, case.points, case.radii);
    let mut labels: Vec<u64> = (0..points.len() as u64).collect();
    let mut rng = ChaCha8Rng::seed_from_u64(seed + 1);
    let mut search = NeighborSearch::new();
    search.set_skin(0.25).unwrap();
    let mut lists = NeighborList::default();
    let small_radius = radii.iter().cloned().fold(f64::INFINITY, f64::min);
    let (mut rebuilds, mut updates) = (0, 0);
    for step in 0..40 {
        match step % 10 {
            // a large jump: the lists must be rebuilt
            4 => jiggle(&mut rng, &sbox, &mut points, 0.5 * small_radius),
            // a removal, as the solver does it (the last point into the hole)
            6 => {
                let hole = rng.random_range(0..points.len());
                points.swap_remove(hole);
                radii.swap_remove(hole);
                labels.swap_remove(hole);
            }
            // a birth at the end
            7 => {
                let x = points[rng.random_range(0..points.len())];
                points.push(x.map(|v| v + 1e-3));
                radii.push(radii[0]);
                labels.push(10_000 + step);
            }
            // the same points relabelled (a re-sort of the store)
            8 => {
                points.swap(0, 1);
                radii.swap(0, 1);
                labels.swap(0, 1);
            }
            // growing radii (adaptive h)
            9 => radii.iter_mut().for_each(|r| *r *= 1.01),
            _ => jiggle(&mut rng, &sbox, &mut points, 0.01 * small_radius),
        }
        let rebuilt = search
            .update_labelled(&sbox, &points, &radii, &labels, &mut lists)
            .unwrap();
        rebuilds += usize::from(rebuilt);
        updates += 1;
        assert_exact(&search, &lists, &sbox, &points, &radii);
    }
    (rebuilds, updates)
}

#[test]
fn lists_stay_exact_through_moves_births_removals_and_relabelling() {
    for (seed, mask) in [(1, 0b00), (2, 0b01), (3, 0b11)] {
        for variable in [false, true] {
            let (rebuilds, updates) = run_sequence::<2>(seed, mask, variable);
            // Each of the steps 4, 6, 7, 8 (and 9, radii grown past the skin only after
            // some steps) of every ten forces a rebuild; the small moves must not.
            assert!(
                rebuilds < updates / 2,
                "{rebuilds} rebuilds in {updates} updates: small moves should re-filter"
            );
            assert!(rebuilds >= 4 * updates / 10, "{rebuilds} rebuilds");
        }
    }
    let (rebuilds, updates) = run_sequence::<3>(4, 0b101, true);
    assert!(rebuilds < updates / 2);
    let (rebuilds, updates) = run_sequence::<1>(5, 0b1, false);
    assert!(rebuilds < updates / 2);
}

#[test]
fn small_moves_refilter_and_large_ones_rebuild() {
    let case = make_case::<2>(9, 400, 0b01, Layout::Cloud, false, 20.0);
    let (sbox, mut points, radii) = (case.sbox, case.points, case.radii);
    let labels: Vec<u64> = (0..points.len() as u64).collect();
    let mut search = NeighborSearch::new();
    search.set_skin(0.2).unwrap();
    let mut lists = NeighborList::default();
    assert!(search
        .update_labelled(&sbox, &points, &radii, &labels, &mut lists)
        .unwrap());
    // Every point 0.04 r along x: within the usable 0.09 r half-skin, so a re-filter.
    let r = radii[0];
    for x in points.iter_mut() {
        x[0] += 0.04 * r;
        sbox.wrap(x);
    }
    assert!(!search
        .update_labelled(&sbox, &points, &radii, &labels, &mut lists)
        .unwrap());
    assert_exact(&search, &lists, &sbox, &points, &radii);
    // Another 0.06 r: 0.10 r from the build, past it, so a rebuild.
    for x in points.iter_mut() {
        x[0] += 0.06 * r;
        sbox.wrap(x);
    }
    assert!(search
        .update_labelled(&sbox, &points, &radii, &labels, &mut lists)
        .unwrap());
    assert_exact(&search, &lists, &sbox, &points, &radii);
}

#[test]
fn without_a_skin_every_update_rebuilds_and_bad_input_is_refused() {
    let case = make_case::<2>(11, 100, 0, Layout::Cloud, false, 10.0);
    let labels: Vec<u64> = (0..case.points.len() as u64).collect();
    let mut search = NeighborSearch::new();
    let mut lists = NeighborList::default();
    for _ in 0..2 {
        assert!(search
            .update_labelled(&case.sbox, &case.points, &case.radii, &labels, &mut lists)
            .unwrap());
    }
    assert_eq!(
        search.update_labelled(
            &case.sbox,
            &case.points,
            &case.radii,
            &labels[1..],
            &mut lists
        ),
        Err(NeighborError::LabelMismatch {
            points: case.points.len(),
            labels: case.points.len() - 1
        })
    );
    for skin in [-0.1, f64::NAN, f64::INFINITY] {
        assert!(matches!(
            search.set_skin(skin),
            Err(NeighborError::BadSkin { .. })
        ));
    }
}

#[test]
fn a_skin_too_wide_for_the_period_falls_back_to_exact_builds() {
    // Radius 0.45 of a period of 1: the enlarged 0.54 would break the minimum image.
    let sbox = SearchBox::new([0.0, 0.0], [1.0, 4.0], [true, false]).unwrap();
    let points: Vec<[f64; 2]> = (0..40)
        .map(|k| [0.025 * k as f64, 0.1 * k as f64])
        .collect();
    let radii = vec![0.45; points.len()];
    let labels: Vec<u64> = (0..points.len() as u64).collect();
    let mut search = NeighborSearch::new();
    search.set_skin(0.2).unwrap();
    let mut lists = NeighborList::default();
    for _ in 0..2 {
        assert!(search
            .update_labelled(&sbox, &points, &radii, &labels, &mut lists)
            .unwrap());
        assert_exact(&search, &lists, &sbox, &points, &radii);
    }
}
