//! Particle shifting (beyond the paper): a small move of each fluid particle down the
//! gradient of the particle concentration, which keeps the distribution regular in shear
//! and separated flow without the momentum exchange of a pair force.
//!
//! delta x_a = -A h_a U dt sum_b V_b grad W_ab (Skillen et al. 2013; the delta+ SPH of Sun
//! et al. 2017 is the same with A = 4), with U the largest fluid speed of the step (or, with
//! `speed` = own, the particle's own speed |u_a|, Skillen et al.'s choice), capped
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
//!
//! With `taylor_correction` the moved particle's velocity, density and internal energy are
//! carried to its new position by a first-order Taylor step, f += delta x . grad f (Lind et
//! al. 2012), with grad f = B^-1 sum_b V_b (f_b - f_a) grad W_ab and
//! B = sum_b V_b grad W_ab (x_b - x_a)^T, which is exact for linear fields on any
//! neighbourhood. Why: without it the particle keeps its values, and where the shifts have
//! a mean direction (a steady flow whose particles bunch in one place and thin in another)
//! they act as an extra advection of every field by the shift velocity delta x / dt, whose
//! size A U ||h grad C|| does not fall with the spacing. The price is exact conservation:
//! sum m_a delta u_a is not zero, only second order in the shift.

use rayon::prelude::*;
use throughflow_neighbors::{NeighborList, SearchBox};

use crate::kernel::{gradient_from_derivative, Kernel};
use crate::particles::{ParticleKind, Particles};
use crate::physics::particle_factors::{inverse_pair_h, ParticleFactors};
use crate::physics::repulsion::local_spacing;
use crate::settings::{ParticleShifting, ShiftSpeed};
use crate::vector::{invert, mat_vec, norm, Vector};

/// One particle's shift: the move, and (with the Taylor correction) the change of its
/// velocity, density and internal energy that goes with it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Shift<const D: usize> {
    pub dx: Vector<D>,
    pub dv: Vector<D>,
    pub drho: f64,
    pub de: f64,
}

impl<const D: usize> Shift<D> {
    const NONE: Self = Self {
        dx: [0.0; D],
        dv: [0.0; D],
        drho: 0.0,
        de: 0.0,
    };
}

/// A pivot below this fraction of B's largest entry leaves the values uncorrected (a
/// particle whose neighbours lie on a line).
const SINGULAR_TOLERANCE: f64 = 1e-6;

/// The first-order gradients of velocity, density and energy at one particle, summed
/// with the shift's own pair loop.
struct FieldGradients<const D: usize> {
    /// B = sum_b V_b grad W_ab (x_b - x_a)^T.
    moment: [[f64; D]; D],
    /// sum_b V_b (v_b - v_a)_k grad W_ab, one row per velocity component k.
    velocity: [Vector<D>; D],
    density: Vector<D>,
    energy: Vector<D>,
}

impl<const D: usize> FieldGradients<D> {
    fn new() -> Self {
        Self {
            moment: [[0.0; D]; D],
            velocity: [[0.0; D]; D],
            density: [0.0; D],
            energy: [0.0; D],
        }
    }

    /// Add neighbour b (`dx` = x_a - x_b, `grad` = grad W_ab, `volume` = V_b).
    fn add(
        &mut self,
        p: &Particles<D>,
        a: usize,
        b: usize,
        dx: &Vector<D>,
        grad: &Vector<D>,
        volume: f64,
    ) {
        let drho = p.rho[b] - p.rho[a];
        let de = p.e[b] - p.e[a];
        for i in 0..D {
            let g = volume * grad[i];
            for j in 0..D {
                self.moment[i][j] -= g * dx[j];
            }
            for k in 0..D {
                self.velocity[k][i] += g * (p.v[b][k] - p.v[a][k]);
            }
            self.density[i] += g * drho;
            self.energy[i] += g * de;
        }
    }

