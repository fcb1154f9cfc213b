//! The rates pass: for each evolving particle, its pairs are gathered into columns
//! (pair_batch.rs), every switched-on model's pair term is computed column-wise
//! (rate_columns.rs), and the terms are summed into D rho/Dt, D u/Dt and D e/Dt.
//! `pair_terms` below is the same model for one pair: the wall force uses it, and the tests
//! check that the column-wise pass equals it summed pair by pair, bitwise.
//!
//! Each particle sums into itself only (no scatter, no atomics), so the result is bitwise
//! the same for any number of threads.
//!
//! Energy: the paper's eq. 4 holds the pressure work only; the viscous and repulsive pair
//! factors are added to it the same way (1/2 sum m_b Pi_ab (u_a - u_b) . grad W_ab), which
//! makes the total energy conserved pair by pair when the gradient is uncorrected.

use rayon::prelude::*;
use throughflow_neighbors::{NeighborList, SearchBox};

use crate::correction::bonet_lok::{self_term, Correction, MomentSums, ParticleCorrection};
use crate::correction::BonetLok;
use crate::particles::Particles;
use crate::physics::artificial_viscosity::ETA_SQUARED_OVER_H_SQUARED;
use crate::physics::pair_batch::{PairBatch, PairNeeds};
use crate::physics::pair_geometry::PairGeometry;
use crate::physics::particle_factors::ParticleFactors;
use crate::physics::pressure::pressure_factor;
use crate::physics::rate_columns::TermColumns;
use crate::settings::{PhysicsSettings, ViscousForm};
use crate::vector::{dot, Vector};

/// Everything the rates pass reads.
pub struct RateInputs<'a, const D: usize> {
    pub particles: &'a Particles<D>,
    pub neighbors: &'a NeighborList,
    pub sbox: &'a SearchBox<D>,
    pub settings: &'a PhysicsSettings,
    /// 1/rho, p/rho^2, V, V^(1/D) and 1/h of every particle, for the current state.
    pub factors: &'a ParticleFactors<D>,
    /// Present when the Bonet-Lok correction is on.
    pub correction: Option<&'a BonetLok<D>>,
    /// (A, dA/dx) per particle for a quasi-1D duct: `rho` is then sigma = rho A, `p` is p A.
    pub duct: Option<(&'a [f64], &'a [f64])>,
    /// With walls: the velocity each wall particle shows in the viscous terms (the fluid's
    /// mirrored, for no slip; boundary/wall.rs), indexed like the particles. Continuity and
    /// the pressure work see the wall's own velocity (the body's).
    pub wall_viscous_velocity: Option<&'a [Vector<D>]>,
}

/// Rates of one particle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rate<const D: usize> {
    pub drho: f64,
    pub dv: Vector<D>,
    pub de: f64,
    pub dalpha: f64,
}

impl<const D: usize> Default for Rate<D> {
    fn default() -> Self {
        Self {
            drho: 0.0,
            dv: [0.0; D],
            de: 0.0,
            dalpha: 0.0,
        }
    }
}

/// Rates for every particle (zero for walls), with the Bonet-Lok correction that
/// `inputs.correction` holds (or none).
pub fn compute_rates<const D: usize>(inputs: &RateInputs<'_, D>) -> Vec<Rate<D>> {
    let mut rates = Vec::new();
    compute_rates_into(inputs, &mut rates);
    rates
}

/// `compute_rates` into `rates` (resized to one per particle), reusing its allocation.
pub fn compute_rates_into<const D: usize>(inputs: &RateInputs<'_, D>, rates: &mut Vec<Rate<D>>) {
    let n = inputs.particles.len();
    rates.clear();
    rates.par_extend(
        (0..n)
            .into_par_iter()
            .map_init(PairScratch::default, |scratch, a| {
                if !inputs.particles.kind[a].has_rates() {
                    return Rate::default();
                }
                scratch.fill(inputs, a);
                let correction = inputs.correction.map(|c| c.at(a));
                rate_of(inputs, a, correction.as_ref(), scratch)
            }),
    );
}

