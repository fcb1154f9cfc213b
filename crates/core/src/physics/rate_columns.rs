//! The rate terms of one particle's pairs, column by column (physics/pair_batch.rs says
//! why): one straight-line loop per switched-on model over the pairs, then the sums into
//! the particle's rates, pair by pair in neighbour order.
//!
//! Each column holds, for every pair, exactly what `rates::pair_terms` computes for it,
//! by the same operations in the same order, and the final sums add them in the order of
//! the scalar loop, so the rates are bitwise those of summing `pair_terms` pair by pair
//! (the test in physics/rates.rs). A model that is off leaves its column at 0, which is
//! what `pair_terms` adds for it.

use crate::correction::bonet_lok::Correction;
use crate::kernel::{CubicSpline, Kernel, KernelShape, WendlandC2};
use crate::physics::artificial_viscosity::ETA_SQUARED_OVER_H_SQUARED;
use crate::physics::pair_batch::PairBatch;
use crate::physics::particle_factors::ParticleFactor;
use crate::physics::pressure::pressure_factor;
use crate::physics::rates::{Rate, RateInputs};
use crate::physics::repulsion::kernel_ratio;
use crate::settings::{PhysicalViscosity, Repulsion, ViscousForm};
use crate::vector::{dot, Vector};

/// Per-pair terms of one particle (column k for its k-th neighbour).
#[derive(Clone, Debug)]
pub struct TermColumns<const D: usize> {
    /// The (corrected) kernel gradient with respect to x_a.
    grad: [Vec<f64>; D],
    du_dot_grad: Vec<f64>,
    /// (u_a - u_b) . (x_a - x_b), with a wall's mirrored velocity for u_b.
    du_dot_dx: Vec<f64>,
    /// 1 / (r^2 + eta^2).
    inverse_softened: Vec<f64>,
    /// (x_a - x_b) . grad W_ab with the plain gradient: the density diffusion's and the
    /// heat conduction's (filled only when one of them is on).
    dx_dot_plain_grad: Vec<f64>,
    /// p_a/rho_a^2 + p_b/rho_b^2, times (1 + the repulsive strength) when that is on.
    pressure: Vec<f64>,
    artificial: Vec<f64>,
    /// Eq. 7's Pi_ab (0 with Morris's form).
    viscous: Vec<f64>,
    /// Morris's form only: C_ab, and u_a minus b's (for a wall, mirrored) velocity.
    velocity_difference: Vec<f64>,
    du_viscous: [Vec<f64>; D],
    density_diffusion: Vec<f64>,
    /// The heat conduction's share of D e_a/Dt (0 for wall pairs), and e_b it reads.
    conduction: Vec<f64>,
    energy_b: Vec<f64>,
    /// The pressure, artificial and viscous factors of the pair added up.
    factor: Vec<f64>,
    /// The pair's share of D rho_a/Dt, of m_b (total) grad and of D e_a/Dt.
    drho: Vec<f64>,
    momentum: [Vec<f64>; D],
    energy: Vec<f64>,
    /// Wall pairs only (0 for others): the contact force's coefficient and the viscous
    /// work against the wall's mirrored velocity.
    contact: Vec<f64>,
    wall_work: Vec<f64>,
}

impl<const D: usize> Default for TermColumns<D> {
    fn default() -> Self {
        Self {
            grad: std::array::from_fn(|_| Vec::new()),
            du_dot_grad: Vec::new(),
            du_dot_dx: Vec::new(),
            inverse_softened: Vec::new(),
            dx_dot_plain_grad: Vec::new(),
            pressure: Vec::new(),
            artificial: Vec::new(),
            viscous: Vec::new(),
            velocity_difference: Vec::new(),
            du_viscous: std::array::from_fn(|_| Vec::new()),
            density_diffusion: Vec::new(),
            conduction: Vec::new(),
            energy_b: Vec::new(),
            factor: Vec::new(),
            drho: Vec::new(),
            momentum: std::array::from_fn(|_| Vec::new()),
            energy: Vec::new(),
            contact: Vec::new(),
            wall_work: Vec::new(),
        }
    }
}

