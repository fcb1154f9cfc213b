//! Errors are values: the core never panics or exits on bad input or a failed run.

use throughflow_neighbors::NeighborError;

/// One particle involved in a failure, with enough to find it in a snapshot.
#[derive(Clone, Debug, PartialEq)]
pub struct ParticleReport {
    pub index: usize,
    pub id: u64,
    pub kind: &'static str,
    pub position: Vec<f64>,
    pub quantity: &'static str,
    pub value: f64,
}

impl ParticleReport {
    /// The report of particle `i` of the store: `quantity` is what went wrong, `value` its value.
    pub fn of<const D: usize>(
        p: &crate::particles::Particles<D>,
        i: usize,
        quantity: &'static str,
        value: f64,
    ) -> Self {
        Self {
            index: i,
            id: p.id[i],
            kind: p.kind[i].name(),
            position: p.x[i].to_vec(),
            quantity,
            value,
        }
    }
}

impl std::fmt::Display for ParticleReport {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "particle id {} ({}) at {:?}: {} = {}",
            self.id, self.kind, self.position, self.quantity, self.value
        )
    }
}

#[derive(Debug, thiserror::Error)]
pub enum SimError {
    #[error("invalid input: {0}")]
    InvalidInput(String),

    #[error("neighbour search failed: {0}")]
    Neighbors(#[from] NeighborError),

    #[error(
        "the solution became non-physical at step {step}, t = {time:e}: {} bad particle(s), first: {}. Likely cause: {hint}",
        particles.len(),
        particles.first().map(|p| p.to_string()).unwrap_or_default()
    )]
    NonPhysical {
        step: u64,
        time: f64,
        particles: Vec<ParticleReport>,
        hint: String,
    },

    #[error(
        "no fluid particle is left in the domain at step {step}, t = {time:e}: the outflow zones took the fluid out and the inflow zones did not replace it. Check that each inflow condition's velocity points into the domain and that its zone particles have interior support to extrapolate from (h of at least ~1.3 times the particle spacing)"
    )]
    DomainEmptied { step: u64, time: f64 },

    #[error(
        "the particle count reached {count}, above run.max_particles = {max}, at step {step}, t = {time:e}: the inflow zones give birth to more particles than the outflow zones remove. Check that each outflow zone lies across the flow's exit and its condition lets the flow leave; raise run.max_particles if the growth is expected"
    )]
    TooManyParticles {
        count: usize,
        max: usize,
        step: u64,
        time: f64,
    },

    #[error(
        "time step {dt:e} fell below time_step.dt_min = {dt_min:e} at step {step}, t = {time:e} (limited by {limiter}). The run is blowing up or the resolution is too fine for dt_min; lower time_step.dt_min only if the flow is fine"
    )]
    TimeStepTooSmall {
        dt: f64,
        dt_min: f64,
        step: u64,
        time: f64,
        limiter: &'static str,
    },
}
