//! The force on wall particles (boundary::wall_force) against analytic pressure fields on a
//! disk of wall rings surrounded by fluid rings, the cylinder case's layout: a uniform
//! pressure gives no net force, a linear one the buoyancy-like -grad p times the body's area.

mod common;

use std::f64::consts::PI;

use throughflow_core::boundary::wall_force::{wall_force, wall_particle_forces, WallForce};
use throughflow_core::correction::BonetLok;
use throughflow_core::physics::particle_factors::ParticleFactors;
use throughflow_core::physics::RateInputs;
use throughflow_core::settings::{
    KernelCorrection, PhysicalViscosity, PhysicsSettings, Repulsion, ViscousForm, WallContact,
};
use throughflow_core::{ParticleInit, ParticleKind, Particles, SearchBox};
use throughflow_neighbors::brute_force_neighbor_list;

const GAMMA: f64 = 1.4;
const RADIUS: f64 = 0.5;
const DX: f64 = 0.05;

/// Rings at r = R -+ (k + 1/2) dx: `wall` inside, `fluid` outside, staggered by half a
/// spacing ring to ring, each with an even count (mirror-symmetric about both axes); each
/// particle's pressure from `pressure(x, y)`, density 1, at rest.
fn disk(wall: usize, fluid: usize, pressure: impl Fn(f64, f64) -> f64) -> Particles<2> {
    let mut p = Particles::new();
    let mut ring = |r: f64, k: usize, kind: ParticleKind| {
        let n = 2 * (PI * r / DX).round() as usize;
        for i in 0..n {
            let t = 2.0 * PI * (i as f64 + 0.5 * (k % 2) as f64) / n as f64;
            let x = [r * t.cos(), r * t.sin()];
            p.push(ParticleInit {
                x,
                v: [0.0, 0.0],
                rho: 1.0,
                e: pressure(x[0], x[1]) / (GAMMA - 1.0),
                m: 2.0 * PI * r * DX / n as f64,
                h: 2.0 * DX,
                kind,
            });
        }
    };
    for k in 0..wall {
        ring(RADIUS - (k as f64 + 0.5) * DX, k + 1, ParticleKind::Wall);
    }
    for k in 0..fluid {
        ring(RADIUS + (k as f64 + 0.5) * DX, k, ParticleKind::Fluid);
    }
    for i in 0..p.len() {
        p.p[i] = (GAMMA - 1.0) * p.rho[i] * p.e[i];
        p.c[i] = (GAMMA * p.p[i] / p.rho[i]).sqrt();
    }
    p
}

/// The total force and the force per wall particle on `particles` (at rest).
fn forces_on(
    particles: &Particles<2>,
    correction: KernelCorrection,
    gauge: f64,
) -> (WallForce<2>, Vec<(u64, WallForce<2>)>) {
    forces_with(particles, correction, gauge, |_| {})
}

/// As `forces_on`, with the settings changed by `adjust` first.
fn forces_with(
    particles: &Particles<2>,
    correction: KernelCorrection,
    gauge: f64,
    adjust: impl Fn(&mut PhysicsSettings),
) -> (WallForce<2>, Vec<(u64, WallForce<2>)>) {
    let sbox = SearchBox::new([0.0, 0.0], [0.0, 0.0], [false, false]).unwrap();
    let radii: Vec<f64> = particles.h.iter().map(|h| 2.0 * h).collect();
    let neighbors = brute_force_neighbor_list(&sbox, &particles.x, &radii).unwrap();
    let mut settings = common::settings(correction);
    settings.physical_viscosity = Some(PhysicalViscosity {
        mu: 0.01,
        form: ViscousForm::ProjectedOnSeparation,
    });
    adjust(&mut settings);
    let mut bonet_lok = BonetLok::default();
    let kinds = &particles.kind;
    bonet_lok.compute(
        particles,
        &ParticleFactors::of(particles),
        &neighbors,
        &sbox,
        settings.kernel,
        |i| kinds[i].has_rates(),
    );
    let factors = ParticleFactors::of(particles);
    let inputs = RateInputs {
        particles,
        neighbors: &neighbors,
        sbox: &sbox,
        settings: &settings,
        correction: (correction == KernelCorrection::BonetLok).then_some(&bonet_lok),
        duct: None,
        wall_viscous_velocity: None,
        factors: &factors,
    };
    (
        wall_force(&inputs, gauge),
        wall_particle_forces(&inputs, gauge),
    )
}

