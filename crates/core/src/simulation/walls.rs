//! The wall particles' state each evaluation: energy and viscous velocity from the fluid,
//! density as `physics.wall_density` says (boundary/wall.rs).

use super::Simulation;
use crate::boundary::wall::{linear_fluid_densities, wall_kernel_sums, wall_states};
use crate::settings::WallDensity;

impl<const D: usize> Simulation<D> {
    /// Wall particles take the energy and the (viscous) velocity extrapolated from the fluid
    /// around them, and a density from their kernel sum relative to the initial layout's,
    /// with its wall part at the fluid's density under `WallDensity::FluidReferenced`, or
    /// the fluid's density (its Shepard average, or continued linearly) under
    /// `FluidShepard` and `FluidLinear` (boundary/wall.rs).
    pub(super) fn update_walls(&mut self) {
        let (ids, mirrors) = (&self.particles.id, &self.wall_mirror_offset);
        let states = wall_states(
            &self.particles,
            &self.neighbors,
            &self.search,
            &self.sbox,
            self.settings.kernel,
            |w| mirrors.get(&ids[w]).copied(),
            self.settings.wall_normal_velocity,
        );
        let sums = wall_kernel_sums(
            &self.particles,
            &self.neighbors,
            &self.sbox,
            self.settings.kernel,
        );
        let linear = (self.settings.wall_density == WallDensity::FluidLinear)
            .then(|| linear_fluid_densities(&self.particles, &self.neighbors, &self.sbox));
        let gas = self.settings.gas;
        let p = &mut self.particles;
        self.wall_viscous_velocity.resize(p.len(), [0.0; D]);
        for (i, (state, sum)) in states.into_iter().zip(sums).enumerate() {
            if let Some(s) = state {
                self.wall_viscous_velocity[i] = s.v;
                p.e[i] = s.e;
            }
            if let Some(sum) = sum {
                let id = p.id[i];
                let scale = *self.wall_density_scale.entry(id).or_insert_with(|| {
                    // the first evaluation: the layout the wall's density is measured from
                    self.wall_density0.insert(id, p.rho[i]);
                    p.rho[i] / sum.total
                });
                // absent only after a checkpoint of an older version, which `from_state`
                // restores under the plain sum alone (it never reads rho_w0)
                let rho_w0 = self.wall_density0.get(&id).copied().unwrap_or(f64::NAN);
                let kappa = self.settings.wall_proximity;
                p.rho[i] = match linear.as_ref().and_then(|densities| densities[i]) {
                    Some(rho) => rho + sum.proximity_answer(rho_w0, scale, kappa),
                    None => sum.density(self.settings.wall_density, rho_w0, scale, kappa),
                };
                p.p[i] = gas.pressure(p.rho[i], p.e[i]);
                p.c[i] = gas.sound_speed(p.rho[i], p.p[i]);
            }
        }
    }
}
