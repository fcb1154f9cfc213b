//! A simulation: the particle store, the settings, and the order of one step.
//!
//! One step (kick-drift-kick, see `integrate::leapfrog`):
//! 1. drift positions, predict velocity, density and energy with the rates of the last step;
//! 2. wrap periodic axes, update pressure and sound speed from the equation of state;
//! 3. neighbour search over all particles;
//! 4. the zone conditions and the wall states, then one pass per particle that sums its
//!    Bonet-Lok correction (when on) and its rates over its pairs;
//! 5. correct velocity, density and energy; shift the fluid particles (with particle
//!    shifting); then, by default, the conditions, walls and rates again at the corrected
//!    state, on the same lists;
//! 6. check the state; the life cycle of the zones; the next time step from the rates.
//!
//! The wall-clock time of each pass is booked in `pass_times` (pass_times.rs).

mod checkpoint;
mod checks;
mod conditions;
mod distribution;
mod inputs;
mod pass_times;
mod reorder;
mod time_step_watch;
mod walls;

pub use checkpoint::SimulationState;
pub use distribution::{ParticleDistribution, CLOSE_PAIR_IN_H};
pub use pass_times::{Pass, PassTimes};
use time_step_watch::TimeStepWatch;
pub use time_step_watch::{TimeStepCollapse, WINDOW_STEPS};

use std::collections::HashMap;
use std::time::Instant;

use throughflow_neighbors::{NeighborList, NeighborSearch, SearchBox};

use crate::boundary::conditions::{Condition, ZoneMean};
use crate::boundary::lifecycle::{self, Membership};
use crate::boundary::wall_force::{total_force, wall_particle_forces, WallForce};
use crate::boundary::{Zone, ZoneBudget};

use crate::correction::BonetLok;
use crate::error::SimError;
use crate::integrate::leapfrog::{correct, drift_and_predict};
use crate::integrate::{stable_time_step, TimeStepLimit};
use crate::kernel::support;
use crate::particles::{ParticleKind, Particles};
use crate::physics::particle_factors::ParticleFactors;
use crate::physics::particle_shifting::apply_shifts;
use crate::physics::rates::{compute_corrected_rates_into, compute_rates_into, Rate, RateInputs};
use crate::physics::repulsion::local_spacing;
use crate::settings::{KernelCorrection, PhysicsSettings, SmoothingLength, StepScheme};

/// How many bad particles an error report lists.
const MAX_REPORTED_PARTICLES: usize = 10;

pub struct Simulation<const D: usize> {
    particles: Particles<D>,
    settings: PhysicsSettings,
    sbox: SearchBox<D>,
    search: NeighborSearch<D>,
    neighbors: NeighborList,
    correction: BonetLok<D>,
    /// Per-particle factors of the pair terms, refilled at every evaluation.
    factors: ParticleFactors<D>,
    radii: Vec<f64>,
    previous_rates: Vec<Rate<D>>,
    /// The last evaluation's rates: one vector for every evaluation, so a step allocates
    /// none (see `compute_corrected_rates_into`).
    rates: Vec<Rate<D>>,
    /// Cross-section A and dA/dx at each particle (quasi-1D duct only; empty otherwise).
    area: Vec<f64>,
    area_slope: Vec<f64>,
    zones: Vec<Zone<D>>,
    /// Whether any wall particle exists (walls are never created or removed).
    has_walls: bool,
    /// Each wall particle's density per unit kernel sum, rho_0 / S_0 at its first evaluation
    /// (keyed by id: indices move when other particles are removed). See boundary/wall.rs.
    wall_density_scale: HashMap<u64, f64>,
    /// Each wall particle's density rho_0 at its first evaluation, by id.
    wall_density0: HashMap<u64, f64>,
    /// x_m - x_w: each wall particle's mirror point in the surface, by id (set-up given).
    wall_mirror_offset: HashMap<u64, [f64; D]>,
    /// The mirrored fluid velocity each wall particle shows the viscous terms (len n with
    /// walls, rebuilt at every evaluation; empty without walls).
    wall_viscous_velocity: Vec<[f64; D]>,
    /// The pressure the wall force is measured from (boundary/wall_force.rs).
    wall_force_gauge: f64,
    /// The force on the walls from the last rates evaluation.
    wall_force: WallForce<D>,
    /// Each wall particle's share of it, by id (the surface traction; not checkpointed: the
    /// first step after a restart recomputes it).
    wall_particle_forces: Vec<(u64, WallForce<D>)>,
    /// Its time integral since the start (each step adds dt times the force at its end), so
    /// that the mean force over any interval between two outputs counts every step.
    wall_impulse: WallForce<D>,
    /// The velocity each inflow zone's particles move with: the zone mean of what its
    /// condition set, so the zone translates as a block and keeps its particle spacing.
    zone_velocity: Vec<[f64; D]>,
    membership: Membership,
    budgets: Vec<ZoneBudget>,
    time: f64,
    step_count: u64,
    next_step: TimeStepLimit,
    /// The particle count at which a run stops with `TooManyParticles` (None: no limit).
    max_particles: Option<usize>,
    /// Wall-clock seconds per pass of the steps since construction (not state: not
    /// checkpointed).
    pass_times: PassTimes,
    /// Warn when the stable step falls below 1 / this of its recent largest (None: no
    /// watch; `set_collapse_warning`).
    collapse_warning: Option<f64>,
    /// The stable steps of the last steps, for the collapse warning (not state).
    watch: TimeStepWatch,
    /// Collapse warnings not yet taken by the caller (`take_warnings`).
    warnings: Vec<TimeStepCollapse>,
}

