//! Wall-clock seconds spent in each pass of the step, summed since the simulation was built
//! (or restored): where a run's time goes, without a profiler. Two clock reads per pass per
//! step (tens of nanoseconds against milliseconds per step) and not part of the state, so a
//! checkpoint does not carry them and results do not depend on them.

use std::time::Instant;

/// The passes of one step, in the order the step makes them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Pass {
    /// Re-sorting the store into cell order (every `reorder::INTERVAL_STEPS` steps).
    Reorder,
    /// Drift, predict, correct; periodic wrap, smoothing lengths, equation of state.
    Integrate,
    NeighborSearch,
    /// The zone conditions (inlet and outlet states).
    ZoneConditions,
    /// The wall particles' extrapolated states and kernel-sum densities.
    WallStates,
    /// The per-particle factors, the Bonet-Lok correction and the rates (one fused pass).
    Rates,
    /// The force on each wall particle.
    WallForce,
    ParticleShifting,
    /// Inflow births, outflow removals, the outflows' relaxation.
    LifeCycle,
    /// The state and bound checks and the next time step.
    ChecksAndTimeStep,
}

impl Pass {
    pub const ALL: [Pass; 10] = [
        Pass::Reorder,
        Pass::Integrate,
        Pass::NeighborSearch,
        Pass::ZoneConditions,
        Pass::WallStates,
        Pass::Rates,
        Pass::WallForce,
        Pass::ParticleShifting,
        Pass::LifeCycle,
        Pass::ChecksAndTimeStep,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Pass::Reorder => "reorder",
            Pass::Integrate => "integrate",
            Pass::NeighborSearch => "neighbor_search",
            Pass::ZoneConditions => "zone_conditions",
            Pass::WallStates => "wall_states",
            Pass::Rates => "rates",
            Pass::WallForce => "wall_force",
            Pass::ParticleShifting => "particle_shifting",
            Pass::LifeCycle => "life_cycle",
            Pass::ChecksAndTimeStep => "checks_and_time_step",
        }
    }

    fn index(self) -> usize {
        Pass::ALL
            .iter()
            .position(|&p| p == self)
            .expect("every pass is in Pass::ALL")
    }
}

/// Seconds per pass.
#[derive(Clone, Debug, Default)]
pub struct PassTimes {
    seconds: [f64; Pass::ALL.len()],
}

impl PassTimes {
    /// Book the time since `start` to `pass`; returns now, the start of the next pass.
    pub fn book(&mut self, pass: Pass, start: Instant) -> Instant {
        let now = Instant::now();
        self.seconds[pass.index()] += now.duration_since(start).as_secs_f64();
        now
    }

    pub fn seconds(&self, pass: Pass) -> f64 {
        self.seconds[pass.index()]
    }

    /// (name, seconds) for every pass, in step order.
    pub fn table(&self) -> Vec<(&'static str, f64)> {
        Pass::ALL
            .iter()
            .map(|&p| (p.name(), self.seconds(p)))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn booking_adds_to_its_own_pass_only() {
        let mut times = PassTimes::default();
        let start = Instant::now();
        std::thread::sleep(std::time::Duration::from_millis(2));
        let next = times.book(Pass::Rates, start);
        times.book(Pass::Rates, next);
        assert!(times.seconds(Pass::Rates) >= 0.002);
        for pass in Pass::ALL.into_iter().filter(|&p| p != Pass::Rates) {
            assert_eq!(times.seconds(pass), 0.0, "{}", pass.name());
        }
        let names: Vec<_> = times.table().into_iter().map(|(n, _)| n).collect();
        assert_eq!(names.len(), Pass::ALL.len());
        assert_eq!(names[5], "rates");
    }
}
