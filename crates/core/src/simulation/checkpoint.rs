//! Checkpoint and restart: everything a simulation carries from one step to the next.
//!
//! A step reads only the particle store (with the rates of the last step), the zone
//! membership and velocities, the evolving part of the zone conditions, the wall book-keeping
//! and the clock; neighbour lists, corrections, pressures of walls, duct areas and smoothing
//! lengths are rebuilt from those at every evaluation. So a simulation rebuilt from a
//! [`SimulationState`] with the same settings, box and zones takes bitwise the same steps as
//! the one it was taken from: no rates are re-evaluated on restore.

use std::collections::HashMap;

use super::Simulation;
use crate::boundary::wall_force::WallForce;
use crate::boundary::{Zone, ZoneBudget};
use crate::error::SimError;
use crate::integrate::TimeStepLimit;
use crate::particles::Particles;
use crate::settings::{PhysicsSettings, WallDensity};
use crate::vector::Vector;
use throughflow_neighbors::{NeighborList, NeighborSearch, SearchBox};

/// The dynamic state of a [`Simulation`] between two steps.
#[derive(Clone, Debug, PartialEq)]
pub struct SimulationState<const D: usize> {
    /// Every particle of every kind, in store order, with its rates and the next id.
    pub particles: Particles<D>,
    /// Zone index of each particle.
    pub membership: Vec<Option<u16>>,
    /// The velocity each inflow zone moves with in the next step.
    pub zone_velocity: Vec<Vector<D>>,
    /// The evolving part of each zone's condition (see `Condition::evolving_state`).
    pub zone_conditions: Vec<Vec<f64>>,
    pub budgets: Vec<ZoneBudget>,
    /// Wall density per unit kernel sum, by wall id, ascending ids.
    pub wall_density_scale: Vec<(u64, f64)>,
    /// Wall density in the initial layout, by wall id, ascending ids.
    pub wall_density0: Vec<(u64, f64)>,
    /// Wall mirror-point offsets, by wall id, ascending ids.
    pub wall_mirror_offset: Vec<(u64, Vector<D>)>,
    pub wall_force_gauge: f64,
    pub wall_force: WallForce<D>,
    pub wall_impulse: WallForce<D>,
    pub time: f64,
    pub step_count: u64,
    pub next_step: TimeStepLimit,
    /// The largest particle count allowed (None: no limit).
    pub max_particles: Option<usize>,
}

fn sorted_by_id<T: Copy>(map: &HashMap<u64, T>) -> Vec<(u64, T)> {
    let mut entries: Vec<(u64, T)> = map.iter().map(|(&id, &v)| (id, v)).collect();
    entries.sort_unstable_by_key(|&(id, _)| id);
    entries
}

fn invalid(msg: String) -> SimError {
    SimError::InvalidInput(format!("checkpoint: {msg}"))
}

impl<const D: usize> Simulation<D> {
    /// The state to write to a checkpoint.
    pub fn state(&self) -> SimulationState<D> {
        SimulationState {
            particles: self.particles.clone(),
            membership: self.membership.clone(),
            zone_velocity: self.zone_velocity.clone(),
            zone_conditions: self
                .zones
                .iter()
                .map(|z| z.condition.evolving_state())
                .collect(),
            budgets: self.budgets.clone(),
            wall_density_scale: sorted_by_id(&self.wall_density_scale),
            wall_density0: sorted_by_id(&self.wall_density0),
            wall_mirror_offset: sorted_by_id(&self.wall_mirror_offset),
            wall_force_gauge: self.wall_force_gauge,
            wall_force: self.wall_force,
            wall_impulse: self.wall_impulse,
            time: self.time,
            step_count: self.step_count,
            next_step: self.next_step,
            max_particles: self.max_particles,
        }
    }

    /// Rebuild a simulation from a checkpointed `state` and the settings, box and zones of
    /// the case it was taken from. Checks that the state fits the zones; it cannot check that
    /// the settings are the ones the state was run with (the caller's job).
    pub fn from_state(
        settings: PhysicsSettings,
        sbox: SearchBox<D>,
        mut zones: Vec<Zone<D>>,
        state: SimulationState<D>,
    ) -> Result<Self, SimError> {
        settings.validate()?;
        super::checks::validate_particles(&state.particles)?;
        let n = state.particles.len();
        let nz = zones.len();
        if state.membership.len() != n {
            return Err(invalid(format!(
                "{} zone memberships for {n} particles",
                state.membership.len()
            )));
        }
        if let Some(z) = state
            .membership
            .iter()
            .flatten()
            .find(|&&z| z as usize >= nz)
        {
            return Err(invalid(format!(
                "a particle belongs to zone {z}, but the case has {nz} zones"
            )));
        }
        let per_zone = [
            state.zone_velocity.len(),
            state.zone_conditions.len(),
            state.budgets.len(),
        ];
        if per_zone.iter().any(|&len| len != nz) {
            return Err(invalid(format!(
                "it holds {per_zone:?} zone velocities, conditions and budgets; the case has {nz} zones"
            )));
        }
        // A checkpoint written before the walls' initial densities were kept has scales
        // but no densities: the plain kernel sum needs only the scales.
        if (settings.wall_density == WallDensity::FluidReferenced || settings.wall_proximity > 0.0)
            && state.wall_density0.len() != state.wall_density_scale.len()
        {
            return Err(invalid(format!(
                "it holds {} wall densities of the initial layout for {} wall particles, and \
                 physics.wall_density = \"fluid_referenced\" (or physics.wall_proximity above \
                 0) needs every one: restart with the \"kernel_sum\" wall density it was run \
                 with",
                state.wall_density0.len(),
                state.wall_density_scale.len()
            )));
        }
        for (zone, values) in zones.iter_mut().zip(&state.zone_conditions) {
            zone.condition
                .restore_evolving_state(values)
                .map_err(|msg| invalid(format!("zone '{}': {msg}", zone.name)))?;
        }
        if !(state.time.is_finite() && state.next_step.dt > 0.0) {
            return Err(invalid(format!(
                "time {} and next time step {} must be finite and positive",
                state.time, state.next_step.dt
            )));
        }
        let has_walls = state
            .particles
            .kind
            .contains(&crate::particles::ParticleKind::Wall);
        Ok(Self {
            has_walls,
            particles: state.particles,
            settings,
            sbox,
            search: NeighborSearch::new(),
            neighbors: NeighborList::default(),
            correction: Default::default(),
            factors: Default::default(),
            radii: Vec::new(),
            previous_rates: Vec::new(),
            rates: Vec::new(),
            area: Vec::new(),
            area_slope: Vec::new(),
            zones,
            wall_density_scale: state.wall_density_scale.into_iter().collect(),
            wall_density0: state.wall_density0.into_iter().collect(),
            wall_mirror_offset: state.wall_mirror_offset.into_iter().collect(),
            wall_viscous_velocity: Vec::new(),
            wall_force_gauge: state.wall_force_gauge,
            wall_force: state.wall_force,
            wall_particle_forces: Vec::new(),
            wall_impulse: state.wall_impulse,
            zone_velocity: state.zone_velocity,
            membership: state.membership,
            budgets: state.budgets,
            time: state.time,
            step_count: state.step_count,
            next_step: state.next_step,
            max_particles: state.max_particles,
            pass_times: super::PassTimes::default(),
            collapse_warning: None,
            watch: super::TimeStepWatch::default(),
            warnings: Vec::new(),
        })
    }
}