impl<const D: usize> TermColumns<D> {
    fn resize(&mut self, n: usize) {
        for column in self
            .grad
            .iter_mut()
            .chain(self.momentum.iter_mut())
            .chain(self.du_viscous.iter_mut())
        {
            column.resize(n, 0.0);
        }
        for column in [
            &mut self.du_dot_grad,
            &mut self.du_dot_dx,
            &mut self.inverse_softened,
            &mut self.dx_dot_plain_grad,
            &mut self.pressure,
            &mut self.artificial,
            &mut self.viscous,
            &mut self.velocity_difference,
            &mut self.density_diffusion,
            &mut self.conduction,
            &mut self.energy_b,
            &mut self.factor,
            &mut self.drho,
            &mut self.energy,
            &mut self.contact,
            &mut self.wall_work,
        ] {
            column.resize(n, 0.0);
        }
    }

    /// The pair sums of particle a's rates (the self term and the per-particle sources
    /// are the caller's): D rho/Dt, D u/Dt and D e/Dt from its pairs in `batch`.
    pub fn pair_sums(
        &mut self,
        inputs: &RateInputs<'_, D>,
        a: usize,
        correction: Option<&Correction<D>>,
        batch: &PairBatch<D>,
        rate: &mut Rate<D>,
    ) {
        let fa = &inputs.factors[a];
        self.resize(batch.len());
        match correction {
            Some(corr) => {
                // A copy on the stack: the loop's stores cannot alias it, so its fields stay
                // in registers and the loop is vectorised.
                let corr = *corr;
                self.kinematics(fa, batch, |w, raw| corr.gradient(w, raw))
            }
            None => self.kinematics(fa, batch, |_, raw| *raw),
        }
        self.models(inputs, fa, batch);
        self.conduction(inputs, a, fa, batch);
        self.shares(inputs, fa, batch);
        self.add_up(inputs, fa, batch, rate);
    }

    /// The gradient, u_ab . grad, u_ab . r_ab, 1 / (r^2 + eta^2) and the plain pressure
    /// factor of every pair.
    fn kinematics<G>(&mut self, fa: &ParticleFactor<D>, batch: &PairBatch<D>, gradient: G)
    where
        G: Fn(f64, &Vector<D>) -> Vector<D>,
    {
        let n = batch.len();
        let grad_w: [&[f64]; D] = std::array::from_fn(|i| &batch.grad_w[i][..n]);
        let dx: [&[f64]; D] = std::array::from_fn(|i| &batch.dx[i][..n]);
        let v_b: [&[f64]; D] = std::array::from_fn(|i| &batch.v_b[i][..n]);
        let v_viscous_b: [&[f64]; D] = std::array::from_fn(|i| batch.v_viscous_b(i));
        let (w, r_squared, h, pressure_half_b) = (
            &batch.w[..n],
            &batch.r_squared[..n],
            &batch.h[..n],
            &batch.pressure_half_b[..n],
        );
        let grad: [&mut [f64]; D] = self.grad.each_mut().map(|c| &mut c[..n]);
        let (v_a, pressure_half_a) = (fa.v, fa.pressure_half);
        let (du_dot_grad, du_dot_dx, inverse_softened, pressure) = (
            &mut self.du_dot_grad[..n],
            &mut self.du_dot_dx[..n],
            &mut self.inverse_softened[..n],
            &mut self.pressure[..n],
        );
        for k in 0..n {
            let raw: Vector<D> = std::array::from_fn(|i| grad_w[i][k]);
            let g = gradient(w[k], &raw);
            let du: Vector<D> = std::array::from_fn(|i| v_a[i] - v_b[i][k]);
            let du_viscous: Vector<D> = std::array::from_fn(|i| v_a[i] - v_viscous_b[i][k]);
            let d: Vector<D> = std::array::from_fn(|i| dx[i][k]);
            for i in 0..D {
                grad[i][k] = g[i];
            }
            du_dot_grad[k] = dot(&du, &g);
            du_dot_dx[k] = dot(&du_viscous, &d);
            inverse_softened[k] = 1.0 / (r_squared[k] + ETA_SQUARED_OVER_H_SQUARED * h[k] * h[k]);
            pressure[k] = pressure_factor(pressure_half_a, pressure_half_b[k]);
        }
    }

