//! The column-wise pass (physics/rate_columns.rs) against the scalar loop it replaced:
//! `pair_terms` pair by pair, summed in neighbour order. They must agree bitwise.
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use throughflow_neighbors::{NeighborList, NeighborSearch, SearchBox};

use super::*;
use crate::eos::IdealGas;
use crate::particles::{ParticleInit, ParticleKind};
use crate::settings::{
    ArtificialViscosity, DensityDiffusion, DiffusionForm, HeatConduction, KernelCorrection,
    PhysicalViscosity, Repulsion, SmoothingLength, TimeStepControl, ViscositySwitch, WallContact,
    WallDensity,
};

/// Every model on, the repulsion with `exponent`.
fn all_models(exponent: f64) -> PhysicsSettings {
    PhysicsSettings {
        gas: IdealGas {
            gamma: 1.4,
            gas_constant: 1.0,
        },
        kernel: Default::default(),
        kernel_correction: KernelCorrection::BonetLok,
        smoothing_length: SmoothingLength::Fixed,
        artificial_viscosity: Some(ArtificialViscosity {
            alpha: 1.0,
            beta: 2.0,
            switch: Some(ViscositySwitch {
                alpha_min: 0.1,
                decay: 0.2,
            }),
        }),
        physical_viscosity: Some(PhysicalViscosity {
            mu: 0.01,
            form: ViscousForm::ProjectedOnSeparation,
        }),
        repulsion: Some(Repulsion {
            zeta: 0.05,
            exponent,
        }),
        density_diffusion: Some(DensityDiffusion {
            delta: 0.1,
            form: DiffusionForm::Density,
        }),
        heat_conduction: Some(HeatConduction { conductivity: 0.02 }),
        wall_contact: Some(WallContact {
            strength: 4.0,
            range: 0.9,
        }),
        wall_density: WallDensity::KernelSum,
        wall_proximity: 0.0,
        wall_normal_velocity: Default::default(),
        particle_shifting: None,
        time_step: TimeStepControl::default(),
        duct: None,
    }
}

/// A jittered, periodic-in-x lattice with two smoothing lengths, random states and a
/// row of wall particles, its neighbour lists and a mirrored wall velocity.
struct Fixture {
    particles: Particles<2>,
    sbox: SearchBox<2>,
    neighbors: NeighborList,
    factors: ParticleFactors<2>,
    wall_velocity: Vec<Vector<2>>,
}

fn fixture() -> Fixture {
    let (n, dx) = (14, 0.1);
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let gas = all_models(1.0).gas;
    let mut particles = Particles::<2>::new();
    for j in 0..n {
        for i in 0..n {
            let jitter = |rng: &mut ChaCha8Rng| 0.3 * dx * rng.random_range(-1.0..1.0);
            let x = [
                (i as f64 + 0.5) * dx + jitter(&mut rng),
                (j as f64 + 0.5) * dx + jitter(&mut rng),
            ];
            let wall = j == 0;
            particles.push(ParticleInit {
                x,
                v: [rng.random_range(-0.2..0.2), rng.random_range(-0.2..0.2)],
                rho: rng.random_range(0.95..1.05),
                e: rng.random_range(2.4..2.6),
                m: dx * dx * rng.random_range(0.9..1.1),
                h: if i % 3 == 0 { 2.4 * dx } else { 2.0 * dx },
                kind: if wall {
                    ParticleKind::Wall
                } else {
                    ParticleKind::Fluid
                },
            });
        }
    }
    for a in 0..particles.len() {
        particles.p[a] = gas.pressure(particles.rho[a], particles.e[a]);
        particles.c[a] = gas.sound_speed(particles.rho[a], particles.p[a]);
        particles.alpha[a] = rng.random_range(0.1..1.0);
    }
    let sbox = SearchBox::new([0.0, -1.0], [n as f64 * dx, 3.0], [true, false]).unwrap();
    let radii: Vec<f64> = particles.h.iter().map(|h| 2.0 * h).collect();
    let mut neighbors = NeighborList::default();
    NeighborSearch::new()
        .update(&sbox, &particles.x, &radii, &mut neighbors)
        .unwrap();
    let wall_velocity = (0..particles.len())
        .map(|_| [rng.random_range(-0.2..0.2), rng.random_range(-0.2..0.2)])
        .collect();
    let factors = ParticleFactors::of(&particles);
    Fixture {
        particles,
        sbox,
        neighbors,
        factors,
        wall_velocity,
    }
}

