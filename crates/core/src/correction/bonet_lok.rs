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

use crate::kernel::Kernel;
use crate::particles::Particles;
use crate::physics::pair_geometry::PairGeometry;
use crate::physics::particle_factors::ParticleFactors;
use crate::vector::{identity, invert, mat_vec, Matrix, Vector};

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

/// The correction of one particle: what its corrected gradients read.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Correction<const D: usize> {
    pub inverse_shepard: f64,
    pub grad_shepard: Vector<D>,
    pub inverse_moment: Matrix<D>,
}

impl<const D: usize> Correction<D> {
    /// No correction: S = 1, grad S = 0, L = I (the plain gradient).
    pub fn none() -> Self {
        Self {
            inverse_shepard: 1.0,
            grad_shepard: [0.0; D],
            inverse_moment: identity(),
        }
    }

    /// The corrected gradient grad^ W~_ab from the raw kernel value `w` and gradient
    /// `grad_w` of the pair (for b = a pass w = W(0) and grad_w = 0).
    #[inline(always)]
    pub fn gradient(&self, w: f64, grad_w: &Vector<D>) -> Vector<D> {
        let shepard_w = w * self.inverse_shepard;
        let mut g = [0.0; D];
        for k in 0..D {
            g[k] = (grad_w[k] - shepard_w * self.grad_shepard[k]) * self.inverse_shepard;
        }
        mat_vec(&self.inverse_moment, &g)
    }
}

/// One particle's correction sums, accumulated pair by pair: S, grad S and the raw moments
/// A = sum V_b grad W_ab (x_b - x_a)^T and B = sum V_b W_ab (x_b - x_a).
pub struct MomentSums<const D: usize> {
    shepard: f64,
    grad_shepard: Vector<D>,
    moment_a: Matrix<D>,
    moment_b: Vector<D>,
}

/// A finished correction, with S itself and whether M_a was singular.
pub struct ParticleCorrection<const D: usize> {
    pub shepard: f64,
    pub correction: Correction<D>,
    pub singular: bool,
}

impl<const D: usize> MomentSums<D> {
    /// Start from the self term: V_a W(0, h_a).
    pub fn new(self_term: f64) -> Self {
        Self {
            shepard: self_term,
            grad_shepard: [0.0; D],
            moment_a: [[0.0; D]; D],
            moment_b: [0.0; D],
        }
    }

    /// Add neighbour b of volume `volume_b` (`pair` is seen from a).
    #[inline(always)]
    pub fn add(&mut self, volume_b: f64, pair: &PairGeometry<D>) {
        self.add_parts(volume_b, pair.w, &pair.grad_w, &pair.dx);
    }

    /// `add` from the pair's W, grad W and x_a - x_b.
    #[inline(always)]
    pub fn add_parts(&mut self, volume_b: f64, w: f64, g: &Vector<D>, dx: &Vector<D>) {
        self.shepard += volume_b * w;
        for i in 0..D {
            self.grad_shepard[i] += volume_b * g[i];
            // x_b - x_a = -dx
            self.moment_b[i] -= volume_b * w * dx[i];
            for j in 0..D {
                self.moment_a[i][j] -= volume_b * g[i] * dx[j];
            }
        }
    }

    /// M_a = A / S - grad S B^T / S^2 and its inverse (identity when singular).
    pub fn finish(self) -> ParticleCorrection<D> {
        let s = self.shepard;
        let mut m = [[0.0; D]; D];
        for i in 0..D {
            for j in 0..D {
                m[i][j] =
                    self.moment_a[i][j] / s - self.grad_shepard[i] * self.moment_b[j] / (s * s);
            }
        }
        let (inverse_moment, singular) = match invert(&m, SINGULAR_TOLERANCE) {
            Some(inv) => (inv, false),
            None => (identity(), true),
        };
        ParticleCorrection {
            shepard: s,
            correction: Correction {
                inverse_shepard: 1.0 / s,
                grad_shepard: self.grad_shepard,
                inverse_moment,
            },
            singular,
        }
    }
}

impl<const D: usize> BonetLok<D> {
    /// Compute S, grad S and L for every particle for which `needed(i)` holds (others get
    /// S = 1, grad S = 0, L = I).
    pub fn compute<F>(
        &mut self,
        particles: &Particles<D>,
        factors: &ParticleFactors<D>,
        neighbors: &NeighborList,
        sbox: &SearchBox<D>,
        kernel: Kernel,
        needed: F,
    ) where
        F: Fn(usize) -> bool + Sync,
    {
        let n = particles.len();
        let results: Vec<ParticleCorrection<D>> = (0..n)
            .into_par_iter()
            .map(|a| {
                if needed(a) {
                    let mut sums = MomentSums::new(self_term::<D>(kernel, factors, a));
                    for &b in neighbors.neighbors(a) {
                        let b = b as usize;
                        let pair = PairGeometry::of(kernel, factors, sbox, a, b);
                        sums.add(factors[b].volume, &pair);
                    }
                    sums.finish()
                } else {
                    ParticleCorrection::none()
                }
            })
            .collect();
        self.fill(results);
    }

    /// Size the arrays for n particles and hand them out to be written in place: (S, 1/S,
    /// grad S, L), so a pass that computes the corrections needs no list of them beside.
    #[allow(clippy::type_complexity)]
    pub fn columns_mut(
        &mut self,
        n: usize,
    ) -> (&mut [f64], &mut [f64], &mut [Vector<D>], &mut [Matrix<D>]) {
        self.shepard.resize(n, 1.0);
        self.inverse_shepard.resize(n, 1.0);
        self.grad_shepard.resize(n, [0.0; D]);
        self.inverse_moment.resize(n, identity());
        (
            &mut self.shepard,
            &mut self.inverse_shepard,
            &mut self.grad_shepard,
            &mut self.inverse_moment,
        )
    }

    /// Take the corrections of every particle (in order).
    pub fn fill(&mut self, results: Vec<ParticleCorrection<D>>) {
        self.shepard.clear();
        self.inverse_shepard.clear();
        self.grad_shepard.clear();
        self.inverse_moment.clear();
        self.singular_count = 0;
        for r in results {
            self.shepard.push(r.shepard);
            self.inverse_shepard.push(r.correction.inverse_shepard);
            self.grad_shepard.push(r.correction.grad_shepard);
            self.inverse_moment.push(r.correction.inverse_moment);
            self.singular_count += usize::from(r.singular);
        }
    }

    /// Particle a's correction.
    #[inline]
    pub fn at(&self, a: usize) -> Correction<D> {
        Correction {
            inverse_shepard: self.inverse_shepard[a],
            grad_shepard: self.grad_shepard[a],
            inverse_moment: self.inverse_moment[a],
        }
    }

    /// The corrected gradient grad^ W~_ab for particle `a` (see `Correction::gradient`).
    #[inline]
    pub fn corrected_gradient(&self, a: usize, w: f64, grad_w: &Vector<D>) -> Vector<D> {
        self.at(a).gradient(w, grad_w)
    }
}

impl<const D: usize> ParticleCorrection<D> {
    /// What a particle without rates gets: S = 1, no correction.
    pub fn none() -> Self {
        Self {
            shepard: 1.0,
            correction: Correction::none(),
            singular: false,
        }
    }
}

/// The self term of S_a: V_a W(0, h_a).
#[inline]
pub fn self_term<const D: usize>(kernel: Kernel, factors: &ParticleFactors<D>, a: usize) -> f64 {
    factors[a].volume * kernel.value_from_inverse::<D>(0.0, factors[a].inverse_h)
}