    /// The Taylor step of each field for the move `dx`; `None` for a singular B.
    fn step(&self, dx: &Vector<D>) -> Option<(Vector<D>, f64, f64)> {
        let inverse = invert(&self.moment, SINGULAR_TOLERANCE)?;
        // grad f = B^-1 g, and the step is dx . grad f
        let along = |g: &Vector<D>| {
            let gradient = mat_vec(&inverse, g);
            (0..D).map(|j| gradient[j] * dx[j]).sum::<f64>()
        };
        let dv = std::array::from_fn(|k| along(&self.velocity[k]));
        Some((dv, along(&self.density), along(&self.energy)))
    }
}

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
        kernel: Kernel,
        dt: f64,
    ) -> Vec<Shift<D>> {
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
                    return Shift::NONE;
                }
                let touches_wall = || {
                    neighbors
                        .neighbors(a)
                        .iter()
                        .any(|&b| particles.kind[b as usize] == ParticleKind::Wall)
                };
                if !self.near_walls && touches_wall() {
                    return Shift::NONE;
                }
                let mut grad_c = [0.0; D];
                let mut fields = self.taylor_correction.then(FieldGradients::new);
                for &b in neighbors.neighbors(a) {
                    let b = b as usize;
                    let dx = sbox.displacement(&particles.x[a], &particles.x[b]);
                    let r = norm(&dx);
                    let inverse_h = inverse_pair_h(&factors[a], &factors[b]);
                    let (_, dw) = kernel.value_and_derivative::<D>(r, inverse_h);
                    let grad = gradient_from_derivative(&dx, r, dw);
                    for k in 0..D {
                        grad_c[k] += volume[b] * grad[k];
                    }
                    if let Some(fields) = fields.as_mut() {
                        fields.add(particles, a, b, &dx, &grad, volume[b]);
                    }
                }
                let u = match self.speed {
                    ShiftSpeed::Largest => speed,
                    ShiftSpeed::Own => norm(&particles.v[a]),
                };
                let scale = self.coefficient * particles.h[a] * u * dt;
                let mut shift = grad_c.map(|g| -scale * g);
                let cap = self.max_fraction * local_spacing::<D>(volume[a]);
                let length = norm(&shift);
                if length > cap {
                    shift = shift.map(|s| s * cap / length);
                }
                let (dv, drho, de) = fields
                    .and_then(|f| f.step(&shift))
                    .unwrap_or(([0.0; D], 0.0, 0.0));
                Shift {
                    dx: shift,
                    dv,
                    drho,
                    de,
                }
            })
            .collect()
    }
}