/// The scalar loop: each pair's `pair_terms`, summed in neighbour order.
fn scalar_rate(inputs: &RateInputs<'_, 2>, a: usize, corr: Option<&Correction<2>>) -> Rate<2> {
    let p = inputs.particles;
    let mut rate = Rate::<2>::default();
    if let Some(corr) = corr {
        let w0 = inputs
            .settings
            .kernel
            .value_from_inverse::<2>(0.0, inputs.factors[a].inverse_h);
        let g = corr.gradient(w0, &[0.0; 2]);
        let factor = 2.0 * inputs.factors[a].pressure_half;
        for k in 0..2 {
            rate.dv[k] -= p.m[a] * factor * g[k];
        }
    }
    let (mut conducted, mut diffused) = (0.0, 0.0);
    for &b in inputs.neighbors.neighbors(a) {
        let b = b as usize;
        let geometry = PairGeometry::of(inputs.settings.kernel, inputs.factors, inputs.sbox, a, b);
        let pair = pair_terms(inputs, a, b, &geometry, corr);
        let mb = inputs.factors[b].m;
        rate.drho +=
            p.rho[a] * inputs.factors[b].volume * pair.du_dot_grad + pair.density_diffusion;
        let factor = pair.total();
        let share = mb * pair.velocity_difference;
        for k in 0..2 {
            let mut momentum = mb * factor * pair.grad[k];
            momentum -= share * pair.du_viscous[k];
            rate.dv[k] -= momentum - pair.wall_contact * pair.dx[k];
        }
        let mut energy = 0.5 * mb * factor * pair.du_dot_grad;
        energy -= 0.5 * share * dot(&pair.du_viscous, &pair.du_viscous);
        rate.de += energy;
        if let Some(correction) = pair.wall_viscous_correction {
            rate.de += 0.5 * mb * correction;
        }
        conducted += pair.heat_conduction;
        diffused += pair.density_diffusion;
    }
    if inputs.settings.heat_conduction.is_some() {
        rate.de += conducted;
    }
    if let Some(diffusion) = inputs.settings.density_diffusion {
        if diffusion.form.is_isentropic() {
            rate.de += diffusion.energy_rate(inputs.factors[a].pressure_half, diffused);
        }
    }
    rate
}

fn check_bitwise(settings: &PhysicsSettings) {
    let f = fixture();
    let mut inputs = RateInputs {
        particles: &f.particles,
        neighbors: &f.neighbors,
        sbox: &f.sbox,
        settings,
        factors: &f.factors,
        correction: None,
        duct: None,
        wall_viscous_velocity: Some(&f.wall_velocity),
    };
    let mut correction = BonetLok::default();
    let corrected = compute_corrected_rates(&inputs, &mut correction);
    let plain = compute_rates(&inputs);
    inputs.correction = Some(&correction);
    let with_given = compute_rates(&inputs);
    let mut wall_pairs = 0;
    for a in 0..f.particles.len() {
        if !f.particles.kind[a].has_rates() {
            assert_eq!(corrected[a], Rate::default());
            continue;
        }
        wall_pairs += f
            .neighbors
            .neighbors(a)
            .iter()
            .filter(|&&b| f.factors[b as usize].is_wall)
            .count();
        let corr = correction.at(a);
        let expect = scalar_rate(&inputs, a, Some(&corr));
        let (got, given) = (corrected[a], with_given[a]);
        assert_eq!(
            (got.drho, got.dv, got.de),
            (expect.drho, expect.dv, expect.de),
            "particle {a}"
        );
        assert_eq!(
            (given.drho, given.dv, given.de),
            (expect.drho, expect.dv, expect.de)
        );
        let expect_plain = scalar_rate(&inputs, a, None);
        let p = plain[a];
        assert_eq!(
            (p.drho, p.dv, p.de),
            (expect_plain.drho, expect_plain.dv, expect_plain.de)
        );
    }
    assert!(wall_pairs > 100, "the fixture has wall pairs: {wall_pairs}");
}

#[test]
fn column_pass_is_bitwise_the_scalar_pair_loop() {
    check_bitwise(&all_models(1.0));
}

#[test]
fn column_pass_is_bitwise_the_scalar_pair_loop_with_a_repulsion_exponent() {
    check_bitwise(&all_models(4.0));
}

#[test]
fn column_pass_is_bitwise_the_scalar_pair_loop_with_models_off() {
    let mut settings = all_models(1.0);
    settings.artificial_viscosity = None;
    settings.repulsion = None;
    settings.density_diffusion = None;
    settings.heat_conduction = None;
    settings.wall_contact = None;
    check_bitwise(&settings);
}

#[test]
fn column_pass_is_bitwise_the_scalar_pair_loop_with_morris_viscosity() {
    let mut settings = all_models(1.0);
    settings.physical_viscosity = Some(PhysicalViscosity {
        mu: 0.01,
        form: ViscousForm::AlongVelocityDifference,
    });
    check_bitwise(&settings);
    // and with nothing else that needs x_ab . grad W (its own branch fills that column)
    settings.density_diffusion = None;
    settings.heat_conduction = None;
    check_bitwise(&settings);
}

