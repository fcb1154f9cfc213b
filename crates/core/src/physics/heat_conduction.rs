//! Heat conduction (Fourier's law, beyond the paper), in Brookshaw's (1985) and Cleary &
//! Monaghan's (1999) form:
//! D e_a/Dt += sum_b m_b (K_a + K_b) / (rho_a rho_b) (e_a - e_b) (x_a - x_b) . grad W_ab / (r^2 + eta^2),
//! the SPH Laplacian of e (plain kernel gradient), for D e/Dt = (1/rho) div(K grad e) with
//! K = k / c_v (for an ideal gas of Prandtl number Pr, K = gamma mu / Pr).
//!
//! Why: the paper's model (eqs. 1-7) conducts no heat, so whatever puts a particle's
//! internal energy off its neighbours' stays with it. Next to a wall, the wall particles'
//! pressures enter each fluid particle's energy rate through the symmetric pressure work of
//! eq. 4, and the viscous heating of the boundary layer stays in the particles that took it
//! up: on the Re = 40 cylinder at dx = 0.05 D the first fluid layer's e scatters by +-1%
//! from particle to particle while the density, smoothed by the density diffusion, does
//! not. At M = 0.1 that is a pressure noise of +-1.4 dynamic pressures. Real gases conduct
//! (air: Pr = 0.71, a thermal diffusivity 2 nu), which damps it at the kernel scale within a
//! few steps. Each pair exchanges equal and opposite energy (m_a times a's rate is minus
//! m_b times b's), so the total energy is kept. Walls are adiabatic: wall pairs exchange
//! nothing. Zone particles take part (the open faces let heat through).

use crate::settings::HeatConduction;

impl HeatConduction {
    /// The pair's contribution to D e_a/Dt: `energy_difference` = e_a - e_b, `m_b`,
    /// `inverse_density_product` = 1 / (rho_a rho_b), `dx_dot_grad` = (x_a - x_b) . grad W_ab
    /// (plain gradient) and 1 / (r^2 + eta^2) (the pair loop shares it with the viscosities).
    #[inline(always)]
    pub fn rate(
        &self,
        energy_difference: f64,
        m_b: f64,
        inverse_density_product: f64,
        dx_dot_grad: f64,
        inverse_softened_r_squared: f64,
    ) -> f64 {
        2.0 * self.conductivity
            * m_b
            * inverse_density_product
            * energy_difference
            * dx_dot_grad
            * inverse_softened_r_squared
    }
}

#[cfg(test)]
mod tests {
    use throughflow_neighbors::{NeighborList, NeighborSearch, SearchBox};

    use super::*;
    use crate::eos::IdealGas;
    use crate::particles::{ParticleInit, ParticleKind, Particles};
    use crate::physics::particle_factors::ParticleFactors;
    use crate::physics::rates::{compute_rates, RateInputs};
    use crate::settings::{KernelCorrection, PhysicsSettings, SmoothingLength, TimeStepControl};

