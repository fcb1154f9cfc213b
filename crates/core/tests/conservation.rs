//! Without correction each pair term is antisymmetric: mass and momentum are conserved to
//! round-off in a periodic box, total energy to the integrator's second order, with either
//! form of the physical viscosity.

mod common;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use throughflow_core::diagnostics::global_sums;
use throughflow_core::settings::{
    ArtificialViscosity, KernelCorrection, PhysicalViscosity, Repulsion, ViscousForm,
};
use throughflow_core::{SearchBox, Simulation};

const FORMS: [ViscousForm; 2] = [
    ViscousForm::ProjectedOnSeparation,
    ViscousForm::AlongVelocityDifference,
];

fn periodic_run(steps: u64, dt: f64, form: ViscousForm) -> (f64, f64, f64) {
    let n = 16;
    let dx = 1.0 / n as f64;
    let mut particles = common::jittered_lattice::<2>(n, dx, 0.1, 1.3, 5);
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    for v in particles.v.iter_mut() {
        *v = [rng.random_range(-0.2..0.2), rng.random_range(-0.2..0.2)];
    }
    let mut settings = common::settings(KernelCorrection::None);
    settings.artificial_viscosity = Some(ArtificialViscosity {
        alpha: 1.0,
        beta: 2.0,
        switch: None,
    });
    settings.physical_viscosity = Some(PhysicalViscosity { mu: 0.01, form });
    settings.repulsion = Some(Repulsion {
        zeta: 0.05,
        exponent: 1.0,
    });
    let sbox = SearchBox::new([0.0, 0.0], [1.0, 1.0], [true, true]).unwrap();
    let mut sim = Simulation::new(particles, settings, sbox).unwrap();
    let before = global_sums(sim.particles());
    for _ in 0..steps {
        sim.step(dt).unwrap();
    }
    let after = global_sums(sim.particles());
    let momentum_drift = (0..2)
        .map(|k| (after.momentum[k] - before.momentum[k]).abs())
        .fold(0.0, f64::max);
    (
        (after.mass - before.mass).abs(),
        momentum_drift,
        (after.total_energy() - before.total_energy()).abs() / before.total_energy(),
    )
}

#[test]
fn mass_and_momentum_to_round_off() {
    for form in FORMS {
        let (mass, momentum, _) = periodic_run(50, 1e-3, form);
        assert!(mass < 1e-14, "{form:?}: mass drift {mass:e}");
        assert!(momentum < 1e-14, "{form:?}: momentum drift {momentum:e}");
    }
}

#[test]
fn energy_error_is_second_order_in_dt() {
    // Same simulated time, halved step: the energy error must drop by ~4 (bound: > 3).
    for form in FORMS {
        let (_, _, coarse) = periodic_run(40, 2e-3, form);
        let (_, _, fine) = periodic_run(80, 1e-3, form);
        assert!(coarse < 1e-4, "{form:?}: relative energy error {coarse:e}");
        assert!(
            coarse / fine > 3.0,
            "{form:?}: ratio {} (coarse {coarse:e}, fine {fine:e})",
            coarse / fine
        );
    }
}
