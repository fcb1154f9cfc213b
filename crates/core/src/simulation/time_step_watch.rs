//! An early warning of a slow blow-up: the stable time step collapsing.
//!
//! A blow-up that grows over hundreds of steps passes the state checks (checks.rs) until a
//! density or an energy leaves its range, and by then it has wrecked the state of thousands
//! of particles: the 32 D Re = 100 run of validation/cylinder_re100 failed 300 steps after a
//! clump beside a void in its wake began to grow, with 1,462 fluid particles over 1.5 times
//! the free stream's density. A sign any blow-up gives before that is the stable step
//! falling several-fold within tens of steps, while a sound run's step drifts by a few per
//! cent over hundreds. So the watch compares each stable step with the largest of the last
//! `WINDOW_STEPS`, and warns when it falls below 1 / `collapse_warning` of it. (On that run
//! the step held until late: the warning came 45 steps before the failure. The clumped
//! pairs of distribution.rs showed its kind of trouble from t = 10 on.) The
//! warning names the particle whose bound set the step and the fluid particle farthest from
//! its neighbours' median density; `advance` returns after the step that raised it, so the
//! caller can keep that state, in which the blow-up is still small enough to locate.
//!
//! The watch is not state: a checkpoint does not hold it, and a restored run compares only
//! once it has seen `2 WINDOW_STEPS` steps again. It never changes the trajectory.

use std::collections::VecDeque;

use super::checks::most_extreme_fluid_density;
use super::Simulation;
use crate::error::ParticleReport;

/// The steps over which the largest stable step is the reference: short enough that a
/// several-fold fall within a few tens of steps stands out against it. The watch compares
/// from the `2 WINDOW_STEPS`-th step it sees on, so that the reference never holds the
/// first steps of a run, whose step comes from the initial state before any force acts.
pub const WINDOW_STEPS: usize = 100;

/// The stable steps of the last `WINDOW_STEPS` steps, and the state of the last warning.
#[derive(Clone, Debug, Default)]
pub struct TimeStepWatch {
    recent: VecDeque<f64>,
    /// The steps observed.
    seen: usize,
    /// Until this step count, only a step below `floor` warns again: one collapse gives one
    /// warning, and a deeper one another.
    quiet_until: u64,
    floor: f64,
}

impl TimeStepWatch {
    /// Record the stable step `dt` after step `step`. Returns the largest step of the window
    /// before it when `dt` is below 1 / `factor` of that and the warning is due.
    pub fn observe(&mut self, step: u64, dt: f64, factor: f64) -> Option<f64> {
        let largest = self.recent.iter().copied().fold(0.0, f64::max);
        if self.recent.len() == WINDOW_STEPS {
            self.recent.pop_front();
        }
        self.recent.push_back(dt);
        self.seen += 1;
        // Written so that a NaN step (caught by the state checks) never warns.
        let collapsed = self.seen > 2 * WINDOW_STEPS && dt * factor < largest;
        let due = step >= self.quiet_until || dt < self.floor;
        if !(collapsed && due) {
            return None;
        }
        self.quiet_until = step + WINDOW_STEPS as u64;
        self.floor = dt / factor;
        Some(largest)
    }
}

/// A collapse of the stable time step, and where to look.
#[derive(Clone, Debug, PartialEq)]
pub struct TimeStepCollapse {
    pub step: u64,
    pub time: f64,
    /// The stable step after `step`.
    pub dt: f64,
    /// The largest stable step of the `WINDOW_STEPS` steps before it.
    pub largest_recent: f64,
    pub limiter: &'static str,
    /// The particle whose bound set `dt` (value: its bound, dt).
    pub setter: Option<ParticleReport>,
    /// The fluid particle whose density departs most from its fluid neighbours' median
    /// (value: its density over that median).
    pub density_outlier: Option<ParticleReport>,
}

