//! The checks after each step: every state finite and positive, fluid inside the domain box,
//! the particle count under its limit, and the initial particles valid. A failure names the
//! particles and the likely cause.

use throughflow_neighbors::NeighborList;

use super::{Simulation, MAX_REPORTED_PARTICLES};
use crate::error::{ParticleReport, SimError};
use crate::particles::{ParticleKind, Particles};

/// A fluid particle this many times denser (or thinner) than the median of its fluid
/// neighbours is a local blow-up of the fluid itself. Smooth flows stay far below it: a
/// shock spreads its jump over a few smoothing lengths, so neighbours differ by much less.
const LOCAL_DENSITY_BLOW_UP: f64 = 3.0;

/// The fluid particle whose density departs most, by ratio either way, from the median
/// density of its fluid neighbours in `neighbors`, with its density over that median; None
/// without any fluid particle that has a fluid neighbour. The median, not the mean, so that
/// a few blown-up neighbours do not make a sound particle beside them the finding. Only
/// called once a step has failed, or the time step collapsed (time_step_watch.rs).
pub(super) fn most_extreme_fluid_density<const D: usize>(
    p: &Particles<D>,
    neighbors: &NeighborList,
) -> Option<(usize, f64)> {
    let mut worst: Option<(usize, f64)> = None;
    let mut around = Vec::new();
    for i in 0..p.len().min(neighbors.len()) {
        if p.kind[i] != ParticleKind::Fluid || !(p.rho[i] > 0.0 && p.rho[i].is_finite()) {
            continue;
        }
        around.clear();
        around.extend(
            neighbors
                .neighbors(i)
                .iter()
                .map(|&j| j as usize)
                .filter(|&j| p.kind[j] == ParticleKind::Fluid)
                .map(|j| p.rho[j])
                .filter(|rho| *rho > 0.0 && rho.is_finite()),
        );
        if around.is_empty() {
            continue;
        }
        let middle = around.len() / 2;
        let (_, median, _) = around.select_nth_unstable_by(middle, f64::total_cmp);
        let over_median = p.rho[i] / *median;
        if worst.is_none_or(|(_, r)| departure(over_median) > departure(r)) {
            worst = Some((i, over_median));
        }
    }
    worst
}

/// How far a ratio is from 1, either way (2 for both 2 and 1/2).
fn departure(ratio: f64) -> f64 {
    ratio.max(1.0 / ratio)
}

impl<const D: usize> Simulation<D> {
    /// Births took the store above `max_particles`: an error that says what to check.
    pub(super) fn check_particle_count(&self) -> Result<(), SimError> {
        match self.max_particles {
            Some(max) if self.particles.len() > max => Err(SimError::TooManyParticles {
                count: self.particles.len(),
                max,
                step: self.step_count,
                time: self.time,
            }),
            _ => Ok(()),
        }
    }

    /// A fluid particle outside the domain box on a non-periodic axis (one with hi > lo) left
    /// other than through a zone: an error naming it. (Zone particles live outside the box.)
    pub(super) fn check_bounds(&self) -> Result<(), SimError> {
        let p = &self.particles;
        let sbox = &self.sbox;
        let bounded: Vec<usize> = (0..D)
            .filter(|&k| !sbox.periodic[k] && sbox.hi[k] > sbox.lo[k])
            .collect();
        if bounded.is_empty() {
            return Ok(());
        }
        let mut bad = Vec::new();
        for i in 0..p.len() {
            if p.kind[i] != ParticleKind::Fluid {
                continue;
            }
            for &k in &bounded {
                let x = p.x[i][k];
                if (x < sbox.lo[k] || x > sbox.hi[k]) && bad.len() < MAX_REPORTED_PARTICLES {
                    bad.push(ParticleReport::of(
                        p,
                        i,
                        "coordinate outside the domain box",
                        x,
                    ));
                    break;
                }
            }
        }
        if bad.is_empty() {
            return Ok(());
        }
        Err(SimError::NonPhysical {
            step: self.step_count,
            time: self.time,
            particles: bad,
            hint: "a fluid particle left the domain box where there is no zone: put an inflow or outflow zone (or a wall) on that side, or enlarge the domain".to_string(),
        })
    }

