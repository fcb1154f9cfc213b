//! The checks after each step: every state finite and positive, fluid inside the domain box,
//! the particle count under its limit, and the initial particles valid. A failure names the
//! particles and the likely cause.

use super::{Simulation, MAX_REPORTED_PARTICLES};
use crate::error::{ParticleReport, SimError};
use crate::particles::{ParticleKind, Particles};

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
            Ok(())
        } else {
            Err(SimError::NonPhysical {
                step: self.step_count,
                time: self.time,
                particles: bad,
                hint: hint.to_string(),
            })
        }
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