/// Rates for every particle with the Bonet-Lok correction computed in the same pass: each
/// particle's pairs are evaluated once, summed into its correction, then into its rates
/// (the correction of a reads only a's own pairs). `correction` receives every particle's.
pub fn compute_corrected_rates<const D: usize>(
    inputs: &RateInputs<'_, D>,
    correction: &mut BonetLok<D>,
) -> Vec<Rate<D>> {
    let mut rates = Vec::new();
    compute_corrected_rates_into(inputs, correction, &mut rates);
    rates
}

/// `compute_corrected_rates` into `rates` (resized to one per particle), reusing its
/// allocation: the simulation keeps one rates vector for all its evaluations, so a step
/// allocates none (a fresh 40 B per particle each evaluation landed in either thread's
/// malloc arena, and the peak memory moved by that much from run to run).
pub fn compute_corrected_rates_into<const D: usize>(
    inputs: &RateInputs<'_, D>,
    correction: &mut BonetLok<D>,
    rates: &mut Vec<Rate<D>>,
) {
    let n = inputs.particles.len();
    rates.clear();
    rates.resize(n, Rate::default());
    let (shepard, inverse_shepard, grad_shepard, inverse_moment) = correction.columns_mut(n);
    // (an integer sum: the same for any split of the work)
    let singular: usize = rates
        .par_iter_mut()
        .zip(shepard.par_iter_mut())
        .zip(inverse_shepard.par_iter_mut())
        .zip(grad_shepard.par_iter_mut())
        .zip(inverse_moment.par_iter_mut())
        .enumerate()
        .map_init(
            PairScratch::default,
            |scratch, (a, ((((rate, s), inverse_s), grad_s), l))| {
                let found = if inputs.particles.kind[a].has_rates() {
                    scratch.fill(inputs, a);
                    let found = moment_sums(inputs, a, &scratch.pairs).finish();
                    *rate = rate_of(inputs, a, Some(&found.correction), scratch);
                    found
                } else {
                    ParticleCorrection::none()
                };
                *s = found.shepard;
                *inverse_s = found.correction.inverse_shepard;
                *grad_s = found.correction.grad_shepard;
                *l = found.correction.inverse_moment;
                usize::from(found.singular)
            },
        )
        .sum();
    correction.singular_count = singular;
}

/// What a thread keeps between particles: the current particle's pairs and their terms,
/// column by column (physics/pair_batch.rs), so no particle allocates.
#[derive(Default)]
struct PairScratch<const D: usize> {
    pairs: PairBatch<D>,
    terms: TermColumns<D>,
}

impl<const D: usize> PairScratch<D> {
    #[inline]
    fn fill(&mut self, inputs: &RateInputs<'_, D>, a: usize) {
        self.pairs.fill(
            inputs.factors,
            inputs.sbox,
            a,
            inputs.neighbors.neighbors(a),
            PairNeeds {
                wall_viscous_velocity: inputs.wall_viscous_velocity,
                kernel: inputs.settings.kernel,
                with_alpha: inputs.settings.artificial_viscosity.is_some(),
            },
        );
    }
}

/// Particle a's Bonet-Lok sums over its pairs, in neighbour order.
fn moment_sums<const D: usize>(
    inputs: &RateInputs<'_, D>,
    a: usize,
    pairs: &PairBatch<D>,
) -> MomentSums<D> {
    let mut sums = MomentSums::new(self_term::<D>(inputs.settings.kernel, inputs.factors, a));
    for k in 0..pairs.len() {
        let grad_w: Vector<D> = std::array::from_fn(|i| pairs.grad_w[i][k]);
        let dx: Vector<D> = std::array::from_fn(|i| pairs.dx[i][k]);
        sums.add_parts(pairs.volume_b[k], pairs.w[k], &grad_w, &dx);
    }
    sums
}

