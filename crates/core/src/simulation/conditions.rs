//! The zone conditions of a rates evaluation: every zone particle's state from its zone's
//! condition, reading the interior through RKPM extrapolation.

use rayon::prelude::*;

use super::Simulation;
use crate::boundary::conditions::{ConditionContext, ZoneParticleState};
use crate::boundary::extrapolate::{interior_state, Interior, Scratch, Support};
use crate::particles::ParticleKind;

impl<const D: usize> Simulation<D> {
    /// Set the state of every zone particle from its zone's condition, reading the interior
    /// through RKPM extrapolation. A read-only parallel pass computes the new states, a
    /// serial pass writes them.
    pub(super) fn apply_conditions(&mut self) {
        let (particles, zones, membership) = (&self.particles, &self.zones, &self.membership);
        let (neighbors, search, sbox) = (&self.neighbors, &self.search, &self.sbox);
        let gas = self.settings.gas;
        let time = self.time;
        let area = self.settings.duct.as_ref().map(|_| self.area.as_slice());
        let interior = Interior {
            particles,
            neighbors,
            search,
            sbox,
            area,
        };
        // Conditions work in physical variables; with a duct the store holds sigma = rho A.
        let area_of = |i: usize| area.map_or(1.0, |a| a[i]);
        let updates: Vec<Option<(ZoneParticleState<D>, Support)>> = (0..particles.len())
            .into_par_iter()
            .map_init(Scratch::<D>::default, |scratch, i| {
                let z = membership[i]? as usize;
                let zone = &zones[z];
                let own = ZoneParticleState {
                    rho: particles.rho[i] / area_of(i),
                    v: particles.v[i],
                    e: particles.e[i],
                };
                let (interior, support) = if zone.condition.needs_interior() {
                    interior_state(&interior, zone, i, scratch)
                } else {
                    (None, Support::AtParticle)
                };
                let ctx = ConditionContext {
                    gas: &gas,
                    time,
                    flow_direction: zone.flow_direction(),
                };
                Some((zone.condition.apply(&ctx, own, interior.as_ref()), support))
            })
            .collect();
        for b in self.budgets.iter_mut() {
            b.face_fallbacks = 0;
            b.unsupported = 0;
        }
        let mut velocity_sum = vec![[0.0; D]; self.zones.len()];
        let mut count = vec![0usize; self.zones.len()];
        for (i, update) in updates.into_iter().enumerate() {
            let Some((state, support)) = update else {
                continue;
            };
            let z = self.membership[i].expect("zone particle") as usize;
            if self.particles.kind[i] == ParticleKind::Inflow {
                count[z] += 1;
                for k in 0..D {
                    velocity_sum[z][k] += state.v[k];
                }
            }
            match support {
                Support::AtFace => self.budgets[z].face_fallbacks += 1,
                Support::None => self.budgets[z].unsupported += 1,
                Support::AtParticle => {}
            }
            let a = if self.area.is_empty() {
                1.0
            } else {
                self.area[i]
            };
            let p = &mut self.particles;
            p.rho[i] = state.rho * a;
            if p.kind[i] == ParticleKind::Inflow && p.lattice_volume[i] > 0.0 {
                // The zone lattice is rigid, so the mass follows the set density.
                p.m[i] = p.rho[i] * p.lattice_volume[i];
            }
            p.v[i] = state.v;
            p.e[i] = state.e;
            p.p[i] = gas.pressure(p.rho[i], state.e);
            p.c[i] = gas.sound_speed(p.rho[i], p.p[i]);
        }
        for z in 0..self.zones.len() {
            if count[z] > 0 {
                self.zone_velocity[z] = velocity_sum[z].map(|v| v / count[z] as f64);
            }
        }
    }
}