    /// The switched-on models' columns: repulsion (into the pressure factor), artificial
    /// and physical viscosity, density diffusion; 0 for those that are off.
    fn models(&mut self, inputs: &RateInputs<'_, D>, fa: &ParticleFactor<D>, batch: &PairBatch<D>) {
        let n = batch.len();
        let settings = inputs.settings;
        let (h, rho_b, c_b) = (&batch.h[..n], &batch.rho_b[..n], &batch.c_b[..n]);
        let (du_dot_dx, inverse_softened) = (&self.du_dot_dx[..n], &self.inverse_softened[..n]);
        if let Some(rep) = settings.repulsion {
            let pressure = &mut self.pressure[..n];
            match settings.kernel {
                Kernel::CubicSpline => repulsion::<D, CubicSpline<D>>(rep, fa, batch, pressure),
                Kernel::WendlandC2 => repulsion::<D, WendlandC2<D>>(rep, fa, batch, pressure),
            }
        }
        let artificial = &mut self.artificial[..n];
        match settings.artificial_viscosity {
            Some(av) => {
                let alpha_b = &batch.alpha_b[..n];
                for k in 0..n {
                    let strength = 0.5 * (fa.alpha + alpha_b[k]) / av.alpha;
                    artificial[k] = strength
                        * av.pi_from(
                            h[k],
                            0.5 * (fa.c + c_b[k]),
                            0.5 * (fa.rho + rho_b[k]),
                            du_dot_dx[k],
                            inverse_softened[k],
                        );
                }
            }
            None => artificial.fill(0.0),
        }
        let viscous = &mut self.viscous[..n];
        match settings.physical_viscosity {
            Some(visc) if visc.form == ViscousForm::ProjectedOnSeparation => {
                let inverse_density_b = &batch.inverse_density_b[..n];
                for k in 0..n {
                    viscous[k] = visc.pi_from(
                        D,
                        fa.inverse_density + inverse_density_b[k],
                        fa.rho + rho_b[k],
                        du_dot_dx[k],
                        inverse_softened[k],
                    );
                }
            }
            _ => viscous.fill(0.0),
        }
        let along_velocity_difference = along_velocity_difference(inputs);
        if settings.density_diffusion.is_some()
            || settings.heat_conduction.is_some()
            || along_velocity_difference.is_some()
        {
            let grad_w: [&[f64]; D] = std::array::from_fn(|i| &batch.grad_w[i][..n]);
            let dx: [&[f64]; D] = std::array::from_fn(|i| &batch.dx[i][..n]);
            let dx_dot_plain_grad = &mut self.dx_dot_plain_grad[..n];
            for k in 0..n {
                let d: Vector<D> = std::array::from_fn(|i| dx[i][k]);
                let raw: Vector<D> = std::array::from_fn(|i| grad_w[i][k]);
                dx_dot_plain_grad[k] = dot(&d, &raw);
            }
        }
        let density_diffusion = &mut self.density_diffusion[..n];
        match settings.density_diffusion {
            Some(diffusion) => {
                let volume_b = &batch.volume_b[..n];
                let pressure_half_b = &batch.pressure_half_b[..n];
                let dx_dot_plain_grad = &self.dx_dot_plain_grad[..n];
                for k in 0..n {
                    let c = 0.5 * (fa.c + c_b[k]);
                    let difference = diffusion.difference(
                        fa.rho,
                        rho_b[k],
                        fa.pressure_half,
                        pressure_half_b[k],
                        c,
                    );
                    density_diffusion[k] = diffusion.rate(
                        h[k],
                        c,
                        difference,
                        volume_b[k],
                        dx_dot_plain_grad[k],
                        inverse_softened[k],
                    );
                }
            }
            None => density_diffusion.fill(0.0),
        }
        if let Some(visc) = along_velocity_difference {
            let v_viscous_b: [&[f64]; D] = std::array::from_fn(|i| batch.v_viscous_b(i));
            let du_viscous: [&mut [f64]; D] = self.du_viscous.each_mut().map(|c| &mut c[..n]);
            for i in 0..D {
                for k in 0..n {
                    du_viscous[i][k] = fa.v[i] - v_viscous_b[i][k];
                }
            }
            let (inverse_density_b, dx_dot_plain_grad) =
                (&batch.inverse_density_b[..n], &self.dx_dot_plain_grad[..n]);
            let coefficient = &mut self.velocity_difference[..n];
            for k in 0..n {
                coefficient[k] = visc.velocity_difference_coefficient(
                    fa.inverse_density * inverse_density_b[k],
                    dx_dot_plain_grad[k],
                    inverse_softened[k],
                );
            }
        }
    }

