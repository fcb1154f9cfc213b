//! Throwaway timing of the Verlet skin: a full update, a skin build and a re-filter, on a
//! jittered 2D lattice (h = 2 dx, support 4 dx, ~50 neighbours), in lattice order.
//!
//! cargo run --release -p throughflow-neighbors --example time_skin [-- N SKIN]

use std::time::Instant;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use throughflow_neighbors::{NeighborList, NeighborSearch, SearchBox};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let n: usize = args.get(1).map_or(25_000, |a| a.parse().unwrap());
    let skin: f64 = args.get(2).map_or(0.2, |a| a.parse().unwrap());
    let side = (n as f64).sqrt().round() as usize;
    let sbox = SearchBox::new([0.0; 2], [side as f64; 2], [false, true]).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let mut points: Vec<[f64; 2]> = (0..side * side)
        .map(|k| {
            let (i, j) = (k % side, k / side);
            [
                i as f64 + 0.5 + rng.random_range(-0.2..0.2),
                j as f64 + 0.5 + rng.random_range(-0.2..0.2),
            ]
        })
        .collect();
    let radii = vec![4.0; points.len()];
    let labels: Vec<u64> = (0..points.len() as u64).collect();
    let mut list = NeighborList::default();
    let mut plain = NeighborSearch::new();
    let reps = 50;
    let t = Instant::now();
    for _ in 0..reps {
        plain.update(&sbox, &points, &radii, &mut list).unwrap();
    }
    let full = t.elapsed().as_secs_f64() / reps as f64;
    let mut search = NeighborSearch::new();
    search.set_skin(skin).unwrap();
    let (mut build_time, mut filter_time, mut builds, mut filters) = (0.0, 0.0, 0, 0);
    for _ in 0..reps {
        for p in &mut points {
            p[0] += 0.01;
        }
        let t = Instant::now();
        let rebuilt = search
            .update_labelled(&sbox, &points, &radii, &labels, &mut list)
            .unwrap();
        let dt = t.elapsed().as_secs_f64();
        if rebuilt {
            build_time += dt;
            builds += 1;
        } else {
            filter_time += dt;
            filters += 1;
        }
    }
    println!(
        "n {} pairs/point {:.1}: full update {:.2} ms; skin {skin}: build {:.2} ms ({builds}), re-filter {:.2} ms ({filters})",
        points.len(),
        list.total_pairs() as f64 / points.len() as f64,
        1e3 * full,
        1e3 * build_time / builds.max(1) as f64,
        1e3 * filter_time / filters.max(1) as f64
    );
}
