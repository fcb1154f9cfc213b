//! What a caller sets on a running simulation from outside the physics: the wall force's
//! gauge, the wall particles' mirror points, and velocity changes a set-up makes between
//! steps (a shedding trigger).

use super::Simulation;
use crate::error::SimError;
use crate::particles::ParticleKind;

impl<const D: usize> Simulation<D> {
    /// Measure the wall force's pressure part from `gauge` (the free-stream pressure of a
    /// body in a stream) from the next evaluation on; 0 (the default) is the absolute.
    pub fn set_wall_force_gauge(&mut self, gauge: f64) -> Result<(), SimError> {
        if !gauge.is_finite() {
            return Err(SimError::InvalidInput(format!(
                "the wall-force gauge pressure must be finite, not {gauge}"
            )));
        }
        self.wall_force_gauge = gauge;
        Ok(())
    }
    /// Give wall particles their mirror points in the body's surface: `offsets[i]` is
    /// x_m - x_i for particle i in the current order (ignored for other kinds). The viscous
    /// terms then see the fluid velocity reflected about the surface (boundary/wall.rs).
    pub fn set_wall_mirror_offsets(&mut self, offsets: &[[f64; D]]) -> Result<(), SimError> {
        one_row_per_particle("wall mirror offsets", offsets.len(), self.particles.len())?;
        let p = &self.particles;
        for (i, offset) in offsets.iter().enumerate() {
            if p.kind[i] == ParticleKind::Wall {
                if !offset.iter().all(|v| v.is_finite()) {
                    return Err(SimError::InvalidInput(format!(
                        "wall mirror offset of particle {i} is not finite"
                    )));
                }
                self.wall_mirror_offset.insert(p.id[i], *offset);
            }
        }
        Ok(())
    }
    /// Stop with `TooManyParticles` when births take the store above `max` particles (None
    /// lifts the limit). An error now if the store already holds more.
    /// Watch the stable step and warn when it falls below 1 / `factor` of its largest value
    /// over the last steps (time_step_watch.rs); None: no watch. An error unless the factor
    /// is finite and above 1.
    pub fn set_collapse_warning(&mut self, factor: Option<f64>) -> Result<(), SimError> {
        if let Some(f) = factor {
            if !(f > 1.0 && f.is_finite()) {
                return Err(SimError::InvalidInput(format!(
                    "collapse_warning = {f}: the factor must be finite and above 1 (or none \
                     for no warning)"
                )));
            }
        }
        self.collapse_warning = factor;
        Ok(())
    }

    /// Add `dv[i]` to the velocity of particle i (in the store's current order, as
    /// `particles()` gives it) where i is a fluid particle; other rows must be zero. A
    /// set-up's perturbation in the middle of a run (a shedding trigger) goes through here.
    pub fn add_fluid_velocity(&mut self, dv: &[[f64; D]]) -> Result<(), SimError> {
        one_row_per_particle("velocity change", dv.len(), self.particles.len())?;
        let p = &mut self.particles;
        for (i, change) in dv.iter().enumerate() {
            if !change.iter().all(|v| v.is_finite()) {
                return Err(SimError::InvalidInput(format!(
                    "velocity change of particle {i} is not finite"
                )));
            }
            if p.kind[i] != ParticleKind::Fluid && change.iter().any(|&v| v != 0.0) {
                return Err(SimError::InvalidInput(format!(
                    "velocity change of particle {i}: only fluid particles can be given one \
                     (it is a {:?} particle)",
                    p.kind[i]
                )));
            }
        }
        for (v, change) in p.v.iter_mut().zip(dv) {
            for k in 0..D {
                v[k] += change[k];
            }
        }
        Ok(())
    }
}

/// A per-particle input must have one row for each particle, in the current order.
fn one_row_per_particle(what: &str, rows: usize, particles: usize) -> Result<(), SimError> {
    if rows == particles {
        Ok(())
    } else {
        Err(SimError::InvalidInput(format!(
            "{what}: {rows} rows given for {particles} particles"
        )))
    }
}