#[test]
fn column_pass_is_bitwise_the_scalar_pair_loop_with_each_diffusion_form() {
    let mut settings = all_models(1.0);
    settings.density_diffusion = Some(DensityDiffusion {
        delta: 0.1,
        form: DiffusionForm::PressureIsentropic,
    });
    check_bitwise(&settings);
    settings.heat_conduction = None;
    check_bitwise(&settings);
}

/// Only the density diffusion's rates, on the fixture at rest; with `uniform_pressure` the
/// internal energy is set so that every particle's pressure is 1 (an entropy scatter, which
/// no pressure difference drives), else the fixture's random densities and energies stay.
fn diffusion_rates_at_rest(
    form: DiffusionForm,
    uniform_pressure: bool,
) -> (Particles<2>, Vec<Rate<2>>) {
    let mut f = fixture();
    let gas = all_models(1.0).gas;
    for a in 0..f.particles.len() {
        f.particles.v[a] = [0.0; 2];
        if uniform_pressure {
            f.particles.e[a] = 1.0 / ((gas.gamma - 1.0) * f.particles.rho[a]);
        }
        f.particles.p[a] = gas.pressure(f.particles.rho[a], f.particles.e[a]);
        f.particles.c[a] = gas.sound_speed(f.particles.rho[a], f.particles.p[a]);
    }
    let factors = ParticleFactors::of(&f.particles);
    let mut settings = all_models(1.0);
    settings.artificial_viscosity = None;
    settings.physical_viscosity = None;
    settings.repulsion = None;
    settings.heat_conduction = None;
    settings.wall_contact = None;
    settings.density_diffusion = Some(DensityDiffusion { delta: 0.1, form });
    let inputs = RateInputs {
        particles: &f.particles,
        neighbors: &f.neighbors,
        sbox: &f.sbox,
        settings: &settings,
        factors: &factors,
        correction: None,
        duct: None,
        wall_viscous_velocity: None,
    };
    let rates = compute_rates(&inputs);
    (f.particles, rates)
}

#[test]
fn the_pressure_form_leaves_an_entropy_scatter_at_uniform_pressure_alone() {
    let (particles, density) = diffusion_rates_at_rest(DiffusionForm::Density, true);
    let (_, pressure) = diffusion_rates_at_rest(DiffusionForm::PressureIsentropic, true);
    let fluid: Vec<usize> = (0..particles.len())
        .filter(|&a| particles.kind[a].has_rates())
        .collect();
    let largest = |rates: &[Rate<2>]| {
        fluid
            .iter()
            .map(|&a| rates[a].drho.abs())
            .fold(0.0, f64::max)
    };
    // Molteni-Colagrossi's form smooths the density scatter (rates of order delta h c
    // drho / h^2 ~ 0.1 here) and so makes a pressure scatter; the pressure form sees
    // differences of p only, here round-off.
    assert!(largest(&density) > 1e-2, "{}", largest(&density));
    assert!(
        largest(&pressure) < 1e-12 * largest(&density),
        "{}",
        largest(&pressure)
    );
    for &a in &fluid {
        assert!(
            pressure[a].de.abs() < 1e-12,
            "particle {a}: {}",
            pressure[a].de
        );
    }
}

#[test]
fn the_pressure_form_moves_each_particle_along_its_isentrope() {
    // At rest with only the diffusion on and the fixture's scatter of pressure, D e =
    // (p / rho^2) D rho for every particle, so the entropy's rate D(ln p - gamma ln rho) =
    // D e / e - (gamma - 1) D rho / rho is 0; Molteni-Colagrossi's form leaves e alone.
    let (particles, isentropic) = diffusion_rates_at_rest(DiffusionForm::PressureIsentropic, false);
    let (_, plain) = diffusion_rates_at_rest(DiffusionForm::Density, false);
    let gamma = all_models(1.0).gas.gamma;
    let mut moved = 0;
    for a in (0..particles.len()).filter(|&a| particles.kind[a].has_rates()) {
        let (rho, e) = (particles.rho[a], particles.e[a]);
        let rate = isentropic[a];
        assert_eq!(plain[a].de, 0.0);
        let entropy_rate = rate.de / e - (gamma - 1.0) * rate.drho / rho;
        assert!(
            entropy_rate.abs() <= 1e-13 * (rate.drho / rho).abs().max(1e-300),
            "{a}"
        );
        moved += usize::from(rate.drho.abs() > 1e-3);
    }
    assert!(moved > 50, "the diffusion acts: {moved}");
}