impl<const D: usize> Simulation<D> {
    /// Set up from initial particles without open boundaries.
    pub fn new(
        particles: Particles<D>,
        settings: PhysicsSettings,
        sbox: SearchBox<D>,
    ) -> Result<Self, SimError> {
        Self::with_zones(particles, settings, sbox, Vec::new())
    }

    /// Set up from initial particles and open-boundary zones; particles inside a zone become
    /// that zone's particles. Evaluates the rates of the initial state.
    pub fn with_zones(
        mut particles: Particles<D>,
        settings: PhysicsSettings,
        sbox: SearchBox<D>,
        zones: Vec<Zone<D>>,
    ) -> Result<Self, SimError> {
        settings.validate()?;
        checks::validate_particles(&particles)?;
        if settings.duct.is_some() && D != 1 {
            return Err(SimError::InvalidInput(format!(
                "duct_area is the quasi-one-dimensional model: it needs dimension 1, not {D}"
            )));
        }
        let support = particles.h.iter().fold(0.0_f64, |m, &h| m.max(support(h)));
        for zone in &zones {
            zone.validate(support)?;
        }
        if zones.len() > u16::MAX as usize {
            return Err(SimError::InvalidInput(
                "too many zones (at most 65535)".into(),
            ));
        }
        let mut membership = Membership::new();
        lifecycle::classify(&mut particles, &zones, &mut membership);
        // Every particle starts at the full artificial-viscosity coefficient.
        let alpha = settings.artificial_viscosity.map_or(0.0, |av| av.alpha);
        particles.alpha.iter_mut().for_each(|a| *a = alpha);
        let budgets = vec![ZoneBudget::default(); zones.len()];
        let has_walls = particles.kind.contains(&ParticleKind::Wall);
        let mut sim = Self {
            particles,
            settings,
            sbox,
            search: NeighborSearch::new(),
            neighbors: NeighborList::default(),
            correction: BonetLok::default(),
            factors: ParticleFactors::default(),
            radii: Vec::new(),
            previous_rates: Vec::new(),
            rates: Vec::new(),
            area: Vec::new(),
            area_slope: Vec::new(),
            has_walls,
            wall_density_scale: HashMap::new(),
            wall_density0: HashMap::new(),
            wall_mirror_offset: HashMap::new(),
            wall_viscous_velocity: Vec::new(),
            wall_force_gauge: 0.0,
            wall_force: WallForce::default(),
            wall_particle_forces: Vec::new(),
            wall_impulse: WallForce::default(),
            zone_velocity: vec![[0.0; D]; zones.len()],
            zones,
            membership,
            budgets,
            time: 0.0,
            step_count: 0,
            next_step: TimeStepLimit {
                dt: f64::INFINITY,
                limiter: crate::integrate::time_step::Limiter::Maximum,
                particle: None,
            },
            max_particles: None,
            pass_times: PassTimes::default(),
            collapse_warning: None,
            watch: TimeStepWatch::default(),
            warnings: Vec::new(),
        };
        sim.update_state()?;
        sim.evaluate_rates(true)?;
        sim.store_rates();
        sim.check_state()?;
        sim.next_step = stable_time_step(&sim.particles, &sim.settings);
        // The clock counts the steps only, not this set-up evaluation.
        sim.pass_times = PassTimes::default();
        Ok(sim)
    }

