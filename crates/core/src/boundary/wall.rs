//! Solid walls made of fixed particles.
//!
//! - **Density: from the kernel sum**, rho_w = rho_w0 S_w / S_w0 with S_w = sum_b m_b W_wb
//!   over the wall particle itself and all its neighbours and S_w0 its value in the initial
//!   layout (where the wall has rho_w0). A fluid particle approaching the wall raises S_w,
//!   and the wall's pressure then pushes it back; a compressed fluid (its particles closer)
//!   raises it the same way. It is a function of the positions, so nothing accumulates.
//!   With the Bonet-Lok gradient this restoring pressure difference is what keeps the fluid
//!   out: the corrected pressure sum responds only to pressure differences (a uniform
//!   pressure exerts no force), so a wall that merely copied the fluid's pressure (Adami,
//!   Hu & Adams 2012) let particles drift into the body at the rear of the cylinder, and a
//!   wall density integrated by its own continuity sum (Crespo et al. 2007) drifted by up to
//!   40% over 40 D/U on the curved surface and let them in too.
//!   *The wall's own share.* About half of a surface wall particle's S_w comes from the
//!   fixed wall particles, so when the fluid beside it is compressed uniformly (its density
//!   up by eps, its spacing down to match) S_w rises by only the fluid's share: on a flat
//!   wall at h = 2 dx the wall row's density follows 34% of the fluid's (tests/walls.rs).
//!   With the fluid's internal energy (an isentropic compression raises it too) the wall's
//!   pressure falls behind the fluid's by about half the fluid's gauge pressure (0.55 q at
//!   the front stagnation point of a cylinder at M = 0.1, cp 1.18): the fluid is drawn in
//!   until its particles sit close enough to make up the rest. `WallDensity::
//!   FluidReferenced` counts the wall's own part at the fluid's Shepard density instead,
//!   rho_w = (rho_f A_w + rho_w0 B_w) / S_w0 (A_w: the wall part of S_w, B_w: the fluid
//!   part), which is the fluid's density under a uniform compression and responds to an
//!   approaching particle as the plain sum does.
//!   *The fluid's density alone.* Both sums carry the fluid particles' positions, and at
//!   M = 0.1 a 1% scatter of a kernel sum is a pressure scatter of 1.4 dynamic pressures:
//!   on the Re = 40 cylinder at 0.05 D the outer wall ring read cp 0.5-0.8 at the front
//!   and 1.7-2.9 five degrees beside it, against the fluid's 1.1. `WallDensity::
//!   FluidShepard` gives the wall the Shepard density of the fluid around it, rho_w =
//!   rho_f: with the Shepard energy, the fluid's pressure continued into the wall (Adami,
//!   Hu & Adams 2012 for a wall at rest). It has no restoring pressure of its own (above),
//!   so it needs the wall contact force to keep the fluid out (tests/walls.rs).
//!   *The fluid's density continued linearly.* The Shepard density is a zeroth-order
//!   average over the fluid within 2h of the wall particle, all of it on one side. Where
//!   the fluid's pressure varies across the wall (at a cylinder's shoulder it rises away
//!   from the surface, which turns the flow), that average is the fluid's density a
//!   kernel's reach out, not the density continued to the wall particle. At the shoulder
//!   the wall's pressure is then above that of the fluid next to it, which pushes the first
//!   layer off the surface: on the Re = 40 cylinder the fluid stands off the shoulder and
//!   the rear, and the continued density closes part of that gap
//!   (validation/cylinder_re40/README.md). `WallDensity::
//!   FluidLinear` takes the first-order RKPM fit over the fluid around the wall particle,
//!   evaluated at it, which reproduces a linear density field exactly from the one-sided
//!   support (the extrapolation the zones use, boundary/extrapolate.rs). Where that fit
//!   amplifies the fluid's noise by more than `MAX_AMPLIFICATION` (a wall particle deep
//!   in the body, a sliver of fluid in its support), or gives no positive finite density,
//!   the Shepard density stands in.
//!   *The proximity weight.* Neither form above answers a gap: the fluid can stand off
//!   the wall with nothing drawing it back, and on the Re = 40 cylinder it stands off the
//!   rear half and separates late. `PhysicsSettings::wall_proximity` (kappa) adds kappa
//!   times the fluid-referenced sum's departure from the Shepard density,
//!   (rho_w0 B_w - rho_f B_w0) / S_w0, to either: zero while the fluid around the wall
//!   particle sits as in the initial layout, positive where it has closed in, negative
//!   where a gap has opened. kappa = 1 with the Shepard density is `FluidReferenced`; a
//!   small kappa keeps most of the Shepard wall's freedom from the kernel sum's noise and
//!   closes the gap (validation/cylinder_re40/README.md, "The proximity weight").
//! - **Internal energy**: the Shepard average of the fluid's, e_w = sum_f e_f W_wf /
//!   sum_f W_wf (an adiabatic wall: no heat flux), so p_w = (gamma - 1) rho_w e_w.
//! - **Velocity**: the wall particles keep the body's (zero) in the store, which continuity
//!   and the pressure work see. The viscous terms see instead v_w = 2 v_body - v_f(x_m),
//!   the fluid velocity at the wall particle's mirror point x_m (its reflection in the
//!   surface, given by the set-up) interpolated by first-order RKPM over the fluid
//!   particles: the velocity field is reflected about the surface, so the no-slip condition
//!   holds there and the shear the pairs see is the fluid's. Without a mirror point the
//!   Shepard average of the fluid velocity around the wall particle stands in for v_f(x_m)
//!   (Adami et al. 2012). That average reaches about 1.3 dx into the fluid for the first
//!   wall layer, whose mirror point is 0.5 dx in; on the Re = 40 cylinder at dx = 0.11 D
//!   the mirror points nevertheless gave a slightly larger viscous drag (Cd_v 0.89 against
//!   0.82 over t U/D = 20-30; reference 0.63), so the cylinder cases keep the average.
//!   *The normal part* (`WallNormalVelocity`). Reversing the whole velocity continues it
//!   oddly through the surface, which is exact for a velocity linear in the distance from
//!   the wall: the tangential part of a no-slip flow. The normal part starts quadratically
//!   (continuity: d(v.n)/dn = -div_t v_t = 0 on a no-slip wall), so its odd continuation
//!   has a kink, and the viscous terms see half its second derivative in the first fluid
//!   row (0.50 of mu lap v on a flat wall at h = 2 dx, tests/walls.rs). That second
//!   derivative is what raises the pressure at a stagnation point above the dynamic
//!   pressure. `WallNormalVelocity::Kept` reverses the tangential part only,
//!   v_w = 2 (v_f . n) n - v_f with n along the mirror offset: the even continuation,
//!   which gives the interior's second derivative in every row.
//!
//! A wall particle with no fluid within its support keeps its last energy and velocity,
//! and its density stays at rho_w0 (its kernel sum does not change).

