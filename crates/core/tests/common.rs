//! Shared builders for the core's integration tests.
#![allow(dead_code)]

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use throughflow_core::boundary::{Condition, Zone, ZoneKind};
use throughflow_core::eos::IdealGas;
use throughflow_core::settings::{
    KernelCorrection, PhysicsSettings, SmoothingLength, TimeStepControl,
};
use throughflow_core::{ParticleInit, ParticleKind, Particles};

/// A lattice of `n` particles per axis with spacing `dx` starting at the origin, each
/// position jittered by up to `jitter * dx` (seeded), uniform state.
pub fn jittered_lattice<const D: usize>(
    n: usize,
    dx: f64,
    jitter: f64,
    h_over_dx: f64,
    seed: u64,
) -> Particles<D> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut p = Particles::new();
    let count = n.pow(D as u32);
    for flat in 0..count {
        let mut x = [0.0; D];
        let mut rest = flat;
        for xk in x.iter_mut() {
            *xk = ((rest % n) as f64 + 0.5) * dx + jitter * dx * rng.random_range(-1.0..1.0);
            rest /= n;
        }
        p.push(ParticleInit {
            x,
            v: [0.0; D],
            rho: 1.0,
            e: 2.5,
            m: dx.powi(D as i32),
            h: h_over_dx * dx,
            kind: ParticleKind::Fluid,
        });
    }
    p
}

pub fn settings(correction: KernelCorrection) -> PhysicsSettings {
    PhysicsSettings {
        gas: IdealGas {
            gamma: 1.4,
            gas_constant: 1.0,
        },
        kernel: Default::default(),
        kernel_correction: correction,
        smoothing_length: SmoothingLength::Fixed,
        artificial_viscosity: None,
        physical_viscosity: None,
        repulsion: None,
        density_diffusion: None,
        heat_conduction: None,
        wall_contact: None,
        wall_density: Default::default(),
        wall_proximity: 0.0,
        wall_normal_velocity: Default::default(),
        particle_shifting: None,
        time_step: TimeStepControl::default(),
        duct: None,
    }
}

/// An inlet at x = 0 and an outlet at x = `domain`, both `length` long.
pub fn channel_zones(
    length: f64,
    domain: f64,
    inflow: Condition<1>,
    outflow: Condition<1>,
) -> Vec<Zone<1>> {
    let zone = |name: &str, kind, face, normal, condition| Zone {
        name: name.into(),
        kind,
        face_point: [face],
        normal: [normal],
        length,
        condition,
    };
    vec![
        zone("inlet", ZoneKind::Inflow, 0.0, 1.0, inflow),
        zone("outlet", ZoneKind::Outflow, domain, -1.0, outflow),
    ]
}
