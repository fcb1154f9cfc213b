//! The life cycle of zone particles, applied after every step (paper section 4).
//!
//! - An inflow particle that crosses its zone's face becomes fluid, and a new inflow
//!   particle is born one zone length upstream at the same transverse position, with a copy
//!   of its state (the condition resets it at the next evaluation).
//! - A fluid particle that crosses an outflow face becomes an outflow particle; it still
//!   solves the equations and is removed when it passes the far end of the zone, or
//!   earlier, once it is beyond the fluid's reach by two neighbour hops (below).
//! - Reverse flow across an outflow face: an outflow particle that moves back into the
//!   domain becomes fluid again and the crossing is booked as negative outflow.
//! - Reverse flow across an inflow face (a pressure wave can push the first fluid particles
//!   back for a moment): the fluid particle becomes an inflow particle again, booked as
//!   negative inflow, and the birth its first crossing caused is undone: the zone's youngest
//!   particle (farthest upstream, out of the fluid's reach) is removed and counted in
//!   `particles_removed`. The zone keeps its count and spacing; the mass budget stays exact
//!   (zone particles are not domain mass).
//! - An outflow zone is as long as its coarsest particles' support. In a zone whose rows
//!   are graded (the Re = 100 cylinder: h from 0.11 D at the centreline to 0.44 D at the
//!   sides) the fine particles in its far part are neither neighbours of the fluid nor
//!   neighbours of the zone particles that are, so nothing in the domain depends on them.
//!   Their state is not held: the condition resets only density, normal velocity and
//!   pressure, and with that the pair forces between them move them across the flow with
//!   nothing to push back (the 32 D run carried them at 2-3.7 U, and they set the time
//!   step 10% below the fluid's). Such a particle is removed where it is, as one that
//!   passed the far end would be. Two hops, not one: the tangential velocity (and with a
//!   prescribed outflow the whole velocity and energy) of a zone particle the fluid sees
//!   is its own evolution, which reads its neighbours. In a zone of uniform h the
//!   particles two hops away lie beyond the zone's end already, so this removes nothing.
//! - Anything else that would make a particle vanish is an error naming the particle: an
//!   inflow particle leaving its zone upstream.

use crate::boundary::budget::ZoneBudget;
use crate::boundary::extrapolate::has_fluid_neighbor;
use crate::boundary::zone::{Zone, ZoneKind};
use crate::error::{ParticleReport, SimError};
use crate::particles::{ParticleInit, ParticleKind, Particles};
use rayon::prelude::*;
use throughflow_neighbors::NeighborList;

/// Zone membership of each particle: `Some(zone index)` for zone particles.
pub type Membership = Vec<Option<u16>>;

/// Assign the initial particles to zones by position; their kind becomes the zone's.
pub fn classify<const D: usize>(
    particles: &mut Particles<D>,
    zones: &[Zone<D>],
    membership: &mut Membership,
) {
    membership.clear();
    membership.resize(particles.len(), None);
    for i in 0..particles.len() {
        if particles.kind[i] == ParticleKind::Wall {
            continue;
        }
        for (z, zone) in zones.iter().enumerate() {
            if zone.contains(&particles.x[i]) {
                membership[i] = Some(z as u16);
                if zone.kind == ZoneKind::Inflow {
                    particles.lattice_volume[i] = particles.m[i] / particles.rho[i];
                }
                particles.kind[i] = match zone.kind {
                    ZoneKind::Inflow => ParticleKind::Inflow,
                    ZoneKind::Outflow => ParticleKind::Outflow,
                };
                break;
            }
        }
    }
}

/// For every particle, whether it is an outflow particle that no fluid particle reaches in
/// two neighbour hops: neither it nor any of its neighbours has a fluid neighbour.
pub fn outflow_beyond_reach<const D: usize>(
    particles: &Particles<D>,
    neighbors: &NeighborList,
) -> Vec<bool> {
    let kind = &particles.kind;
    let is_outflow = |i: usize| kind[i] == ParticleKind::Outflow;
    let one_hop: Vec<bool> = (0..particles.len())
        .into_par_iter()
        .map(|i| is_outflow(i) && has_fluid_neighbor(particles, neighbors, i))
        .collect();
    (0..particles.len())
        .into_par_iter()
        .map(|i| {
            is_outflow(i)
                && !one_hop[i]
                && !neighbors.neighbors(i).iter().any(|&b| {
                    let b = b as usize;
                    kind[b] == ParticleKind::Fluid || one_hop[b]
                })
        })
        .collect()
}

