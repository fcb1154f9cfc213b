//! `cell_order`: a permutation that puts points cell by cell, after which the same points
//! give the same neighbour pairs and are their own cell order.

mod common;

use common::{make_case, Layout};
use throughflow_neighbors::{NeighborList, NeighborSearch};

fn pairs(list: &NeighborList, original: impl Fn(usize) -> usize) -> Vec<(usize, usize)> {
    let mut out: Vec<(usize, usize)> = (0..list.len())
        .flat_map(|i| {
            let a = original(i);
            list.neighbors(i)
                .iter()
                .map(move |&j| (a, j as usize))
                .collect::<Vec<_>>()
        })
        .map(|(a, j)| (a, original(j)))
        .collect();
    out.sort_unstable();
    out
}

#[test]
fn reordered_points_keep_their_neighbours_and_are_in_cell_order() {
    let case = make_case::<2>(11, 5_000, 0b01, Layout::Cloud, true, 30.0);
    let mut search = NeighborSearch::<2>::new();
    let order = search
        .cell_order(&case.sbox, &case.points, &case.radii)
        .unwrap()
        .to_vec();
    let mut seen = vec![false; case.points.len()];
    for &i in &order {
        assert!(!seen[i as usize], "index {i} twice");
        seen[i as usize] = true;
    }
    assert!(seen.iter().all(|&s| s), "not a permutation");
    assert!(
        order.windows(2).any(|w| w[0] > w[1]),
        "a random cloud is not already in cell order"
    );

    let points: Vec<[f64; 2]> = order.iter().map(|&i| case.points[i as usize]).collect();
    let radii: Vec<f64> = order.iter().map(|&i| case.radii[i as usize]).collect();
    let mut before = NeighborList::default();
    let mut after = NeighborList::default();
    search
        .update(&case.sbox, &case.points, &case.radii, &mut before)
        .unwrap();
    search
        .update(&case.sbox, &points, &radii, &mut after)
        .unwrap();
    assert_eq!(pairs(&before, |i| i), pairs(&after, |t| order[t] as usize));

    let again = search.cell_order(&case.sbox, &points, &radii).unwrap();
    assert!(again.iter().enumerate().all(|(t, &i)| i as usize == t));
}

#[test]
fn bad_input_is_refused_as_by_update() {
    let case = make_case::<2>(3, 100, 0b00, Layout::Cloud, false, 10.0);
    let mut radii = case.radii.clone();
    radii[5] = -1.0;
    let mut search = NeighborSearch::<2>::new();
    assert!(search.cell_order(&case.sbox, &case.points, &radii).is_err());
    assert!(search.cell_order(&case.sbox, &[], &[]).unwrap().is_empty());
}
