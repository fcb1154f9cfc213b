//! Particle shifting (beyond the paper): a small move of each fluid particle down the
//! gradient of the particle concentration, which keeps the distribution regular in shear
//! and separated flow without the momentum exchange of a pair force.
//!
//! delta x_a = -A h_a U dt sum_b V_b grad W_ab (Skillen et al. 2013; the delta+ SPH of Sun
//! et al. 2017 is the same with A = 4), with U the largest fluid speed of the step, capped
//! at `max_fraction` of the particle's spacing V_a^(1/D). The sum is the SPH estimate of
//! grad C, C = sum_b V_b W_ab, over every neighbour (walls and zone particles included, so
//! a full support gives no drift toward a boundary); on a regular lattice it vanishes.
//!
//! Why not the repulsive pair force of eqs. 8-9: its strength scales with the absolute
//! pressure, p / (rho U^2) = 1 / (gamma M^2) = 71 at Mach 0.1, and in a sheared particle
//! distribution it exchanges momentum between neighbours: on the Taylor-Green vortex at
//! Re = 100 with the cylinder's physics the paper's zeta = 0.05 decays the vortex 2.1x
//! faster than the exact rate (n = 50; 1.4x at n = 100; `validation/taylor_green`).
//! Shifting moves positions only: mass, momentum and energy are unchanged (the particle
//! keeps its velocity and internal energy), and the error it makes is that of carrying a
//! particle's values over a distance ~U dt ||grad C|| h, far below a spacing.
//!
//! Only fluid particles move; walls are fixed and zone particles follow their zone. With
//! `near_walls` false, fluid particles within a support of a wall particle (any wall
//! neighbour) do not move either: the wall's layered particles and its contact force set
//! the near-wall layer, and the shift would work against them.

use rayon::prelude::*;
use throughflow_neighbors::{NeighborList, SearchBox};

use crate::kernel::CubicSpline;
use crate::particles::{ParticleKind, Particles};
use crate::physics::particle_factors::{inverse_pair_h, ParticleFactors};
use crate::physics::repulsion::local_spacing;
use crate::settings::ParticleShifting;
use crate::vector::{norm, Vector};

impl ParticleShifting {
    /// The shift of every particle (zero but for fluid particles) for a step of `dt`.
    /// `factors` are the last evaluation's: only their smoothing lengths are read (h does
    /// not change between an evaluation and the shift), the volumes come from `particles`.
    pub fn shifts<const D: usize>(
        &self,
        particles: &Particles<D>,
        factors: &ParticleFactors<D>,
        neighbors: &NeighborList,
        sbox: &SearchBox<D>,
        dt: f64,
    ) -> Vec<Vector<D>> {
        // the largest fluid speed (a max: the same for any thread count)
        let speed = (0..particles.len())
            .into_par_iter()
            .filter(|&i| particles.kind[i] == ParticleKind::Fluid)
            .map(|i| norm(&particles.v[i]))
            .reduce(|| 0.0, f64::max);
        // Per particle, not per pair: V_b = m_b / rho_b at the corrected state, and 1/h
        // from the factors (benchmarks/README.md, change 10).
        let volume: Vec<f64> = (0..particles.len())
            .into_par_iter()
            .map(|b| particles.volume(b))
            .collect();
        (0..particles.len())
            .into_par_iter()
            .map(|a| {
                if particles.kind[a] != ParticleKind::Fluid || speed == 0.0 {
                    return [0.0; D];
                }
                let touches_wall = || {
                    neighbors
                        .neighbors(a)
                        .iter()
                        .any(|&b| particles.kind[b as usize] == ParticleKind::Wall)
                };
                if !self.near_walls && touches_wall() {
                    return [0.0; D];
                }
                let mut grad_c = [0.0; D];
                for &b in neighbors.neighbors(a) {
                    let b = b as usize;
                    let dx = sbox.displacement(&particles.x[a], &particles.x[b]);
                    let r = norm(&dx);
                    let inverse_h = inverse_pair_h(&factors[a], &factors[b]);
                    let (_, dw) = CubicSpline::<D>::value_and_derivative(r, inverse_h);
                    let grad = CubicSpline::<D>::gradient_from_derivative(&dx, r, dw);
                    for k in 0..D {
                        grad_c[k] += volume[b] * grad[k];
                    }
                }
                let scale = self.coefficient * particles.h[a] * speed * dt;
                let mut shift = grad_c.map(|g| -scale * g);
                let cap = self.max_fraction * local_spacing::<D>(volume[a]);
                let length = norm(&shift);
                if length > cap {
                    shift = shift.map(|s| s * cap / length);
                }
                shift
            })
            .collect()
    }
}