/// Apply every transition after a step. Returns an error (and changes nothing) when a
/// particle would leave in a way that is not allowed. `beyond_reach` is
/// `outflow_beyond_reach` of the step's neighbour lists (empty: none is).
pub fn apply<const D: usize>(
    particles: &mut Particles<D>,
    zones: &[Zone<D>],
    membership: &mut Membership,
    budgets: &mut [ZoneBudget],
    beyond_reach: &[bool],
    step: u64,
    time: f64,
) -> Result<(), SimError> {
    let n = particles.len();
    let mut bad = Vec::new();
    let mut to_fluid = Vec::new();
    let mut to_outflow: Vec<(usize, u16)> = Vec::new();
    let mut to_inflow: Vec<(usize, u16)> = Vec::new();
    let mut remove = Vec::new();
    for i in 0..n {
        match (particles.kind[i], membership[i]) {
            (ParticleKind::Inflow, Some(z)) => {
                let zone = &zones[z as usize];
                let s = zone.signed_distance(&particles.x[i]);
                if s >= 0.0 {
                    to_fluid.push(i);
                } else if s < -zone.length {
                    bad.push(ParticleReport::of(
                        particles,
                        i,
                        "distance upstream of the inflow face",
                        s,
                    ));
                }
            }
            (ParticleKind::Outflow, Some(z)) => {
                let zone = &zones[z as usize];
                let s = zone.signed_distance(&particles.x[i]);
                let unreached = beyond_reach.get(i).copied().unwrap_or(false);
                if s < -zone.length || (s < 0.0 && unreached) {
                    remove.push(i);
                } else if s >= 0.0 {
                    to_fluid.push(i);
                }
            }
            (ParticleKind::Fluid, _) => {
                for (z, zone) in zones.iter().enumerate() {
                    let s = zone.signed_distance(&particles.x[i]);
                    if s < 0.0 {
                        if s < -zone.length {
                            bad.push(ParticleReport::of(
                                particles,
                                i,
                                "distance beyond the far end of a zone",
                                s,
                            ));
                        } else {
                            match zone.kind {
                                ZoneKind::Outflow => to_outflow.push((i, z as u16)),
                                ZoneKind::Inflow => to_inflow.push((i, z as u16)),
                            }
                        }
                        break;
                    }
                }
            }
            _ => {}
        }
    }
    if !bad.is_empty() {
        return Err(SimError::NonPhysical {
            step,
            time,
            particles: bad,
            hint: "a particle would leave the simulation other than through an outflow zone: the flow reversed at an inflow, or the time step is too large for the zone length; check the inflow velocity, lengthen the zone or reduce time_step.cfl".to_string(),
        });
    }
    for &i in &to_fluid {
        let z = membership[i].expect("zone particle") as usize;
        match particles.kind[i] {
            ParticleKind::Inflow => {
                let zone = &zones[z];
                budgets[z].mass_through_face += particles.m[i];
                budgets[z].particles_through_face += 1;
                let mut x = particles.x[i];
                for k in 0..D {
                    x[k] -= zone.length * zone.normal[k];
                }
                particles.push(ParticleInit {
                    x,
                    v: particles.v[i],
                    rho: particles.rho[i],
                    e: particles.e[i],
                    m: particles.m[i],
                    h: particles.h[i],
                    kind: ParticleKind::Inflow,
                });
                let born = particles.len() - 1;
                particles.p[born] = particles.p[i];
                particles.c[born] = particles.c[i];
                particles.alpha[born] = particles.alpha[i];
                particles.lattice_volume[born] = particles.lattice_volume[i];
                membership.push(Some(z as u16));
                budgets[z].particles_born += 1;
            }
            _ => {
                // Reverse flow back through an outflow face.
                budgets[z].mass_through_face -= particles.m[i];
                budgets[z].particles_through_face -= 1;
            }
        }
        particles.kind[i] = ParticleKind::Fluid;
        membership[i] = None;
    }
    for &(i, z) in &to_outflow {
        particles.kind[i] = ParticleKind::Outflow;
        membership[i] = Some(z);
        budgets[z as usize].mass_through_face += particles.m[i];
        budgets[z as usize].particles_through_face += 1;
    }
    for &(i, z) in &to_inflow {
        particles.kind[i] = ParticleKind::Inflow;
        membership[i] = Some(z);
        budgets[z as usize].mass_through_face -= particles.m[i];
        budgets[z as usize].particles_through_face -= 1;
        // Undo the birth this particle caused when it first crossed: the youngest particle
        // of the zone (farthest upstream, beyond the reach of the fluid) goes, so the zone
        // keeps its particle count and spacing.
        let youngest = (0..particles.len())
            .filter(|&j| j != i && membership[j] == Some(z) && !remove.contains(&j))
            .max_by_key(|&j| particles.id[j]);
        if let Some(j) = youngest {
            remove.push(j);
        }
    }
    for &i in &remove {
        let z = membership[i].expect("zone particle") as usize;
        budgets[z].particles_removed += 1;
    }
    // Remove in descending index order; membership moves exactly like the particles.
    remove.sort_unstable_by(|a, b| b.cmp(a));
    for &i in &remove {
        particles.swap_remove(i);
        membership.swap_remove(i);
    }
    Ok(())
}