    /// The heat conduction column, when it is on: e_b is gathered from the particles
    /// (not from the neighbour's 128-byte record, which it would push past two cache lines).
    fn conduction(
        &mut self,
        inputs: &RateInputs<'_, D>,
        a: usize,
        fa: &ParticleFactor<D>,
        batch: &PairBatch<D>,
    ) {
        let Some(conduction) = inputs.settings.heat_conduction else {
            return;
        };
        let n = batch.len();
        let e = &inputs.particles.e;
        let energy_b = &mut self.energy_b[..n];
        for (k, &b) in inputs.neighbors.neighbors(a).iter().enumerate() {
            energy_b[k] = e[b as usize];
        }
        let dx_dot_plain_grad = &self.dx_dot_plain_grad[..n];
        let (m_b, inverse_density_b, is_wall_b) = (
            &batch.m_b[..n],
            &batch.inverse_density_b[..n],
            &batch.is_wall_b[..n],
        );
        let inverse_softened = &self.inverse_softened[..n];
        let column = &mut self.conduction[..n];
        let e_a = e[a];
        for k in 0..n {
            let rate = conduction.rate(
                e_a - energy_b[k],
                m_b[k],
                fa.inverse_density * inverse_density_b[k],
                dx_dot_plain_grad[k],
                inverse_softened[k],
            );
            column[k] = if is_wall_b[k] { 0.0 } else { rate };
        }
    }

    /// Each pair's share of D rho_a/Dt, D u_a/Dt (before the wall contact) and D e_a/Dt.
    fn shares(&mut self, inputs: &RateInputs<'_, D>, fa: &ParticleFactor<D>, batch: &PairBatch<D>) {
        let n = batch.len();
        let (m_b, volume_b) = (&batch.m_b[..n], &batch.volume_b[..n]);
        let grad: [&[f64]; D] = std::array::from_fn(|i| &self.grad[i][..n]);
        let (du_dot_grad, pressure, artificial, viscous, density_diffusion) = (
            &self.du_dot_grad[..n],
            &self.pressure[..n],
            &self.artificial[..n],
            &self.viscous[..n],
            &self.density_diffusion[..n],
        );
        let factor = &mut self.factor[..n];
        let (drho, energy) = (&mut self.drho[..n], &mut self.energy[..n]);
        density_shares(fa.rho, volume_b, du_dot_grad, density_diffusion, drho);
        factor_and_energy_shares(
            m_b,
            du_dot_grad,
            [pressure, artificial, viscous],
            factor,
            energy,
        );
        for (momentum, grad) in self.momentum.iter_mut().zip(grad) {
            momentum_shares(m_b, factor, grad, &mut momentum[..n]);
        }
        let momentum: [&mut [f64]; D] = self.momentum.each_mut().map(|c| &mut c[..n]);
        if along_velocity_difference(inputs).is_some() {
            // Morris's term: -m_b C_ab u_ab into the momentum share (D u_a/Dt subtracts it)
            // and -1/2 m_b C_ab |u_ab|^2 into the energy share.
            let du_viscous: [&[f64]; D] = std::array::from_fn(|i| &self.du_viscous[i][..n]);
            let coefficient = &self.velocity_difference[..n];
            for k in 0..n {
                let share = m_b[k] * coefficient[k];
                let mut du_squared = 0.0;
                for i in 0..D {
                    momentum[i][k] -= share * du_viscous[i][k];
                    du_squared += du_viscous[i][k] * du_viscous[i][k];
                }
                energy[k] -= 0.5 * share * du_squared;
            }
        }
    }

