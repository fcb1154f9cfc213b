//! What the pair loops read of each particle, packed and computed once per evaluation.
//!
//! The pair loops visit each particle ~50 times (h = 2 dx in 2D). Two things make that cheap:
//! what depends on one particle only (1/rho, p/rho^2, m/rho, its local spacing, 1/h) is
//! computed here once instead of in every pair, which removes most divisions and square
//! roots from the loop bodies; and everything a neighbour contributes sits in one record of
//! two cache lines, instead of a dozen separate arrays (benchmarks/README.md, "Profile
//! history").

use std::ops::Index;

use rayon::prelude::*;

use crate::particles::{ParticleKind, Particles};
use crate::physics::pressure::pressure_half;
use crate::physics::repulsion::local_spacing;
use crate::vector::Vector;

/// One particle as its neighbours see it.
#[derive(Clone, Copy, Debug)]
pub struct ParticleFactor<const D: usize> {
    pub x: Vector<D>,
    pub v: Vector<D>,
    pub rho: f64,
    pub inverse_density: f64,
    /// p / rho^2: the particle's half of the symmetric pressure factor.
    pub pressure_half: f64,
    pub m: f64,
    /// V = m / rho.
    pub volume: f64,
    /// V^(1/D), the particle's share of the repulsion's reference spacing.
    pub spacing: f64,
    pub c: f64,
    pub h: f64,
    pub inverse_h: f64,
    /// The artificial-viscosity coefficient.
    pub alpha: f64,
    pub is_wall: bool,
}

impl<const D: usize> ParticleFactor<D> {
    const ZERO: Self = Self {
        x: [0.0; D],
        v: [0.0; D],
        rho: 0.0,
        inverse_density: 0.0,
        pressure_half: 0.0,
        m: 0.0,
        volume: 0.0,
        spacing: 0.0,
        c: 0.0,
        h: 0.0,
        inverse_h: 0.0,
        alpha: 0.0,
        is_wall: false,
    };
}

#[derive(Clone, Debug)]
pub struct ParticleFactors<const D: usize> {
    particles: Vec<ParticleFactor<D>>,
}

impl<const D: usize> Default for ParticleFactors<D> {
    fn default() -> Self {
        Self {
            particles: Vec::new(),
        }
    }
}

impl<const D: usize> ParticleFactors<D> {
    /// The factors of every particle of `particles`.
    pub fn of(particles: &Particles<D>) -> Self {
        let mut factors = Self::default();
        factors.update(particles);
        factors
    }

    /// Refill for the current state, reusing the buffer.
    pub fn update(&mut self, particles: &Particles<D>) {
        let p = particles;
        self.particles.resize(p.len(), ParticleFactor::ZERO);
        self.particles
            .par_iter_mut()
            .enumerate()
            .for_each(|(i, f)| {
                let inverse_density = 1.0 / p.rho[i];
                let volume = p.m[i] * inverse_density;
                *f = ParticleFactor {
                    x: p.x[i],
                    v: p.v[i],
                    rho: p.rho[i],
                    inverse_density,
                    pressure_half: pressure_half(p.p[i], inverse_density),
                    m: p.m[i],
                    volume,
                    spacing: local_spacing::<D>(volume),
                    c: p.c[i],
                    h: p.h[i],
                    inverse_h: 1.0 / p.h[i],
                    alpha: p.alpha[i],
                    is_wall: p.kind[i] == ParticleKind::Wall,
                }
            });
    }

    pub fn len(&self) -> usize {
        self.particles.len()
    }

    pub fn is_empty(&self) -> bool {
        self.particles.is_empty()
    }
}

impl<const D: usize> Index<usize> for ParticleFactors<D> {
    type Output = ParticleFactor<D>;

    #[inline(always)]
    fn index(&self, i: usize) -> &ParticleFactor<D> {
        &self.particles[i]
    }
}

/// 1 / h_ab with h_ab = (h_a + h_b) / 2: no division when the two are equal (uniform h).
#[inline(always)]
pub fn inverse_pair_h<const D: usize>(a: &ParticleFactor<D>, b: &ParticleFactor<D>) -> f64 {
    if a.h == b.h {
        a.inverse_h
    } else {
        2.0 / (a.h + b.h)
    }
}