    /// D e/Dt of e = e0 + A sin(k x) at rest on a periodic n x n lattice (uniform rho and
    /// m, h = 2 dx), against the exact (K / rho) lap e = -(K / rho) k^2 (e - e0): the largest
    /// error over the particles relative to the largest exact rate.
    fn sine_error(n: usize) -> f64 {
        let (length, rho, e0, amplitude, conductivity) = (1.0, 1.0, 2.5, 0.01, 0.02);
        let dx = length / n as f64;
        let k = 2.0 * std::f64::consts::PI / length;
        let gas = IdealGas {
            gamma: 1.4,
            gas_constant: 1.0,
        };
        let mut particles = Particles::<2>::new();
        for j in 0..n {
            for i in 0..n {
                let x = [(i as f64 + 0.5) * dx, (j as f64 + 0.5) * dx];
                let e = e0 + amplitude * (k * x[0]).sin();
                let a = particles.push(ParticleInit {
                    x,
                    v: [0.0; 2],
                    rho,
                    e,
                    m: rho * dx * dx,
                    h: 2.0 * dx,
                    kind: ParticleKind::Fluid,
                });
                particles.p[a] = gas.pressure(rho, e);
                particles.c[a] = gas.sound_speed(rho, particles.p[a]);
            }
        }
        let settings = PhysicsSettings {
            gas,
            kernel: Default::default(),
            kernel_correction: KernelCorrection::None,
            smoothing_length: SmoothingLength::Fixed,
            artificial_viscosity: None,
            physical_viscosity: None,
            repulsion: None,
            density_diffusion: None,
            heat_conduction: Some(HeatConduction { conductivity }),
            wall_contact: None,
            wall_density: Default::default(),
            wall_proximity: 0.0,
            wall_normal_velocity: Default::default(),
            particle_shifting: None,
            time_step: TimeStepControl::default(),
            duct: None,
        };
        let sbox = SearchBox::new([0.0, 0.0], [length, length], [true, true]).unwrap();
        let radii: Vec<f64> = particles.h.iter().map(|h| 2.0 * h).collect();
        let mut neighbors = NeighborList::default();
        NeighborSearch::new()
            .update(&sbox, &particles.x, &radii, &mut neighbors)
            .unwrap();
        let factors = ParticleFactors::of(&particles);
        let inputs = RateInputs {
            particles: &particles,
            neighbors: &neighbors,
            sbox: &sbox,
            settings: &settings,
            factors: &factors,
            correction: None,
            duct: None,
            wall_viscous_velocity: None,
        };
        let rates = compute_rates(&inputs);
        // The energy is exchanged pair by pair: the total changes by round-off only.
        let net: f64 = (0..particles.len())
            .map(|a| particles.m[a] * rates[a].de)
            .sum();
        let gross: f64 = (0..particles.len())
            .map(|a| (particles.m[a] * rates[a].de).abs())
            .sum();
        assert!(net.abs() < 1e-12 * gross, "net {net} of {gross}");
        let scale = conductivity / rho * k * k * amplitude;
        (0..particles.len())
            .map(|a| {
                let exact = -conductivity / rho * k * k * (particles.e[a] - e0);
                (rates[a].de - exact).abs() / scale
            })
            .fold(0.0, f64::max)
    }

    #[test]
    fn the_conduction_of_a_sine_wave_converges_to_the_exact_laplacian() {
        // Largest error 4.3% at 20 particles per wavelength, 2.1% at 40 and 1.5% at 80: the
        // O((k h)^2) part halves, and what stays (~1%) is the lattice sum's error at a fixed
        // h / dx and the eta^2 = 0.01 h^2 softening, as for the viscous operator.
        let (coarse, fine) = (sine_error(20), sine_error(40));
        assert!(fine < 0.03, "error at 40 particles per wavelength: {fine}");
        assert!(fine < 0.6 * coarse, "errors {coarse} -> {fine}");
    }

    #[test]
    fn a_hotter_particle_loses_energy_to_its_neighbour() {
        let k = HeatConduction { conductivity: 0.1 };
        // a at x = 0 hotter than b at x = -0.5 (dx = x_a - x_b = 0.5, grad W_ab along -dx)
        let dx_dot_grad = -0.3;
        assert!(k.rate(0.1, 1.0, 1.0, dx_dot_grad, 1.0 / 0.26) < 0.0);
        assert!(k.rate(-0.1, 1.0, 1.0, dx_dot_grad, 1.0 / 0.26) > 0.0);
        assert_eq!(k.rate(0.0, 1.0, 1.0, dx_dot_grad, 1.0 / 0.26), 0.0);
    }

    #[test]
    fn a_pair_exchanges_equal_and_opposite_energy() {
        let k = HeatConduction { conductivity: 0.3 };
        let (m_a, m_b, rho_a, rho_b, e_a, e_b) = (1.1, 0.9, 1.02, 0.97, 2.5, 2.4);
        let (dx_dot_grad, inverse_softened) = (-0.7, 1.0 / 0.3);
        let to_a = m_a
            * k.rate(
                e_a - e_b,
                m_b,
                1.0 / (rho_a * rho_b),
                dx_dot_grad,
                inverse_softened,
            );
        let to_b = m_b
            * k.rate(
                e_b - e_a,
                m_a,
                1.0 / (rho_b * rho_a),
                dx_dot_grad,
                inverse_softened,
            );
        assert!((to_a + to_b).abs() < 1e-15 * to_a.abs());
    }
}