    /// The sums, pair by pair in neighbour order; the wall pairs add the contact force and
    /// the viscous work against the wall's mirrored velocity. One loop per sum: with all
    /// of them in one loop the compiler kept D u/Dt in memory, and every pair waited on a
    /// store and a load.
    fn add_up(
        &mut self,
        inputs: &RateInputs<'_, D>,
        fa: &ParticleFactor<D>,
        batch: &PairBatch<D>,
        rate: &mut Rate<D>,
    ) {
        let n = batch.len();
        let mirrored = inputs.wall_viscous_velocity.is_some();
        let mut drho = rate.drho;
        for share in &self.drho[..n] {
            drho += share;
        }
        rate.drho = drho;
        if !batch.has_wall() {
            // Most particles have no wall among their neighbours: the same sums without the
            // wall terms, which would add exact zeros (x - 0 * dx is x).
            for i in 0..D {
                let mut dv = rate.dv[i];
                for share in &self.momentum[i][..n] {
                    dv -= share;
                }
                rate.dv[i] = dv;
            }
            let mut de = rate.de;
            for share in &self.energy[..n] {
                de += share;
            }
            rate.de = self.particle_energy_sums(inputs, fa, n, de);
            return;
        }
        let (contact, wall_work) = (&mut self.contact[..n], &mut self.wall_work[..n]);
        for k in 0..n {
            (contact[k], wall_work[k]) = (0.0, 0.0);
            if !batch.is_wall_b[k] {
                continue;
            }
            if let Some(wall_contact) = inputs.settings.wall_contact {
                contact[k] = wall_contact.coefficient(batch.r[k], batch.spacing_b[k]);
            }
            if mirrored {
                let grad: Vector<D> = std::array::from_fn(|i| self.grad[i][k]);
                let du: Vector<D> = std::array::from_fn(|i| fa.v[i] - batch.v_viscous_b(i)[k]);
                let correction = (self.artificial[k] + self.viscous[k])
                    * (dot(&du, &grad) - self.du_dot_grad[k]);
                wall_work[k] = 0.5 * batch.m_b[k] * correction;
            }
        }
        for i in 0..D {
            let (momentum, dx) = (&self.momentum[i][..n], &batch.dx[i][..n]);
            let mut dv = rate.dv[i];
            for k in 0..n {
                dv -= momentum[k] - contact[k] * dx[k];
            }
            rate.dv[i] = dv;
        }
        let (energy, is_wall) = (&self.energy[..n], &batch.is_wall_b[..n]);
        let mut de = rate.de;
        for k in 0..n {
            de += energy[k];
            if is_wall[k] && mirrored {
                de += wall_work[k];
            }
        }
        rate.de = self.particle_energy_sums(inputs, fa, n, de);
    }

    /// D e_a/Dt's sums after the pair shares: conduction's, then the isentropic diffusion's
    /// energy of the diffused density, each added once to `de`.
    fn particle_energy_sums(
        &self,
        inputs: &RateInputs<'_, D>,
        fa: &ParticleFactor<D>,
        n: usize,
        mut de: f64,
    ) -> f64 {
        if inputs.settings.heat_conduction.is_some() {
            // its own sum, added last (the scalar loop in physics/rates.rs does the same)
            let mut conducted = 0.0;
            for share in &self.conduction[..n] {
                conducted += share;
            }
            de += conducted;
        }
        if let Some(diffusion) = inputs.settings.density_diffusion {
            if diffusion.form.is_isentropic() {
                // the diffused density's isentropic energy, once for the particle's sum
                let mut diffused = 0.0;
                for share in &self.density_diffusion[..n] {
                    diffused += share;
                }
                de += diffusion.energy_rate(fa.pressure_half, diffused);
            }
        }
        de
    }
}