/// The rates of particle a from its pairs in `scratch`.
fn rate_of<const D: usize>(
    inputs: &RateInputs<'_, D>,
    a: usize,
    correction: Option<&Correction<D>>,
    scratch: &mut PairScratch<D>,
) -> Rate<D> {
    let p = inputs.particles;
    let settings = inputs.settings;
    let (ua, rho_a, pa, ca, ha) = (&p.v[a], p.rho[a], p.p[a], p.c[a], p.h[a]);
    let mut rate = Rate::<D>::default();

    // Self term of the corrected gradient: grad^ W~_aa != 0 and the pressure sum needs it
    // for first-order consistency (sum_b V_b grad^ W~_ab = 0 only with b = a included).
    if let Some(corr) = correction {
        let w0 = settings
            .kernel
            .value_from_inverse::<D>(0.0, inputs.factors[a].inverse_h);
        let g = corr.gradient(w0, &[0.0; D]);
        let factor = 2.0 * inputs.factors[a].pressure_half;
        for k in 0..D {
            rate.dv[k] -= p.m[a] * factor * g[k];
        }
    }

    let PairScratch { pairs, terms } = scratch;
    terms.pair_sums(inputs, a, correction, pairs, &mut rate);
    if let Some(switch) = settings
        .artificial_viscosity
        .and_then(|av| av.switch.map(|s| (av, s)))
    {
        let (av, switch) = switch;
        // div u = -(D rho/Dt) / rho from the continuity sum just taken.
        let compression = (rate.drho / rho_a).max(0.0);
        rate.dalpha = switch.rate(p.alpha[a], av.alpha, compression, ha, ca);
    }
    if let Some((area, slope)) = inputs.duct {
        // Quasi-1D sources (physics/duct.rs): the wall force and its work.
        let source = pa / rho_a * slope[a] / area[a];
        rate.dv[0] += source;
        rate.de -= source * ua[0];
    }
    rate
}

/// What one pair (a, b) contributes, split by model so that the wall force can report its
/// pressure and viscous parts: D u_a/Dt gets -m_b (pressure + artificial + viscous) grad.
// (some fields are read only by the tests' scalar reference sum; the wall force reads the rest)
#[derive(Clone, Copy, Debug)]
#[cfg_attr(not(test), allow(dead_code))]
pub(crate) struct PairTerms<const D: usize> {
    /// The (corrected) kernel gradient with respect to x_a.
    pub grad: Vector<D>,
    pub du_dot_grad: f64,
    /// p_a/rho_a^2 + p_b/rho_b^2, times (1 + the repulsive strength) when that term is on.
    pub pressure: f64,
    /// p_a/rho_a^2 + p_b/rho_b^2 alone (the wall force tells the repulsion apart by it).
    pub plain_pressure: f64,
    pub artificial: f64,
    /// Eq. 7's Pi_ab (0 with Morris's form).
    pub viscous: f64,
    /// Morris's form: C_ab (0 with eq. 7's). D u_a/Dt gets m_b C_ab du_viscous.
    pub velocity_difference: f64,
    /// u_a - u_b, with a wall's mirrored velocity for u_b.
    pub du_viscous: Vector<D>,
    /// With b a wall particle: (artificial + viscous) times the difference between the
    /// mirrored and the own-velocity du . grad, which the energy rate adds.
    pub wall_viscous_correction: Option<f64>,
    /// The density-diffusion contribution to D rho_a/Dt (0 when off).
    pub density_diffusion: f64,
    /// The heat conduction's contribution to D e_a/Dt (0 when off and for wall pairs).
    pub heat_conduction: f64,
    /// With b a wall particle and the contact force on: D u_a/Dt gets this times dx.
    pub wall_contact: f64,
    /// x_a - x_b (minimum image).
    pub dx: Vector<D>,
}

impl<const D: usize> PairTerms<D> {
    #[cfg_attr(not(test), allow(dead_code))]
    #[inline(always)]
    pub fn total(&self) -> f64 {
        self.pressure + self.artificial + self.viscous
    }
}