    pub fn particles(&self) -> &Particles<D> {
        &self.particles
    }
    pub fn settings(&self) -> &PhysicsSettings {
        &self.settings
    }
    pub fn search_box(&self) -> &SearchBox<D> {
        &self.sbox
    }
    pub fn neighbors(&self) -> &NeighborList {
        &self.neighbors
    }
    pub fn zones(&self) -> &[Zone<D>] {
        &self.zones
    }
    pub fn budgets(&self) -> &[ZoneBudget] {
        &self.budgets
    }
    /// Zone index of each particle (None for fluid and walls).
    pub fn membership(&self) -> &[Option<u16>] {
        &self.membership
    }
    /// Cross-section at each particle (empty without a duct).
    pub fn area(&self) -> &[f64] {
        &self.area
    }
    pub fn time(&self) -> f64 {
        self.time
    }
    /// The force the fluid exerts on the wall particles at the last rates evaluation (the
    /// end state of the last step; zero without walls). See `boundary::wall_force`.
    pub fn wall_force(&self) -> WallForce<D> {
        self.wall_force
    }
    /// `wall_force` per wall particle, (id, force) in index order, at the same evaluation;
    /// empty before the first step (and the first after a restart).
    pub fn wall_particle_forces(&self) -> &[(u64, WallForce<D>)] {
        &self.wall_particle_forces
    }
    pub fn set_max_particles(&mut self, max: Option<usize>) -> Result<(), SimError> {
        self.max_particles = max;
        self.check_particle_count()
    }

    /// The time integral of `wall_force` since the start.
    pub fn wall_impulse(&self) -> WallForce<D> {
        self.wall_impulse
    }
    /// Seconds spent in each pass of the steps taken since this simulation was built or
    /// restored.
    pub fn pass_times(&self) -> &PassTimes {
        &self.pass_times
    }

    pub fn step_count(&self) -> u64 {
        self.step_count
    }
    /// The step the next call to `step` would take if not limited by an end time.
    pub fn next_time_step(&self) -> TimeStepLimit {
        self.next_step
    }

    /// The collapse warnings raised since the last call, oldest first.
    pub fn take_warnings(&mut self) -> Vec<TimeStepCollapse> {
        std::mem::take(&mut self.warnings)
    }

    /// Advance until `time >= until` (the last step lands on it) or `max_steps` steps, or
    /// until a step raises a warning (`take_warnings`), so that the caller sees that state.
    /// Returns the number of steps taken.
    pub fn advance(&mut self, until: f64, max_steps: Option<u64>) -> Result<u64, SimError> {
        let mut taken = 0;
        let warnings_before = self.warnings.len();
        while self.time < until
            && max_steps.is_none_or(|m| taken < m)
            && self.warnings.len() == warnings_before
        {
            let remaining = until - self.time;
            let dt = self.next_step.dt;
            if dt < self.settings.time_step.dt_min {
                return Err(SimError::TimeStepTooSmall {
                    dt,
                    dt_min: self.settings.time_step.dt_min,
                    step: self.step_count,
                    time: self.time,
                    limiter: self.next_step.limiter.name(),
                });
            }
            if remaining <= dt * (1.0 + 1e-9) {
                self.step(remaining)?;
                self.time = until;
            } else {
                self.step(dt)?;
            }
            taken += 1;
        }
        Ok(taken)
    }