/// The physical viscosity when it takes Morris's form.
fn along_velocity_difference<const D: usize>(
    inputs: &RateInputs<'_, D>,
) -> Option<PhysicalViscosity> {
    inputs
        .settings
        .physical_viscosity
        .filter(|visc| visc.form == ViscousForm::AlongVelocityDifference)
}

/// The repulsive term (physics/repulsion.rs) into the pressure factors, one loop per kernel
/// and exponent case: with the exponent's branch inside, the vector loop would call powf
/// for every pair.
fn repulsion<const D: usize, K: KernelShape<D>>(
    rep: Repulsion,
    fa: &ParticleFactor<D>,
    batch: &PairBatch<D>,
    pressure: &mut [f64],
) {
    let n = pressure.len();
    let (w, inverse_h, spacing_b) = (&batch.w[..n], &batch.inverse_h[..n], &batch.spacing_b[..n]);
    if rep.exponent == 1.0 {
        for k in 0..n {
            let spacing = 0.5 * (fa.spacing + spacing_b[k]);
            let ratio = kernel_ratio::<D, K>(w[k], inverse_h[k], spacing);
            pressure[k] *= 1.0 + rep.zeta * ratio;
        }
    } else {
        for k in 0..n {
            let spacing = 0.5 * (fa.spacing + spacing_b[k]);
            let ratio = kernel_ratio::<D, K>(w[k], inverse_h[k], spacing);
            pressure[k] *= 1.0 + rep.zeta * ratio.powf(rep.exponent);
        }
    }
}

/// Each pair's share of D rho_a/Dt. This and the next two loops are functions of their own,
/// every output a slice argument, so that the compiler knows the outputs alias nothing and
/// vectorises them: written inline over columns borrowed from one struct, the shares' loop
/// stayed scalar (perf: 17% of the rates' column samples in it; benchmarks row 22).
fn density_shares(
    rho_a: f64,
    volume_b: &[f64],
    du_dot_grad: &[f64],
    density_diffusion: &[f64],
    drho: &mut [f64],
) {
    let n = drho.len();
    let (volume_b, du_dot_grad) = (&volume_b[..n], &du_dot_grad[..n]);
    let density_diffusion = &density_diffusion[..n];
    for k in 0..n {
        drho[k] = rho_a * volume_b[k] * du_dot_grad[k] + density_diffusion[k];
    }
}

/// Each pair's summed force factor (pressure, artificial and physical viscosity) and its
/// share of D e_a/Dt.
fn factor_and_energy_shares(
    m_b: &[f64],
    du_dot_grad: &[f64],
    [pressure, artificial, viscous]: [&[f64]; 3],
    factor: &mut [f64],
    energy: &mut [f64],
) {
    let n = factor.len();
    let (m_b, du_dot_grad, energy) = (&m_b[..n], &du_dot_grad[..n], &mut energy[..n]);
    let (pressure, artificial, viscous) = (&pressure[..n], &artificial[..n], &viscous[..n]);
    for k in 0..n {
        factor[k] = pressure[k] + artificial[k] + viscous[k];
        energy[k] = 0.5 * m_b[k] * factor[k] * du_dot_grad[k];
    }
}

/// One axis of each pair's share of m_b (total factor) grad, as `density_shares` says why.
fn momentum_shares(m_b: &[f64], factor: &[f64], grad: &[f64], momentum: &mut [f64]) {
    let n = momentum.len();
    let (m_b, factor, grad) = (&m_b[..n], &factor[..n], &grad[..n]);
    for k in 0..n {
        momentum[k] = m_b[k] * factor[k] * grad[k];
    }
}
