//! The diagnostics' particle distribution (simulation/distribution.rs): the closest fluid
//! pair in units of h and the count of pairs under CLOSE_PAIR_IN_H, on a lattice and with
//! particles placed beside it, across a periodic side too.

mod common;

use throughflow_core::settings::KernelCorrection;
use throughflow_core::{ParticleInit, ParticleKind, Particles, SearchBox, Simulation};

fn lattice_with(extra: &[[f64; 2]]) -> Simulation<2> {
    let n = 12;
    let dx = 1.0 / n as f64;
    let mut p = Particles::new();
    let mut push = |x: [f64; 2]| {
        p.push(ParticleInit {
            x,
            v: [0.0; 2],
            rho: 1.0,
            e: 2.5,
            m: dx * dx,
            h: 2.0 * dx,
            kind: ParticleKind::Fluid,
        })
    };
    for a in 0..n {
        for b in 0..n {
            push([(a as f64 + 0.5) * dx, (b as f64 + 0.5) * dx]);
        }
    }
    for &x in extra {
        push(x);
    }
    let sbox = SearchBox::new([0.0, 0.0], [1.0, 1.0], [true, true]).unwrap();
    Simulation::new(p, common::settings(KernelCorrection::None), sbox).unwrap()
}

#[test]
fn a_lattice_has_no_close_pair_and_its_closest_is_one_spacing() {
    let d = lattice_with(&[]).particle_distribution().unwrap();
    assert_eq!(d.close_pairs, 0);
    assert!((d.closest_pair_in_h - 0.5).abs() < 1e-12, "{d:?}"); // dx / h = 1/2
}

#[test]
fn a_particle_beside_a_lattice_site_is_one_close_pair() {
    let dx = 1.0 / 12.0;
    // 0.02 dx = 0.01 h from the site at (0.5 dx, 0.5 dx), across the periodic corner
    // from nothing: the pair is found through the search like any other.
    let d = lattice_with(&[[0.52 * dx, 0.5 * dx]])
        .particle_distribution()
        .unwrap();
    assert_eq!(d.close_pairs, 1, "{d:?}");
    assert!((d.closest_pair_in_h - 0.01).abs() < 1e-9, "{d:?}");
}

#[test]
fn pairs_across_a_periodic_side_count() {
    let dx = 1.0 / 12.0;
    // Two particles 0.02 dx either side of x = 0 = 1, between two rows of sites.
    let d = lattice_with(&[[0.01 * dx, 1.0 * dx], [1.0 - 0.01 * dx, 1.0 * dx]])
        .particle_distribution()
        .unwrap();
    assert_eq!(d.close_pairs, 1, "{d:?}");
    assert!((d.closest_pair_in_h - 0.01).abs() < 1e-9, "{d:?}");
}