fn force_on(particles: &Particles<2>, correction: KernelCorrection, gauge: f64) -> WallForce<2> {
    forces_on(particles, correction, gauge).0
}

#[test]
fn uniform_pressure_gives_no_net_force() {
    for correction in [KernelCorrection::None, KernelCorrection::BonetLok] {
        let f = force_on(&disk(4, 8, |_, _| 1.0), correction, 0.0);
        let scale = 1.0 * 2.0 * RADIUS; // p D: the force on one side
        let net = f.total();
        assert!(
            net[0].abs() < 1e-12 * scale && net[1].abs() < 1e-12 * scale,
            "{correction:?}: net force {net:?} from a uniform pressure"
        );
        // At rest there is no viscous force.
        assert_eq!(f.viscous, [0.0, 0.0]);
    }
}

#[test]
fn the_repulsion_and_the_contact_force_have_a_part_of_their_own() {
    // Both scale with the absolute pressure or the distance, not with the pressure field:
    // the pressure part must be the same with them on or off, and the parts must add up to
    // the force the fluid feels.
    let mut particles = disk(4, 8, |x, _| 2.0 + 0.3 * x);
    // (one fluid particle pushed within the contact force's range of the outer wall ring)
    let first_fluid = particles
        .kind
        .iter()
        .position(|k| *k == ParticleKind::Fluid)
        .unwrap();
    for k in 0..2 {
        particles.x[first_fluid][k] *= (RADIUS - 0.1 * DX) / (RADIUS + 0.5 * DX);
    }
    let on = |s: &mut PhysicsSettings| {
        s.repulsion = Some(Repulsion {
            zeta: 0.05,
            exponent: 1.0,
        });
        s.wall_contact = Some(WallContact {
            strength: 4.0,
            range: 0.9,
        });
    };
    let (plain, plain_each) = forces_with(&particles, KernelCorrection::BonetLok, 2.0, |_| {});
    let (with, with_each) = forces_with(&particles, KernelCorrection::BonetLok, 2.0, on);
    assert_eq!(plain.repulsion, [0.0, 0.0]);
    assert!(
        with.repulsion[0].abs() > 1e-3,
        "repulsion part {:?}",
        with.repulsion
    );
    for ((_, a), (_, b)) in plain_each.iter().zip(&with_each) {
        for k in 0..2 {
            assert!((a.pressure[k] - b.pressure[k]).abs() <= 1e-14 * (1.0 + a.pressure[k].abs()));
        }
    }
    let total = with.total();
    for k in 0..2 {
        let parts = with.pressure[k] + with.repulsion[k] + with.viscous[k] + with.artificial[k];
        assert!((total[k] - parts).abs() < 1e-14);
    }
}

#[test]
fn linear_pressure_gives_the_buoyancy_force() {
    // p = p0 + G x: the body feels -G pi R^2 along x (Archimedes), nothing along y.
    let gradient = 0.3;
    let particles = disk(4, 8, |x, _| 2.0 + gradient * x);
    let exact = -gradient * PI * RADIUS * RADIUS;
    let f = force_on(&particles, KernelCorrection::BonetLok, 0.0);
    let error = (f.pressure[0] - exact).abs() / exact.abs();
    println!(
        "buoyancy {} against {exact}: {:.3}% off",
        f.pressure[0],
        100.0 * error
    );
    assert!(
        error < 0.005,
        "buoyancy {} against {exact} ({:.2}% off)",
        f.pressure[0],
        100.0 * error
    );
    assert!(f.pressure[1].abs() < 1e-12, "lift {}", f.pressure[1]);
}