use rayon::prelude::*;
use throughflow_neighbors::{NeighborList, NeighborSearch, SearchBox};

use crate::boundary::extrapolate::{amplification, MAX_AMPLIFICATION};
use crate::correction::{rkpm_weights, RkpmSample};

use crate::kernel::{support, Kernel};
use crate::particles::{ParticleKind, Particles};
use crate::settings::{WallDensity, WallNormalVelocity};
use crate::vector::{dot, norm, Vector};

/// The velocity a wall particle shows the viscous terms and its internal energy.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WallState<const D: usize> {
    /// Mirrored fluid velocity (viscous terms only).
    pub v: Vector<D>,
    pub e: f64,
}

/// The extrapolated state of every wall particle (None for other particles and for walls
/// out of the fluid's reach). `mirror_offset(w)` gives x_m - x_w for wall particles that
/// have a mirror point.
pub fn wall_states<const D: usize, M>(
    particles: &Particles<D>,
    neighbors: &NeighborList,
    search: &NeighborSearch<D>,
    sbox: &SearchBox<D>,
    kernel: Kernel,
    mirror_offset: M,
    normal_velocity: WallNormalVelocity,
) -> Vec<Option<WallState<D>>>
where
    M: Fn(usize) -> Option<Vector<D>> + Sync,
{
    (0..particles.len())
        .into_par_iter()
        .map(|w| {
            if particles.kind[w] != ParticleKind::Wall {
                return None;
            }
            let (mut sw, mut se) = (0.0, 0.0);
            let mut sv = [0.0; D];
            for &f in neighbors.neighbors(w) {
                let f = f as usize;
                if particles.kind[f] == ParticleKind::Wall {
                    continue;
                }
                let dx = sbox.displacement(&particles.x[w], &particles.x[f]);
                let h = 0.5 * (particles.h[w] + particles.h[f]);
                let weight = kernel.value::<D>(norm(&dx), h);
                sw += weight;
                se += weight * particles.e[f];
                for k in 0..D {
                    sv[k] += weight * particles.v[f][k];
                }
            }
            if sw <= 0.0 {
                return None;
            }
            let e = se / sw;
            let offset = mirror_offset(w);
            let fluid_velocity = offset
                .and_then(|offset| velocity_at(particles, search, sbox, w, offset))
                .unwrap_or(sv.map(|s| s / sw));
            (e > 0.0).then(|| WallState {
                v: reflected(fluid_velocity, offset, normal_velocity),
                e,
            })
        })
        .collect()
}

