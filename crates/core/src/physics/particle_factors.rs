//! Per-particle factors of the pair terms, computed once per rates evaluation.
//!
//! The pair loops visit each particle ~50 times (h = 2 dx in 2D); what depends on one
//! particle only (1/rho, p/rho^2, m/rho, its local spacing and 1/h) is computed here once
//! instead of in every pair, which removes most of the divisions and square roots from
//! the loop bodies (benchmarks/README.md, "Profile history").

use rayon::prelude::*;

use crate::particles::Particles;
use crate::physics::pressure::pressure_half;
use crate::physics::repulsion::local_spacing;

#[derive(Clone, Debug, Default)]
pub struct ParticleFactors {
    pub inverse_density: Vec<f64>,
    /// p / rho^2: the particle's half of the symmetric pressure factor.
    pub pressure_over_density_squared: Vec<f64>,
    /// V = m / rho.
    pub volume: Vec<f64>,
    /// V^(1/D), the particle's share of the repulsion's reference spacing.
    pub spacing: Vec<f64>,
    pub inverse_h: Vec<f64>,
}

impl ParticleFactors {
    /// The factors of every particle of `particles`.
    pub fn of<const D: usize>(particles: &Particles<D>) -> Self {
        let mut factors = Self::default();
        factors.update(particles);
        factors
    }

    /// Refill for the current state, reusing the buffers.
    pub fn update<const D: usize>(&mut self, particles: &Particles<D>) {
        let n = particles.len();
        for column in [
            &mut self.inverse_density,
            &mut self.pressure_over_density_squared,
            &mut self.volume,
            &mut self.spacing,
            &mut self.inverse_h,
        ] {
            column.resize(n, 0.0);
        }
        let p = particles;
        (
            &mut self.inverse_density,
            &mut self.pressure_over_density_squared,
            &mut self.volume,
            &mut self.spacing,
        )
            .into_par_iter()
            .enumerate()
            .for_each(|(i, (inverse, pressure, volume, spacing))| {
                *inverse = 1.0 / p.rho[i];
                *pressure = pressure_half(p.p[i], *inverse);
                *volume = p.m[i] * *inverse;
                *spacing = local_spacing::<D>(*volume);
            });
        self.inverse_h
            .par_iter_mut()
            .zip(p.h.par_iter())
            .for_each(|(inverse, &h)| *inverse = 1.0 / h);
    }

    /// 1 / h_ab with h_ab = (h_a + h_b) / 2: no division when the two are equal (uniform h).
    #[inline(always)]
    pub fn inverse_pair_h(&self, h_a: f64, h_b: f64, a: usize) -> f64 {
        if h_a == h_b {
            self.inverse_h[a]
        } else {
            2.0 / (h_a + h_b)
        }
    }
}