    /// Stop within one step when anything is non-finite or density/energy non-positive.
    pub(super) fn check_state(&self) -> Result<(), SimError> {
        let p = &self.particles;
        let mut bad = Vec::new();
        let mut hint = "";
        for i in 0..p.len() {
            let finding = if !p.x[i].iter().all(|v| v.is_finite()) {
                Some(("position", f64::NAN))
            } else if !p.v[i].iter().all(|v| v.is_finite()) {
                Some(("velocity", f64::NAN))
            } else if !(p.rho[i].is_finite() && p.rho[i] > 0.0) {
                Some(("density", p.rho[i]))
            } else if !(p.e[i].is_finite() && p.e[i] >= 0.0) {
                Some(("internal energy", p.e[i]))
            } else {
                None
            };
            if let Some((quantity, value)) = finding {
                let in_zone = matches!(p.kind[i], ParticleKind::Inflow | ParticleKind::Outflow);
                if bad.is_empty() && in_zone {
                    // A zone particle's state is set by its condition, not by the rates.
                    hint = "a zone particle's state comes from its zone's condition, extrapolated from the fluid next to the face: check that the condition's reference values match the flow there, and that the fluid next to the face is not much coarser than the zone particles (with h/dx of at least ~1.3 they see enough of it)";
                } else if bad.is_empty() {
                    hint = match quantity {
                        "internal energy" => "a strong expansion or too little artificial viscosity at a shock; reduce time_step.cfl or raise physics.artificial_viscosity",
                        "density" => "particles pulled apart (tensile instability or a void) or a time step too large; reduce time_step.cfl, switch on physics.repulsion, or refine",
                        _ => "the time step is too large for the forces; reduce time_step.cfl and time_step.force",
                    };
                }
                if bad.len() < MAX_REPORTED_PARTICLES {
                    bad.push(ParticleReport::of(p, i, quantity, value));
                }
            }
        }
        if bad.is_empty() {
            return Ok(());
        }
        let mut hint = hint.to_string();
        let first_in_zone = p.kind[bad[0].index] != ParticleKind::Fluid;
        if let Some((i, over_median)) = most_extreme_fluid_density(p, &self.neighbors)
            .filter(|&(_, r)| first_in_zone && departure(r) > LOCAL_DENSITY_BLOW_UP)
        {
            // A zone particle takes its state from the fluid next to its face, so a fluid
            // that blew up anywhere upstream of it fails there first (the 32 D Re = 100 run
            // of validation/cylinder_re100 failed at its outflow zone with rho = 55 in the
            // wake 1.4 D upstream). Name the fluid particle, not only the zone's.
            let (ratio, denser) = if over_median > 1.0 {
                (over_median, "denser")
            } else {
                (1.0 / over_median, "thinner")
            };
            hint = format!(
                "the fluid failed first: fluid particle id {} at {:?} is {ratio:.1} times \
                 {denser} than the median of its fluid neighbours, and the zone particles take \
                 their state from the fluid next to their face. Look at the fluid around it \
                 in the failed state: particles clumped into pairs next to a void are a \
                 particle-distribution instability, which physics.particle_shifting keeps down",
                p.id[i], p.x[i]
            );
            bad.insert(
                0,
                ParticleReport::of(p, i, "density, against its neighbours' median", p.rho[i]),
            );
            bad.truncate(MAX_REPORTED_PARTICLES);
        }
        Err(SimError::NonPhysical {
            step: self.step_count,
            time: self.time,
            particles: bad,
            hint,
        })
    }
}

pub(super) fn validate_particles<const D: usize>(p: &Particles<D>) -> Result<(), SimError> {
    for i in 0..p.len() {
        let finite = p.x[i].iter().chain(p.v[i].iter()).all(|v| v.is_finite());
        if !(finite && p.rho[i] > 0.0 && p.m[i] > 0.0 && p.h[i] > 0.0 && p.e[i] >= 0.0) {
            return Err(SimError::InvalidInput(format!(
                "particle {i} has a non-finite position/velocity or non-positive rho, m, h or negative e \
                 (rho = {}, m = {}, h = {}, e = {}); check the initial condition",
                p.rho[i], p.m[i], p.h[i], p.e[i]
            )));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use throughflow_neighbors::{brute_force_neighbor_list, SearchBox};

    use super::*;
    use crate::particles::ParticleInit;

    /// A 1D row of fluid particles at density 1 + 0.02 x (a smooth gradient) with an
    /// outflow particle at the end, their lists for a support of 6.5 spacings (12 neighbours).
    fn row(n: usize) -> (Particles<1>, NeighborList) {
        let mut p = Particles::new();
        for k in 0..=n {
            p.push(ParticleInit {
                x: [k as f64],
                v: [1.0],
                rho: 1.0 + 0.02 * k as f64,
                e: 1.0,
                m: 1.0,
                h: 3.25,
                kind: if k == n {
                    ParticleKind::Outflow
                } else {
                    ParticleKind::Fluid
                },
            });
        }
        let lists = brute_force_neighbor_list(&SearchBox::open(), &p.x, &vec![6.5; p.len()]);
        (p, lists.unwrap())
    }

    #[test]
    fn the_fluid_particle_farthest_from_its_neighbours_density_is_found() {
        let (mut p, lists) = row(30);
        let (_, smooth) = most_extreme_fluid_density(&p, &lists).unwrap();
        assert!(
            departure(smooth) < 1.1,
            "a smooth gradient departs by {smooth}"
        );
        // A clump of three at 40 times the density: one of them is the finding, not the
        // sound particles beside it (their neighbours' median is the sound fluid's).
        for k in 10..13 {
            p.rho[k] = 40.0;
        }
        let (i, over_median) = most_extreme_fluid_density(&p, &lists).unwrap();
        assert!((10..13).contains(&i), "found particle {i}");
        assert!(over_median > 25.0);
        // A particle at 1/60 of its neighbours' median departs more than the clump.
        p.rho[22] = 0.02;
        let (i, over_median) = most_extreme_fluid_density(&p, &lists).unwrap();
        assert_eq!(i, 22);
        assert!(over_median < 1.0 / LOCAL_DENSITY_BLOW_UP);
        // The zone particle's own density is no finding of the fluid's.
        for k in 10..13 {
            p.rho[k] = 1.0 + 0.02 * k as f64;
        }
        p.rho[22] = 1.44;
        p.rho[30] = 1e3;
        let (_, over_median) = most_extreme_fluid_density(&p, &lists).unwrap();
        assert!(departure(over_median) < 1.1);
    }
}
