//! Bonet & Lok (1999) mixed kernel and gradient correction.
//!
//! Shepard-corrected kernel W~_ab = W_ab / S_a with S_a = sum_b V_b W_ab (self included), whose
//! gradient is grad W~_ab = (grad W_ab - W~_ab grad S_a) / S_a, then the corrected gradient
//! grad^ W~_ab = L_a grad W~_ab with L_a = M_a^{-1},
//! M_a = sum_b V_b grad W~_ab (x_b - x_a)^T.
//! With it, sum_b V_b (f_b - f_a) grad^ W~_ab is the exact gradient of any linear f, on any
//! particle arrangement and with truncated support, and sum_b V_b grad^ W~_ab = 0 when the
//! self term b = a is included.
//!
//! M_a is assembled in one pass over the neighbours from the raw sums
//! A = sum V_b grad W_ab (x_b - x_a)^T and B = sum V_b W_ab (x_b - x_a):
//! M_a = A / S - grad S B^T / S^2.

use rayon::prelude::*;
use throughflow_neighbors::{NeighborList, SearchBox};

use crate::kernel::CubicSpline;
use crate::particles::Particles;
use crate::physics::particle_factors::ParticleFactors;
use crate::vector::{identity, invert, mat_vec, norm, Matrix, Vector};

/// Pivot tolerance below which M_a counts as singular (too few or collinear neighbours);
/// such a particle falls back to the Shepard-corrected gradient (L_a = I).
const SINGULAR_TOLERANCE: f64 = 1e-10;

/// Per-particle correction data, filled for the particles that evolve.
#[derive(Clone, Debug, Default)]
pub struct BonetLok<const D: usize> {
    pub shepard: Vec<f64>,
    /// 1 / S, so that the pair loops multiply.
    pub inverse_shepard: Vec<f64>,
    pub grad_shepard: Vec<Vector<D>>,
    pub inverse_moment: Vec<Matrix<D>>,
    /// Particles whose moment matrix was singular this pass.
    pub singular_count: usize,
}

struct ParticleCorrection<const D: usize> {
    shepard: f64,
    grad_shepard: Vector<D>,
    inverse_moment: Matrix<D>,
    singular: bool,
}

impl<const D: usize> BonetLok<D> {
    /// Compute S, grad S and L for every particle for which `needed(i)` holds (others get
    /// S = 1, grad S = 0, L = I).
    pub fn compute<F>(
        &mut self,
        particles: &Particles<D>,
        factors: &ParticleFactors,
        neighbors: &NeighborList,
        sbox: &SearchBox<D>,
        needed: F,
    ) where
        F: Fn(usize) -> bool + Sync,
    {
        let n = particles.len();
        let results: Vec<ParticleCorrection<D>> = (0..n)
            .into_par_iter()
            .map(|a| {
                if needed(a) {
                    correct_one(particles, factors, neighbors, sbox, a)
                } else {
                    ParticleCorrection {
                        shepard: 1.0,
                        grad_shepard: [0.0; D],
                        inverse_moment: identity(),
                        singular: false,
                    }
                }
            })
            .collect();
        self.shepard.clear();
        self.inverse_shepard.clear();
        self.grad_shepard.clear();
        self.inverse_moment.clear();
        self.singular_count = 0;
        for r in results {
            self.shepard.push(r.shepard);
            self.inverse_shepard.push(1.0 / r.shepard);
            self.grad_shepard.push(r.grad_shepard);
            self.inverse_moment.push(r.inverse_moment);
            self.singular_count += usize::from(r.singular);
        }
    }

    /// The corrected gradient grad^ W~_ab for particle `a`, from the raw kernel value `w` and
    /// gradient `grad_w` of the pair (for b = a pass w = W(0) and grad_w = 0).
    #[inline]
    pub fn corrected_gradient(&self, a: usize, w: f64, grad_w: &Vector<D>) -> Vector<D> {
        let inverse_s = self.inverse_shepard[a];
        let gs = &self.grad_shepard[a];
        let shepard_w = w * inverse_s;
        let mut g = [0.0; D];
        for k in 0..D {
            g[k] = (grad_w[k] - shepard_w * gs[k]) * inverse_s;
        }
        mat_vec(&self.inverse_moment[a], &g)
    }
}

fn correct_one<const D: usize>(
    particles: &Particles<D>,
    factors: &ParticleFactors,
    neighbors: &NeighborList,
    sbox: &SearchBox<D>,
    a: usize,
) -> ParticleCorrection<D> {
    let xa = &particles.x[a];
    let ha = particles.h[a];
    let mut s = particles.volume(a) * CubicSpline::<D>::value(0.0, ha);
    let mut gs = [0.0; D];
    let mut moment_a = [[0.0; D]; D];
    let mut moment_b = [0.0; D];
    for &b in neighbors.neighbors(a) {
        let b = b as usize;
        let dx = sbox.displacement(xa, &particles.x[b]);
        let r = norm(&dx);
        let inverse_h = factors.inverse_pair_h(ha, particles.h[b], a);
        let vb = factors.volume[b];
        let (w, dw) = CubicSpline::<D>::value_and_derivative(r, inverse_h);
        let g = CubicSpline::<D>::gradient_from_derivative(&dx, r, dw);
        s += vb * w;
        for i in 0..D {
            gs[i] += vb * g[i];
            // x_b - x_a = -dx
            moment_b[i] -= vb * w * dx[i];
            for j in 0..D {
                moment_a[i][j] -= vb * g[i] * dx[j];
            }
        }
    }
    let mut m = [[0.0; D]; D];
    for i in 0..D {
        for j in 0..D {
            m[i][j] = moment_a[i][j] / s - gs[i] * moment_b[j] / (s * s);
        }
    }
    let (inverse_moment, singular) = match invert(&m, SINGULAR_TOLERANCE) {
        Some(inv) => (inv, false),
        None => (identity(), true),
    };
    ParticleCorrection {
        shepard: s,
        grad_shepard: gs,
        inverse_moment,
        singular,
    }
}