/// The viscous velocity of a wall particle at rest from the fluid velocity v_f at (or
/// around) its mirror point: -v_f, or under `WallNormalVelocity::Kept` with the part along
/// the surface normal (the mirror offset's direction) kept, 2 (v_f . n) n - v_f. Without an
/// offset there is no normal, and the whole velocity is reversed.
fn reflected<const D: usize>(
    fluid_velocity: Vector<D>,
    mirror_offset: Option<Vector<D>>,
    normal_velocity: WallNormalVelocity,
) -> Vector<D> {
    let reversed = fluid_velocity.map(|v| -v);
    let Some(offset) = mirror_offset.filter(|_| normal_velocity == WallNormalVelocity::Kept) else {
        return reversed;
    };
    let length = norm(&offset);
    if length <= 0.0 {
        return reversed;
    }
    let normal = offset.map(|x| x / length);
    let along = dot(&fluid_velocity, &normal);
    std::array::from_fn(|k| 2.0 * along * normal[k] - fluid_velocity[k])
}

/// The fluid velocity at x_w + offset by first-order RKPM over the fluid particles within
/// the wall particle's support of that point; None where the fit is impossible.
fn velocity_at<const D: usize>(
    particles: &Particles<D>,
    search: &NeighborSearch<D>,
    sbox: &SearchBox<D>,
    w: usize,
    offset: Vector<D>,
) -> Option<Vector<D>> {
    let mut point = particles.x[w];
    for k in 0..D {
        point[k] += offset[k];
    }
    sbox.wrap(&mut point);
    let h = particles.h[w];
    let mut samples = Vec::new();
    let mut indices = Vec::new();
    search.for_each_within(&point, support(h), |b, _, _| {
        if particles.kind[b] == ParticleKind::Fluid {
            samples.push(RkpmSample {
                offset: sbox.displacement(&particles.x[b], &point),
                volume: particles.volume(b),
                h,
            });
            indices.push(b);
        }
    });
    let mut weights = Vec::new();
    rkpm_weights(&samples, &mut weights).ok()?;
    let mut v = [0.0; D];
    for (&b, &weight) in indices.iter().zip(&weights) {
        for k in 0..D {
            v[k] += weight * particles.v[b][k];
        }
    }
    v.iter().all(|x| x.is_finite()).then_some(v)
}

/// The parts of a wall particle's kernel sum S_w = sum_b m_b W_wb (the particle itself and
/// every neighbour): over wall particles (itself included), and over the others (fluid and
/// zone particles), with the others' volume sum for their Shepard density.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WallKernelSum {
    /// S_w, summed in neighbour order (the parts below add up to it to round-off).
    pub total: f64,
    /// A_w = sum over wall particles of m_b W_wb (fixed while the walls are).
    pub wall: f64,
    /// B_w = sum over the fluid of m_b W_wb.
    pub fluid_mass: f64,
    /// sum over the fluid of (m_b / rho_b) W_wb.
    pub fluid_volume: f64,
}