/// Move the particles by their shifts (and change their values by the Taylor steps).
pub fn apply_shifts<const D: usize>(particles: &mut Particles<D>, shifts: &[Shift<D>]) {
    let p = particles;
    (
        p.x.par_iter_mut(),
        p.v.par_iter_mut(),
        p.rho.par_iter_mut(),
        p.e.par_iter_mut(),
    )
        .into_par_iter()
        .zip(shifts.par_iter())
        .for_each(|((x, v, rho, e), s)| {
            for k in 0..D {
                x[k] += s.dx[k];
                v[k] += s.dv[k];
            }
            *rho += s.drho;
            *e += s.de;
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

    /// A = 2 next to walls too, with the given cap, correction and speed.
    fn shifting(max_fraction: f64, taylor_correction: bool, speed: ShiftSpeed) -> ParticleShifting {
        ParticleShifting {
            coefficient: 2.0,
            max_fraction,
            near_walls: true,
            taylor_correction,
            speed,
        }
    }

    fn neighbor_list(p: &Particles<2>, sbox: &SearchBox<2>) -> NeighborList {
        let radii: Vec<f64> = p.h.iter().map(|&h| crate::kernel::support(h)).collect();
        let mut list = NeighborList::default();
        NeighborSearch::new()
            .update(sbox, &p.x, &radii, &mut list)
            .unwrap();
        list
    }

    fn shifts_of(p: &Particles<2>, sbox: &SearchBox<2>) -> Vec<Shift<2>> {
        let list = neighbor_list(p, sbox);
        let shifter = shifting(0.2, false, ShiftSpeed::Largest);
        let mut factors = ParticleFactors::default();
        factors.update(p);
        shifter.shifts(p, &factors, &list, sbox, Kernel::CubicSpline, 0.001)
    }

    #[test]
    fn a_regular_lattice_does_not_move() {
        let (p, sbox) = lattice(20, 0.0);
        let worst = shifts_of(&p, &sbox)
            .iter()
            .map(|s| norm(&s.dx))
            .fold(0.0, f64::max);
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
                    p.volume(a) * Kernel::CubicSpline.value::<2>(0.0, p.h[a])
                        + list
                            .neighbors(a)
                            .iter()
                            .map(|&b| {
                                let b = b as usize;
                                let r = norm(&sbox.displacement(&p.x[a], &p.x[b]));
                                p.volume(b) * Kernel::CubicSpline.value::<2>(r, p.h[a])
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
    fn with_its_own_speed_a_particle_shifts_in_proportion_to_it() {
        // All at speed 1 but a quarter at 0.25 and one at rest: with the largest speed every
        // particle moves as if at 1; with its own speed, by its speed (nothing at rest).
        let (mut p, sbox) = lattice(20, 0.25);
        for a in 0..p.len() {
            if a % 4 == 0 {
                p.v[a] = [0.25, 0.0];
            }
        }
        p.v[5] = [0.0, 0.0];
        let list = neighbor_list(&p, &sbox);
        let mut factors = ParticleFactors::default();
        factors.update(&p);
        let with = |speed| {
            let shifter = shifting(0.2, false, speed);
            shifter.shifts(&p, &factors, &list, &sbox, Kernel::CubicSpline, 0.001)
        };
        let (largest, own) = (with(ShiftSpeed::Largest), with(ShiftSpeed::Own));
        for a in 0..p.len() {
            let u = norm(&p.v[a]);
            for k in 0..2 {
                assert!(
                    (own[a].dx[k] - u * largest[a].dx[k]).abs() < 1e-15,
                    "particle {a}"
                );
            }
        }
        assert_eq!(own[5].dx, [0.0, 0.0]);
        assert!(norm(&largest[5].dx) > 0.0);
    }

    #[test]
    fn shifts_never_exceed_the_cap() {
        let (p, sbox) = lattice(20, 0.45);
        let list = neighbor_list(&p, &sbox);
        let shifter = shifting(0.05, false, ShiftSpeed::Largest);
        // a huge step: every shift is capped
        let mut factors = ParticleFactors::default();
        factors.update(&p);
        let worst = shifter
            .shifts(&p, &factors, &list, &sbox, Kernel::CubicSpline, 10.0)
            .iter()
            .map(|s| norm(&s.dx))
            .fold(0.0, f64::max);
        assert!(worst <= 0.05 * 0.05 * (1.0 + 1e-12), "shift {worst}");
    }

    #[test]
    fn the_taylor_correction_carries_linear_fields_exactly() {
        // v, rho and e linear in x: after the shift each particle holds the field's value
        // at its new position, on a disordered lattice (interior particles, full support)
        let (mut p, _) = lattice(20, 0.25);
        let sbox = SearchBox::new([-1.0, -1.0], [2.0, 2.0], [false, false]).unwrap();
        let field = |x: &Vector<2>| {
            (
                [
                    0.3 + 0.7 * x[0] - 0.2 * x[1],
                    -0.1 + 0.4 * x[0] + 0.9 * x[1],
                ],
                1.0 + 0.05 * x[0] - 0.03 * x[1],
                2.0 - 0.4 * x[0] + 0.6 * x[1],
            )
        };
        for a in 0..p.len() {
            let (v, rho, e) = field(&p.x[a]);
            (p.v[a], p.rho[a], p.e[a]) = (v, rho, e);
        }
        let list = neighbor_list(&p, &sbox);
        let shifter = shifting(0.2, true, ShiftSpeed::Largest);
        let mut factors = ParticleFactors::default();
        factors.update(&p);
        let shifts = shifter.shifts(&p, &factors, &list, &sbox, Kernel::CubicSpline, 0.01);
        apply_shifts(&mut p, &shifts);
        let mut worst: f64 = 0.0;
        let mut moved: f64 = 0.0;
        for a in 0..p.len() {
            let inside = p.x[a].iter().all(|&x| (0.2..0.8).contains(&x));
            if !inside {
                continue;
            }
            moved = moved.max(norm(&shifts[a].dx));
            let (v, rho, e) = field(&p.x[a]);
            let error = (p.v[a][0] - v[0]).abs()
                + (p.v[a][1] - v[1]).abs()
                + (p.rho[a] - rho).abs()
                + (p.e[a] - e).abs();
            worst = worst.max(error);
        }
        assert!(moved > 1e-4, "the particles hardly moved ({moved:e})");
        assert!(worst < 1e-12, "Taylor step off by {worst:e}");
    }

    #[test]
    fn without_the_taylor_correction_values_stay() {
        let (p, sbox) = lattice(20, 0.25);
        let shifts = shifts_of(&p, &sbox);
        assert!(shifts.iter().any(|s| norm(&s.dx) > 0.0));
        assert!(shifts
            .iter()
            .all(|s| s.dv == [0.0; 2] && s.drho == 0.0 && s.de == 0.0));
    }
}