#[test]
fn a_moving_fluid_drags_the_body_along() {
    // Fluid moving at +U past a wall at rest: the viscous force on the wall points along +x.
    let mut particles = disk(4, 8, |_, _| 1.0);
    for i in 0..particles.len() {
        if particles.kind[i] == ParticleKind::Fluid {
            particles.v[i] = [0.1, 0.0];
        }
    }
    let f = force_on(&particles, KernelCorrection::BonetLok, 0.0);
    assert!(f.viscous[0] > 0.0, "viscous force {:?}", f.viscous);
    assert!(f.viscous[1].abs() < 1e-12 * f.viscous[0]);
    // Morris's form drags it the same way, and its part is the viscous one
    let morris = |settings: &mut PhysicsSettings| {
        settings.physical_viscosity = Some(PhysicalViscosity {
            mu: 0.01,
            form: ViscousForm::AlongVelocityDifference,
        });
    };
    let (g, _) = forces_with(&particles, KernelCorrection::BonetLok, 0.0, morris);
    assert!(g.viscous[0] > 0.0, "Morris: viscous force {:?}", g.viscous);
    assert!(g.viscous[1].abs() < 1e-12 * g.viscous[0]);
    assert_eq!(g.pressure, f.pressure);
}

#[test]
fn the_gauge_removes_the_uniform_part_on_an_irregular_layout() {
    // Rings with odd counts are not symmetric front to back: a uniform pressure leaves a
    // cancellation error, which measuring the pressure from itself removes exactly.
    let mut particles = disk(4, 8, |_, _| 1.0);
    for i in 0..particles.len() {
        let t = i as f64 * 0.7;
        particles.x[i][0] += 0.05 * DX * t.sin();
        particles.x[i][1] += 0.05 * DX * t.cos();
    }
    let absolute = force_on(&particles, KernelCorrection::BonetLok, 0.0);
    assert!(
        absolute.pressure[0].abs() > 1e-8,
        "the layout should not cancel: {absolute:?}"
    );
    let gauged = force_on(&particles, KernelCorrection::BonetLok, 1.0);
    assert_eq!(gauged.pressure, [0.0, 0.0]);
    // A linear field on top: the gauge leaves the buoyancy as it was.
    let gradient = 0.3;
    let mut linear = particles.clone();
    for i in 0..linear.len() {
        let p = 2.0 + gradient * linear.x[i][0];
        linear.e[i] = p / (GAMMA - 1.0);
        linear.p[i] = p;
    }
    let exact = -gradient * PI * RADIUS * RADIUS;
    let f = force_on(&linear, KernelCorrection::BonetLok, 2.0);
    assert!(
        (f.pressure[0] - exact).abs() < 0.005 * exact.abs(),
        "{} against {exact}",
        f.pressure[0]
    );
}

#[test]
fn the_wall_particle_forces_add_up_to_the_total_and_give_the_local_traction() {
    // p = p0 + G x measured from p0: the traction on the surface is -G x n per unit length.
    let gradient = 0.3;
    let mut particles = disk(4, 8, |x, _| 2.0 + gradient * x);
    for i in 0..particles.len() {
        if particles.kind[i] == ParticleKind::Fluid {
            particles.v[i] = [0.1, 0.0];
        }
    }
    let (total, per_particle) = forces_on(&particles, KernelCorrection::BonetLok, 2.0);
    let walls = particles
        .kind
        .iter()
        .filter(|k| **k == ParticleKind::Wall)
        .count();
    assert_eq!(per_particle.len(), walls);
    let mut sum = WallForce::default();
    for (_, f) in &per_particle {
        sum.add_scaled(f, 1.0);
    }
    for k in 0..2 {
        for (a, b) in [
            (sum.pressure[k], total.pressure[k]),
            (sum.viscous[k], total.viscous[k]),
        ] {
            assert!((a - b).abs() <= 1e-12 * (1.0 + b.abs()), "{a} against {b}");
        }
    }
    // The x force on the half facing +x: -int G R cos(phi) cos(phi) R dphi over it,
    // -pi G R^2 / 2. (Each particle's force points along its pairs, so it is the traction
    // spread over about h / R in angle: projected on each particle's own normal, the
    // normal force on that half comes out 5% low here, -0.1426 against -0.15.)
    let position: std::collections::HashMap<u64, [f64; 2]> = (0..particles.len())
        .map(|i| (particles.id[i], particles.x[i]))
        .collect();
    let along_x: f64 = per_particle
        .iter()
        .filter(|(id, _)| position[id][0] > 0.0)
        .map(|(_, f)| f.pressure[0])
        .sum();
    let exact = -0.5 * PI * gradient * RADIUS * RADIUS;
    assert!(
        (along_x - exact).abs() < 0.005 * exact.abs(),
        "x force on the +x half {along_x} against {exact}"
    );
}