/// Move the particles by their shifts.
pub fn apply_shifts<const D: usize>(particles: &mut Particles<D>, shifts: &[Vector<D>]) {
    particles
        .x
        .par_iter_mut()
        .zip(shifts.par_iter())
        .for_each(|(x, s)| {
            for k in 0..D {
                x[k] += s[k];
            }
        });
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::particles::ParticleInit;
    use throughflow_neighbors::NeighborSearch;

    fn lattice(n: usize, jitter: f64) -> (Particles<2>, SearchBox<2>) {
        let dx = 1.0 / n as f64;
        let mut p = Particles::new();
        for j in 0..n {
            for i in 0..n {
                // a deterministic, irregular displacement
                let phase = (i * 7 + j * 13) as f64;
                p.push(ParticleInit {
                    x: [
                        (i as f64 + 0.5 + jitter * phase.sin()) * dx,
                        (j as f64 + 0.5 + jitter * (1.3 * phase).cos()) * dx,
                    ],
                    v: [1.0, 0.0],
                    rho: 1.0,
                    e: 1.0,
                    m: dx * dx,
                    h: 2.0 * dx,
                    kind: ParticleKind::Fluid,
                });
            }
        }
        let sbox = SearchBox::new([0.0, 0.0], [1.0, 1.0], [true, true]).unwrap();
        (p, sbox)
    }

    fn neighbor_list(p: &Particles<2>, sbox: &SearchBox<2>) -> NeighborList {
        let radii: Vec<f64> = p.h.iter().map(|&h| CubicSpline::<2>::support(h)).collect();
        let mut list = NeighborList::default();
        NeighborSearch::new()
            .update(sbox, &p.x, &radii, &mut list)
            .unwrap();
        list
    }

    fn shifts_of(p: &Particles<2>, sbox: &SearchBox<2>) -> Vec<Vector<2>> {
        let list = neighbor_list(p, sbox);
        let shifting = ParticleShifting {
            coefficient: 2.0,
            max_fraction: 0.2,
            near_walls: true,
        };
        let mut factors = ParticleFactors::default();
        factors.update(p);
        shifting.shifts(p, &factors, &list, sbox, 0.001)
    }

    #[test]
    fn a_regular_lattice_does_not_move() {
        let (p, sbox) = lattice(20, 0.0);
        let worst = shifts_of(&p, &sbox).iter().map(norm).fold(0.0, f64::max);
        assert!(worst < 1e-14, "shift {worst:e} on a lattice");
    }

    #[test]
    fn shifts_make_a_disordered_lattice_more_regular() {
        // the concentration C = sum V_b W_ab spreads less after a few shifts
        let (mut p, sbox) = lattice(20, 0.25);
        let spread = |p: &Particles<2>| {
            let list = neighbor_list(p, &sbox);
            let c: Vec<f64> = (0..p.len())
                .map(|a| {
                    p.volume(a) * CubicSpline::<2>::value(0.0, p.h[a])
                        + list
                            .neighbors(a)
                            .iter()
                            .map(|&b| {
                                let b = b as usize;
                                let r = norm(&sbox.displacement(&p.x[a], &p.x[b]));
                                p.volume(b) * CubicSpline::<2>::value(r, p.h[a])
                            })
                            .sum::<f64>()
                })
                .collect();
            let mean = c.iter().sum::<f64>() / c.len() as f64;
            (c.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / c.len() as f64).sqrt()
        };
        let before = spread(&p);
        for _ in 0..20 {
            let shifts = shifts_of(&p, &sbox);
            apply_shifts(&mut p, &shifts);
            for x in p.x.iter_mut() {
                sbox.wrap(x);
            }
        }
        let after = spread(&p);
        assert!(after < 0.7 * before, "C spread {before:.3e} -> {after:.3e}");
    }

    #[test]
    fn shifts_never_exceed_the_cap() {
        let (p, sbox) = lattice(20, 0.45);
        let list = neighbor_list(&p, &sbox);
        let shifting = ParticleShifting {
            coefficient: 2.0,
            max_fraction: 0.05,
            near_walls: true,
        };
        // a huge step: every shift is capped
        let mut factors = ParticleFactors::default();
        factors.update(&p);
        let worst = shifting
            .shifts(&p, &factors, &list, &sbox, 10.0)
            .iter()
            .map(norm)
            .fold(0.0, f64::max);
        assert!(worst <= 0.05 * 0.05 * (1.0 + 1e-12), "shift {worst}");
    }
}