/// The pair terms of a and b from their geometry and a's correction (no division by a
/// per-particle quantity in the loop: those are in the per-particle factors).
#[inline(always)]
pub(crate) fn pair_terms<const D: usize>(
    inputs: &RateInputs<'_, D>,
    a: usize,
    b: usize,
    geometry: &PairGeometry<D>,
    correction: Option<&Correction<D>>,
) -> PairTerms<D> {
    let (fa, fb) = (&inputs.factors[a], &inputs.factors[b]);
    let settings = inputs.settings;
    let PairGeometry {
        dx,
        r_squared: r2,
        r,
        h,
        inverse_h,
        w,
        grad_w: raw_grad,
    } = *geometry;
    let grad = match correction {
        Some(corr) => corr.gradient(w, &raw_grad),
        None => raw_grad,
    };
    let (rho_a, rho_b) = (fa.rho, fb.rho);
    let mut du = fa.v;
    for k in 0..D {
        du[k] -= fb.v[k];
    }
    let du_dot_grad = dot(&du, &grad);
    // The viscous terms see a wall particle's mirrored velocity (no slip).
    let mirrored = inputs
        .wall_viscous_velocity
        .filter(|_| fb.is_wall)
        .map(|velocity| {
            let mut du = fa.v;
            for k in 0..D {
                du[k] -= velocity[b][k];
            }
            du
        });
    let du_viscous = mirrored.unwrap_or(du);
    let du_dot_dx = dot(&du_viscous, &dx);
    let inverse_softened = 1.0 / (r2 + ETA_SQUARED_OVER_H_SQUARED * h * h);
    // x_ab . grad W_ab with the plain gradient: Morris's viscosity, the density diffusion's
    // and the heat conduction's
    let dx_dot_plain_grad = dot(&dx, &raw_grad);
    let plain_pressure = pressure_factor(fa.pressure_half, fb.pressure_half);
    let mut pressure = plain_pressure;
    if let Some(rep) = settings.repulsion {
        let spacing = 0.5 * (fa.spacing + fb.spacing);
        pressure *= 1.0 + rep.relative_strength_from::<D>(settings.kernel, w, inverse_h, spacing);
    }
    let artificial = settings.artificial_viscosity.map_or(0.0, |av| {
        let strength = 0.5 * (fa.alpha + fb.alpha) / av.alpha;
        strength
            * av.pi_from(
                h,
                0.5 * (fa.c + fb.c),
                0.5 * (rho_a + rho_b),
                du_dot_dx,
                inverse_softened,
            )
    });
    let (viscous, velocity_difference) = match settings.physical_viscosity {
        Some(visc) if visc.form == ViscousForm::ProjectedOnSeparation => {
            let pi = visc.pi_from(
                D,
                fa.inverse_density + fb.inverse_density,
                rho_a + rho_b,
                du_dot_dx,
                inverse_softened,
            );
            (pi, 0.0)
        }
        Some(visc) => {
            let coefficient = visc.velocity_difference_coefficient(
                fa.inverse_density * fb.inverse_density,
                dx_dot_plain_grad,
                inverse_softened,
            );
            (0.0, coefficient)
        }
        None => (0.0, 0.0),
    };
    let density_diffusion = match settings.density_diffusion {
        Some(diffusion) => {
            let c = 0.5 * (fa.c + fb.c);
            diffusion.rate(
                h,
                c,
                diffusion.difference(rho_a, rho_b, fa.pressure_half, fb.pressure_half, c),
                fb.volume,
                dx_dot_plain_grad,
                inverse_softened,
            )
        }
        _ => 0.0,
    };
    let heat_conduction = match settings.heat_conduction {
        Some(conduction) if !fb.is_wall => conduction.rate(
            inputs.particles.e[a] - inputs.particles.e[b],
            fb.m,
            fa.inverse_density * fb.inverse_density,
            dx_dot_plain_grad,
            inverse_softened,
        ),
        _ => 0.0,
    };
    let wall_viscous_correction =
        mirrored.map(|du| (artificial + viscous) * (dot(&du, &grad) - du_dot_grad));
    let wall_contact = match settings.wall_contact {
        Some(contact) if fb.is_wall => contact.coefficient(r, fb.spacing),
        _ => 0.0,
    };
    PairTerms {
        grad,
        du_dot_grad,
        pressure,
        plain_pressure,
        artificial,
        viscous,
        velocity_difference,
        du_viscous,
        wall_viscous_correction,
        density_diffusion,
        heat_conduction,
        wall_contact,
        dx,
    }
}

#[cfg(test)]
#[path = "rates_tests.rs"]
mod tests;
