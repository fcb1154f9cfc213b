//! Adaptive time step from three criteria over the evolving particles:
//! CFL dt <= C_cfl h / (c + |u|), viscous dt <= C_visc h^2 / nu (or h^2 / chi, the heat
//! conduction's diffusivity, when that is larger), force dt <= C_f sqrt(h / |a|).
//!
//! The viscous bound is set by the integrator, not by the corrected gradient: the next step
//! reuses the rates of the predicted state, so for a rate y' = lambda y the step is stable
//! only for -1 <= lambda dt <= 0 (half of Heun's interval). The largest eigenvalue of the
//! eq. 7 operator is ~14 nu/h^2 at h = 2 dx (~16 at h = 1.3 dx), hence C_visc <= 1/16;
//! 0.125 lets the grid-scale longitudinal mode (k dx ~ 2) grow by ~2x a step.

use rayon::prelude::*;

use crate::particles::Particles;
use crate::settings::PhysicsSettings;
use crate::vector::norm;

/// Which criterion set the step.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Limiter {
    Cfl,
    Viscous,
    Force,
    Maximum,
}

impl Limiter {
    pub const ALL: [Limiter; 4] = [
        Limiter::Cfl,
        Limiter::Viscous,
        Limiter::Force,
        Limiter::Maximum,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Limiter::Cfl => "CFL (h / (c + |u|))",
            Limiter::Viscous => "viscous (h^2 / nu)",
            Limiter::Force => "force (sqrt(h / |a|))",
            Limiter::Maximum => "time_step.dt_max",
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TimeStepLimit {
    pub dt: f64,
    pub limiter: Limiter,
    /// The index of the particle whose bound it is (None for the `dt_max` cap, or when not
    /// known, as after a restore).
    pub particle: Option<usize>,
}

fn smaller(a: TimeStepLimit, b: TimeStepLimit) -> TimeStepLimit {
    // Exact minimum with a tie-break on the limiter and then the particle, so the result is
    // independent of the order in which rayon combines partial results. NaN loses to any
    // number and is caught by the blow-up check separately.
    let key = |l: &TimeStepLimit| (l.limiter, l.particle);
    match a.dt.total_cmp(&b.dt) {
        std::cmp::Ordering::Less => a,
        std::cmp::Ordering::Greater => b,
        std::cmp::Ordering::Equal => {
            if key(&a) <= key(&b) {
                a
            } else {
                b
            }
        }
    }
}

/// The largest stable step for the current state and rates.
pub fn stable_time_step<const D: usize>(
    particles: &Particles<D>,
    settings: &PhysicsSettings,
) -> TimeStepLimit {
    let ts = settings.time_step;
    let cap = TimeStepLimit {
        dt: ts.dt_max,
        limiter: Limiter::Maximum,
        particle: None,
    };
    (0..particles.len())
        .into_par_iter()
        .filter(|&i| particles.kind[i].evolves())
        .map(|i| {
            let h = particles.h[i];
            let speed = particles.c[i] + norm(&particles.v[i]);
            let mut best = cap;
            if speed > 0.0 {
                best = smaller(
                    best,
                    TimeStepLimit {
                        dt: ts.cfl * h / speed,
                        limiter: Limiter::Cfl,
                        particle: Some(i),
                    },
                );
            }
            // Heat conduction is a diffusion like the viscosity's, with the diffusivity
            // K / rho in place of nu (2 nu for air); the larger of the two sets the bound.
            let diffusion = settings
                .physical_viscosity
                .map_or(0.0, |v| v.mu)
                .max(settings.heat_conduction.map_or(0.0, |c| c.conductivity));
            if diffusion > 0.0 {
                let nu = diffusion / particles.rho[i];
                best = smaller(
                    best,
                    TimeStepLimit {
                        dt: ts.viscous * h * h / nu,
                        limiter: Limiter::Viscous,
                        particle: Some(i),
                    },
                );
            }
            let accel = norm(&particles.dv[i]);
            if accel > 0.0 {
                best = smaller(
                    best,
                    TimeStepLimit {
                        dt: ts.force * (h / accel).sqrt(),
                        limiter: Limiter::Force,
                        particle: Some(i),
                    },
                );
            }
            best
        })
        .reduce(|| cap, smaller)
}