impl WallKernelSum {
    /// The Shepard density of the fluid in the support, B_w / sum V_b W_wb (None without
    /// fluid there).
    pub fn fluid_density(&self) -> Option<f64> {
        (self.fluid_volume > 0.0).then(|| self.fluid_mass / self.fluid_volume)
    }

    /// The wall particle's density (`WallDensity` says how), given its density rho_w0 in
    /// the initial layout and scale = rho_w0 / S_w0. (Under `FluidReferenced` it is rho_w0
    /// in that layout only where the fluid around the wall has rho_w0 there too.)
    ///
    /// `proximity` (kappa, `PhysicsSettings::wall_proximity`) adds to the Shepard density
    /// (and to `FluidLinear`'s, in simulation/walls.rs) kappa times the fluid-referenced
    /// sum's departure from the Shepard density,
    /// (rho_w0 B_w - rho_f B_w0) / S_w0: zero while the fluid around the wall particle sits
    /// as in the initial layout at its own density, positive where it has closed in,
    /// negative where a gap has opened.
    pub fn density(&self, form: WallDensity, rho_w0: f64, scale: f64, proximity: f64) -> f64 {
        match (form, self.fluid_density()) {
            (WallDensity::FluidReferenced, Some(rho_f)) => {
                self.fluid_referenced(rho_f, rho_w0, scale)
            }
            // FluidLinear's fallback where its fit is refused (linear_fluid_densities)
            (WallDensity::FluidShepard | WallDensity::FluidLinear, Some(rho_f)) => {
                rho_f + self.answer_at(rho_f, rho_w0, scale, proximity)
            }
            _ => scale * self.total,
        }
    }

    /// kappa (rho_w0 B_w - rho_f B_w0) / S_w0: what the fluid-referenced sum adds to the
    /// Shepard density for fluid closer in (or farther out) than in the initial layout, times
    /// `proximity` (kappa); 0 for kappa = 0 or without fluid in the support.
    pub fn proximity_answer(&self, rho_w0: f64, scale: f64, proximity: f64) -> f64 {
        self.fluid_density()
            .map_or(0.0, |rho_f| self.answer_at(rho_f, rho_w0, scale, proximity))
    }

    /// `proximity_answer` with the fluid's Shepard density rho_f already found.
    fn answer_at(&self, rho_f: f64, rho_w0: f64, scale: f64, proximity: f64) -> f64 {
        if proximity > 0.0 {
            proximity * (self.fluid_referenced(rho_f, rho_w0, scale) - rho_f)
        } else {
            0.0
        }
    }

    /// (rho_f A_w + rho_w0 B_w) / S_w0, with scale = rho_w0 / S_w0.
    fn fluid_referenced(&self, rho_f: f64, rho_w0: f64, scale: f64) -> f64 {
        scale * (rho_f / rho_w0 * self.wall + self.fluid_mass)
    }
}

/// The kernel sum of each wall particle, in parts; None for other particles.
pub fn wall_kernel_sums<const D: usize>(
    particles: &Particles<D>,
    neighbors: &NeighborList,
    sbox: &SearchBox<D>,
    kernel: Kernel,
) -> Vec<Option<WallKernelSum>> {
    (0..particles.len())
        .into_par_iter()
        .map(|w| {
            if particles.kind[w] != ParticleKind::Wall {
                return None;
            }
            let own = particles.m[w] * kernel.value::<D>(0.0, particles.h[w]);
            let mut sum = WallKernelSum {
                total: own,
                wall: own,
                ..Default::default()
            };
            for &b in neighbors.neighbors(w) {
                let b = b as usize;
                let dx = sbox.displacement(&particles.x[w], &particles.x[b]);
                let h = 0.5 * (particles.h[w] + particles.h[b]);
                let mw = particles.m[b] * kernel.value::<D>(norm(&dx), h);
                sum.total += mw;
                if particles.kind[b] == ParticleKind::Wall {
                    sum.wall += mw;
                } else {
                    sum.fluid_mass += mw;
                    sum.fluid_volume += mw / particles.rho[b];
                }
            }
            Some(sum)
        })
        .collect()
}