impl std::fmt::Display for TimeStepCollapse {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "the stable time step fell {:.2}-fold within {} steps, to {:.3e} at step {}, t = {:.6e}; it is set by the {} bound",
            self.largest_recent / self.dt,
            WINDOW_STEPS,
            self.dt,
            self.step,
            self.time,
            self.limiter
        )?;
        if let Some(p) = &self.setter {
            write!(
                f,
                " of particle id {} ({}) at {:?}",
                p.id, p.kind, p.position
            )?;
        }
        if let Some(p) = &self.density_outlier {
            write!(
                f,
                "; the fluid particle farthest from its neighbours' median density is id {} at {:?}, at {:.3} of that median",
                p.id, p.position, p.value
            )?;
        }
        write!(
            f,
            ". A blow-up that grows over many steps starts this way; if the run fails later, this state shows where it began"
        )
    }
}

impl<const D: usize> Simulation<D> {
    /// The warning for a collapse of the stable step, from the state at the end of a step.
    pub(super) fn time_step_collapse(&self, largest_recent: f64) -> TimeStepCollapse {
        let p = &self.particles;
        let limit = self.next_step;
        let setter = limit
            .particle
            .filter(|&i| i < p.len())
            .map(|i| ParticleReport::of(p, i, "stable time step", limit.dt));
        // The step's own lists predate the births and removals of the life cycle, so the
        // outlier is found on lists of the present store (a rare cost: once a warning).
        let density_outlier = self.present_neighbor_lists().and_then(|lists| {
            most_extreme_fluid_density(p, &lists).map(|(i, over_median)| {
                ParticleReport::of(
                    p,
                    i,
                    "density over its fluid neighbours' median",
                    over_median,
                )
            })
        });
        TimeStepCollapse {
            step: self.step_count,
            time: self.time,
            dt: limit.dt,
            largest_recent,
            limiter: limit.limiter.name(),
            setter,
            density_outlier,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn watch_through(steps: &[f64], factor: f64) -> Vec<(u64, f64)> {
        let mut watch = TimeStepWatch::default();
        steps
            .iter()
            .enumerate()
            .filter_map(|(k, &dt)| {
                let step = k as u64 + 1;
                watch
                    .observe(step, dt, factor)
                    .map(|largest| (step, largest))
            })
            .collect()
    }

    #[test]
    fn a_drifting_step_never_warns() {
        // 30% down and up again over a few hundred steps, as a sound run's step moves.
        let steps: Vec<f64> = (0..1000)
            .map(|k| 1e-3 * (1.0 + 0.3 * (k as f64 / 150.0).sin()))
            .collect();
        assert!(watch_through(&steps, 4.0).is_empty());
    }

    #[test]
    fn the_first_steps_of_a_run_are_never_the_reference() {
        // A first step ten times the next ones (no forces yet) is no collapse.
        let mut steps = vec![1e-2];
        steps.extend(std::iter::repeat_n(1e-3, 300));
        assert!(watch_through(&steps, 4.0).is_empty());
    }

    #[test]
    fn a_collapse_warns_once_and_a_deeper_one_again() {
        let mut steps = vec![2e-3; 250];
        // 2e-3 to 3e-4 over 25 steps (the 32 D wake's), then on down to 1e-5.
        steps.extend((1..=25).map(|k| 2e-3 * (0.15f64).powf(k as f64 / 25.0)));
        steps.extend(std::iter::repeat_n(3e-4, 20));
        steps.extend(std::iter::repeat_n(1e-5, 5));
        let warnings = watch_through(&steps, 4.0);
        assert_eq!(warnings.len(), 2, "{warnings:?}");
        let (first, largest) = warnings[0];
        // 2e-3 * 0.15^(k/25) < 5e-4 first at k = 19: step 250 + 19.
        assert_eq!(first, 269);
        assert_eq!(largest, 2e-3);
        assert_eq!(warnings[1].0, 296, "the fall to 1e-5 is a further collapse");
    }

    #[test]
    fn a_step_that_stays_down_is_the_new_normal_after_a_window() {
        let mut steps = vec![1e-3; 220];
        steps.extend(std::iter::repeat_n(1e-4, 400));
        let warnings = watch_through(&steps, 4.0);
        assert_eq!(warnings.len(), 1, "{warnings:?}");
    }

    #[test]
    fn a_nan_step_does_not_warn() {
        let mut steps = vec![1e-3; 220];
        steps.push(f64::NAN);
        assert!(watch_through(&steps, 4.0).is_empty());
    }
}