    /// One step of length `dt`.
    pub fn step(&mut self, dt: f64) -> Result<(), SimError> {
        let mut clock = Instant::now();
        if self.step_count.is_multiple_of(reorder::INTERVAL_STEPS) {
            self.reorder_by_cell();
            clock = self.pass_times.book(Pass::Reorder, clock);
        }
        let mut previous = std::mem::take(&mut self.previous_rates);
        drift_and_predict(&mut self.particles, dt, &mut previous);
        self.move_inflow_zones(dt);
        self.update_state()?;
        self.pass_times.book(Pass::Integrate, clock);
        let two = self.settings.time_step.scheme == StepScheme::TwoEvaluations;
        self.evaluate_rates(!two)?;
        clock = Instant::now();
        correct(&mut self.particles, dt, &previous, &self.rates);
        clock = self.pass_times.book(Pass::Integrate, clock);
        if let Some(shifting) = self.settings.particle_shifting {
            // After the kick, so the second evaluation sees the step's final positions; the
            // shifts (far below a spacing) leave the neighbour lists standing.
            let shifts = shifting.shifts(
                &self.particles,
                &self.factors,
                &self.neighbors,
                &self.sbox,
                self.settings.kernel,
                dt,
            );
            apply_shifts(&mut self.particles, &shifts);
            clock = self.pass_times.book(Pass::ParticleShifting, clock);
        }
        self.previous_rates = previous;
        self.update_equation_of_state();
        self.pass_times.book(Pass::Integrate, clock);
        if !two && !self.zones.is_empty() {
            // The zone particles end the step in their conditions' state of the corrected
            // interior, as the second evaluation leaves them with two evaluations. Without
            // this they keep the correction from their own rates, and those of a zone
            // particle with two or three neighbours (a hole in the outflow zone) are
            // unbounded: the 16 D Re = 100 run's outflow density went to -3 at t = 35.5.
            let clock = Instant::now();
            self.apply_conditions();
            self.pass_times.book(Pass::ZoneConditions, clock);
        }
        if two {
            // Rates of the corrected state at the same positions: the neighbour lists stand.
            self.rates_at_current_positions(true);
            clock = Instant::now();
            self.store_rates();
            self.pass_times.book(Pass::Integrate, clock);
        }
        clock = Instant::now();
        self.time += dt;
        self.step_count += 1;
        if self.has_walls {
            self.wall_impulse.add_scaled(&self.wall_force, dt);
        }
        self.check_state()?;
        clock = self.pass_times.book(Pass::ChecksAndTimeStep, clock);
        if !self.zones.is_empty() {
            // The lists are this step's, at the drifted positions: the corrected ones differ
            // by a fraction of dt |v|, where the kernel and its slope are zero.
            let beyond_reach = lifecycle::outflow_beyond_reach(&self.particles, &self.neighbors);
            lifecycle::apply(
                &mut self.particles,
                &self.zones,
                &mut self.membership,
                &mut self.budgets,
                &beyond_reach,
                self.step_count,
                self.time,
            )?;
            self.relax_zones(dt);
            self.check_particle_count()?;
            // A domain that drained empty has nothing left to compute: say so, not run on.
            if !self.particles.kind.contains(&ParticleKind::Fluid) {
                return Err(SimError::DomainEmptied {
                    step: self.step_count,
                    time: self.time,
                });
            }
            clock = self.pass_times.book(Pass::LifeCycle, clock);
        }
        self.check_bounds()?;
        self.next_step = stable_time_step(&self.particles, &self.settings);
        if let Some(factor) = self.collapse_warning {
            if let Some(largest) = self
                .watch
                .observe(self.step_count, self.next_step.dt, factor)
            {
                let warning = self.time_step_collapse(largest);
                self.warnings.push(warning);
            }
        }
        self.pass_times.book(Pass::ChecksAndTimeStep, clock);
        Ok(())
    }

    pub(super) fn fill_radii(&mut self) {
        self.radii.clear();
        self.radii
            .extend(self.particles.h.iter().map(|&h| support(h)));
    }

    /// Wrap periodic positions, refresh h (when adaptive), p and c.
    fn update_state(&mut self) -> Result<(), SimError> {
        for x in self.particles.x.iter_mut() {
            self.sbox.wrap(x);
        }
        if let Some(duct) = &self.settings.duct {
            self.area.clear();
            self.area_slope.clear();
            for x in &self.particles.x {
                let (a, s) = duct.at(x[0]);
                self.area.push(a);
                self.area_slope.push(s);
            }
        }
        if let SmoothingLength::Adaptive { h_over_spacing } = self.settings.smoothing_length {
            let p = &mut self.particles;
            for i in 0..p.len() {
                if p.kind[i].evolves() {
                    p.h[i] = h_over_spacing * local_spacing::<D>(p.m[i] / p.rho[i]);
                }
            }
        }
        self.update_equation_of_state();
        Ok(())
    }

    fn update_equation_of_state(&mut self) {
        let gas = self.settings.gas;
        let p = &mut self.particles;
        for i in 0..p.len() {
            p.p[i] = gas.pressure(p.rho[i], p.e[i]);
            p.c[i] = gas.sound_speed(p.rho[i], p.p[i]);
        }
    }

    /// The last evaluation's rates into the store (the rates a step starts from).
    fn store_rates(&mut self) {
        for (i, r) in self.rates.iter().enumerate() {
            self.particles.drho[i] = r.drho;
            self.particles.dv[i] = r.dv;
            self.particles.de[i] = r.de;
            self.particles.dalpha[i] = r.dalpha;
        }
    }