/// The fluid's density at each wall particle by the first-order RKPM fit over the fluid
/// (and zone) particles in its support; None for other particles, for walls without fluid
/// in reach, and where the fit is degenerate, amplifies beyond `MAX_AMPLIFICATION` or
/// gives no positive finite density (`WallDensity::FluidLinear` then takes the Shepard
/// density).
pub fn linear_fluid_densities<const D: usize>(
    particles: &Particles<D>,
    neighbors: &NeighborList,
    sbox: &SearchBox<D>,
) -> Vec<Option<f64>> {
    (0..particles.len())
        .into_par_iter()
        .map_init(
            || (Vec::new(), Vec::new(), Vec::new()),
            |(samples, densities, weights), w| {
                if particles.kind[w] != ParticleKind::Wall {
                    return None;
                }
                samples.clear();
                densities.clear();
                for &b in neighbors.neighbors(w) {
                    let b = b as usize;
                    if particles.kind[b] == ParticleKind::Wall {
                        continue;
                    }
                    samples.push(RkpmSample {
                        offset: sbox.displacement(&particles.x[b], &particles.x[w]),
                        volume: particles.volume(b),
                        h: particles.h[w],
                    });
                    densities.push(particles.rho[b]);
                }
                rkpm_weights(samples, weights).ok()?;
                if amplification(weights) > MAX_AMPLIFICATION {
                    return None;
                }
                let rho: f64 = weights
                    .iter()
                    .zip(densities.iter())
                    .map(|(a, r)| a * r)
                    .sum();
                (rho.is_finite() && rho > 0.0).then_some(rho)
            },
        )
        .collect()
}

#[cfg(test)]
mod tests {
    use super::{reflected, WallKernelSum};
    use crate::settings::{WallDensity, WallNormalVelocity};

    #[test]
    fn the_kept_normal_part_is_the_fluid_velocity_mirrored_in_the_surface() {
        // a wall particle 0.3 below a surface tilted 30 degrees: n = (-sin, cos)
        let (s, c) = (0.5_f64, 0.75_f64.sqrt());
        let offset = Some([-0.6 * s, 0.6 * c]);
        let v = [0.4, -0.9];
        let kept = reflected(v, offset, WallNormalVelocity::Kept);
        let along = |u: [f64; 2]| -s * u[0] + c * u[1];
        let across = |u: [f64; 2]| c * u[0] + s * u[1];
        assert!((along(kept) - along(v)).abs() < 1e-15);
        assert!((across(kept) + across(v)).abs() < 1e-15);
        assert_eq!(
            reflected(v, offset, WallNormalVelocity::Reversed),
            [-0.4, 0.9]
        );
        // without a mirror point there is no normal: reversed
        assert_eq!(reflected(v, None, WallNormalVelocity::Kept), [-0.4, 0.9]);
    }

    #[test]
    fn the_proximity_weight_runs_from_the_shepard_to_the_fluid_referenced_density() {
        // A wall particle whose fluid sits 1% closer than in the initial layout (B_w up 1%)
        // at a fluid density 0.5% above rho_w0.
        let (rho_w0, wall, fluid0) = (1.0, 0.55, 0.45);
        let scale = rho_w0 / (wall + fluid0);
        let rho_f = 1.005;
        let fluid_mass = 1.01 * fluid0;
        let sum = WallKernelSum {
            total: wall + fluid_mass,
            wall,
            fluid_mass,
            fluid_volume: fluid_mass / rho_f,
        };
        let shepard = sum.density(WallDensity::FluidShepard, rho_w0, scale, 0.0);
        let referenced = sum.density(WallDensity::FluidReferenced, rho_w0, scale, 0.0);
        let blend = |kappa| sum.density(WallDensity::FluidShepard, rho_w0, scale, kappa);
        assert!((shepard - rho_f).abs() < 1e-15);
        assert!((blend(1.0) - referenced).abs() < 1e-15);
        // rho_f + kappa (rho_w0 B_w - rho_f B_w0) / S_w0
        let answer = (rho_w0 * fluid_mass - rho_f * fluid0) / (wall + fluid0);
        for kappa in [0.1, 0.25, 0.5] {
            assert!(
                (blend(kappa) - (rho_f + kappa * answer)).abs() < 1e-15,
                "kappa {kappa}"
            );
        }
    }
}