    /// Neighbour search, then the rates at the current positions and state into `rates`
    /// (`last`: this evaluation ends the step, see `rates_at_current_positions`).
    fn evaluate_rates(&mut self, last: bool) -> Result<(), SimError> {
        let clock = Instant::now();
        self.fill_radii();
        self.search.update(
            &self.sbox,
            &self.particles.x,
            &self.radii,
            &mut self.neighbors,
        )?;
        self.pass_times.book(Pass::NeighborSearch, clock);
        self.rates_at_current_positions(last);
        Ok(())
    }

    /// Zone conditions, wall states, correction pass and rates pass, with the neighbour
    /// lists of the last search. When the evaluation is the step's `last`, the force on the
    /// walls is measured too (it describes the state the step ends in; an earlier
    /// evaluation's would be overwritten unread).
    fn rates_at_current_positions(&mut self, last: bool) {
        let mut clock = Instant::now();
        if !self.zones.is_empty() {
            self.apply_conditions();
            clock = self.pass_times.book(Pass::ZoneConditions, clock);
        }
        if self.has_walls {
            self.update_walls();
            clock = self.pass_times.book(Pass::WallStates, clock);
        }
        self.factors.update(&self.particles);
        let duct = self
            .settings
            .duct
            .as_ref()
            .map(|_| (self.area.as_slice(), self.area_slope.as_slice()));
        let mut inputs = RateInputs {
            particles: &self.particles,
            neighbors: &self.neighbors,
            sbox: &self.sbox,
            settings: &self.settings,
            factors: &self.factors,
            correction: None,
            duct,
            wall_viscous_velocity: self
                .has_walls
                .then_some(self.wall_viscous_velocity.as_slice()),
        };
        match self.settings.kernel_correction {
            KernelCorrection::None => compute_rates_into(&inputs, &mut self.rates),
            KernelCorrection::BonetLok => {
                compute_corrected_rates_into(&inputs, &mut self.correction, &mut self.rates);
                inputs.correction = Some(&self.correction);
            }
        }
        clock = self.pass_times.book(Pass::Rates, clock);
        if self.has_walls && last {
            self.wall_particle_forces = wall_particle_forces(&inputs, self.wall_force_gauge);
            self.wall_force = total_force(&self.wall_particle_forces);
            self.pass_times.book(Pass::WallForce, clock);
        }
    }

    /// Inflow particles move with their zone's velocity (paper: with the prescribed velocity).
    fn move_inflow_zones(&mut self, dt: f64) {
        let p = &mut self.particles;
        for i in 0..p.len() {
            if p.kind[i] == ParticleKind::Inflow {
                if let Some(z) = self.membership[i] {
                    let u = self.zone_velocity[z as usize];
                    for k in 0..D {
                        p.x[i][k] += dt * u[k];
                    }
                }
            }
        }
    }

    /// The mean state of zone `zone`'s particles (None while it holds none). The relaxed
    /// Giles conditions steer it; the diagnostics report it.
    pub fn zone_mean(&self, zone: usize) -> Option<ZoneMean> {
        let direction = self.zones[zone].flow_direction();
        let p = &self.particles;
        let (mut n, mut sp, mut su, mut sr, mut sm, mut sa) = (0usize, 0.0, 0.0, 0.0, 0.0, 0.0);
        for i in 0..p.len() {
            if self.membership[i].map(usize::from) == Some(zone) {
                let u = crate::vector::dot(&p.v[i], &direction);
                n += 1;
                sp += p.p[i];
                su += u;
                sr += p.rho[i];
                sa += p.c[i];
                sm += u / p.c[i].max(f64::MIN_POSITIVE);
            }
        }
        let nf = n as f64;
        (n > 0).then(|| ZoneMean {
            pressure: sp / nf,
            velocity: su / nf,
            rho: sr / nf,
            mach: sm / nf,
            a: sa / nf,
        })
    }

    /// Advance the relaxed Giles conditions (inflow and outflow) from their zone-mean state.
    fn relax_zones(&mut self, dt: f64) {
        for z in 0..self.zones.len() {
            let relaxed = match &self.zones[z].condition {
                Condition::GilesInflow(c) => c.sigma > 0.0,
                Condition::GilesOutflow(c) => c.sigma > 0.0,
                _ => false,
            };
            let Some(mean) = relaxed.then(|| self.zone_mean(z)).flatten() else {
                continue;
            };
            match &mut self.zones[z].condition {
                Condition::GilesInflow(c) => c.relax(dt, self.time, &mean),
                Condition::GilesOutflow(c) => c.relax(dt, self.time, &mean),
                _ => {}
            }
        }
    }
}
