//! The particle store: a structure of arrays in f64 that grows and shrinks.
//!
//! Particles are born and removed at open boundaries, so the store supports push and
//! removal while every particle keeps a stable integer `id` for its whole life. Removal is a
//! deterministic `swap_remove` done in descending index order, so the layout after a step
//! depends only on the state, never on thread timing.

use crate::permutation::Permutation;
use crate::vector::Vector;

/// What a particle is. The `u8` codes cross into Python (see `ParticleKind::code`) but Rust
/// code never compares integers.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[repr(u8)]
pub enum ParticleKind {
    /// Interior fluid: solves the governing equations.
    Fluid = 0,
    /// Fixed solid particle of a wall or body: takes part in sums, never moves.
    Wall = 1,
    /// In an inflow zone: moves with the prescribed velocity, state set by the zone's condition.
    Inflow = 2,
    /// In an outflow zone: still solves the governing equations until it leaves the zone.
    Outflow = 3,
}

impl ParticleKind {
    pub const ALL: [ParticleKind; 4] = [
        ParticleKind::Fluid,
        ParticleKind::Wall,
        ParticleKind::Inflow,
        ParticleKind::Outflow,
    ];

    pub fn code(self) -> u8 {
        self as u8
    }

    pub fn from_code(code: u8) -> Option<Self> {
        Self::ALL.into_iter().find(|k| k.code() == code)
    }

    pub fn name(self) -> &'static str {
        match self {
            ParticleKind::Fluid => "fluid",
            ParticleKind::Wall => "wall",
            ParticleKind::Inflow => "inflow",
            ParticleKind::Outflow => "outflow",
        }
    }

    /// Whether the continuity, momentum and energy equations are integrated for this kind.
    pub fn evolves(self) -> bool {
        matches!(self, ParticleKind::Fluid | ParticleKind::Outflow)
    }

    /// Whether rates are computed: all but walls. Inflow particles do not integrate them,
    /// but they start their life as fluid with valid rates.
    pub fn has_rates(self) -> bool {
        !matches!(self, ParticleKind::Wall)
    }
}

/// One particle's initial state, used to add particles.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ParticleInit<const D: usize> {
    pub x: Vector<D>,
    pub v: Vector<D>,
    pub rho: f64,
    /// Specific internal energy.
    pub e: f64,
    pub m: f64,
    pub h: f64,
    pub kind: ParticleKind,
}

/// Structure-of-arrays particle store. `p` and `c` are derived from `rho` and `e` by the
/// equation of state; `drho`, `dv`, `de` are the latest rates (the time integrator needs them
/// at the start of the next step, so they live and move with the particle).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Particles<const D: usize> {
    pub x: Vec<Vector<D>>,
    pub v: Vec<Vector<D>>,
    pub rho: Vec<f64>,
    pub e: Vec<f64>,
    pub p: Vec<f64>,
    pub c: Vec<f64>,
    pub m: Vec<f64>,
    pub h: Vec<f64>,
    pub kind: Vec<ParticleKind>,
    pub id: Vec<u64>,
    pub drho: Vec<f64>,
    pub dv: Vec<Vector<D>>,
    pub de: Vec<f64>,
    /// Artificial-viscosity coefficient of the particle (constant without the switch) and
    /// its rate (Morris & Monaghan 1997 switch).
    pub alpha: Vec<f64>,
    pub dalpha: Vec<f64>,
    /// For inflow particles, the volume of their place in the zone lattice: their mass is
    /// kept at rho V so that the mass they carry across the face is the one their condition's
    /// state implies (0 for other particles).
    pub lattice_volume: Vec<f64>,
    next_id: u64,
}

impl<const D: usize> Particles<D> {
    pub fn new() -> Self {
        Self::default()
    }

    pub fn len(&self) -> usize {
        self.x.len()
    }

    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }

    /// The id the next pushed particle will get.
    pub fn next_id(&self) -> u64 {
        self.next_id
    }

    /// Set the id the next pushed particle gets (a restored checkpoint's); it must be above
    /// every id in the store, so that ids stay unique.
    pub fn set_next_id(&mut self, next_id: u64) -> Result<(), String> {
        match self.id.iter().max() {
            Some(&max) if next_id <= max => Err(format!(
                "next id {next_id} is not above the largest id in the store, {max}"
            )),
            _ => {
                self.next_id = next_id;
                Ok(())
            }
        }
    }

    /// Add a particle with a fresh id; returns its index. Pressure, sound speed and rates
    /// start at zero and are filled by the solver before they are used.
    pub fn push(&mut self, init: ParticleInit<D>) -> usize {
        self.x.push(init.x);
        self.v.push(init.v);
        self.rho.push(init.rho);
        self.e.push(init.e);
        self.p.push(0.0);
        self.c.push(0.0);
        self.m.push(init.m);
        self.h.push(init.h);
        self.kind.push(init.kind);
        self.id.push(self.next_id);
        self.drho.push(0.0);
        self.dv.push([0.0; D]);
        self.de.push(0.0);
        self.alpha.push(0.0);
        self.dalpha.push(0.0);
        self.lattice_volume.push(0.0);
        self.next_id += 1;
        self.len() - 1
    }

    /// Remove particle `i` by moving the last particle into its slot.
    pub fn swap_remove(&mut self, i: usize) {
        self.x.swap_remove(i);
        self.v.swap_remove(i);
        self.rho.swap_remove(i);
        self.e.swap_remove(i);
        self.p.swap_remove(i);
        self.c.swap_remove(i);
        self.m.swap_remove(i);
        self.h.swap_remove(i);
        self.kind.swap_remove(i);
        self.id.swap_remove(i);
        self.drho.swap_remove(i);
        self.dv.swap_remove(i);
        self.de.swap_remove(i);
        self.alpha.swap_remove(i);
        self.dalpha.swap_remove(i);
        self.lattice_volume.swap_remove(i);
    }

    /// Remove every particle whose index is in `indices` (any order, no duplicates), in a
    /// deterministic way: descending index order of swap_remove.
    pub fn remove_many(&mut self, indices: &mut [usize]) {
        indices.sort_unstable_by(|a, b| b.cmp(a));
        for &i in indices.iter() {
            self.swap_remove(i);
        }
    }

    /// Put the particles in the order of `permutation` (slot t takes the particle at index
    /// `order[t]`). Ids travel with their particles; the neighbour search hands out cell
    /// orders that make memory order follow space (see `Simulation::step`). In place: no
    /// field is copied into a new allocation (`permutation.rs`).
    pub fn permute(&mut self, permutation: &Permutation) {
        assert_eq!(
            permutation.len(),
            self.len(),
            "a permutation of every particle"
        );
        permutation.apply(&mut self.x);
        permutation.apply(&mut self.v);
        permutation.apply(&mut self.rho);
        permutation.apply(&mut self.e);
        permutation.apply(&mut self.p);
        permutation.apply(&mut self.c);
        permutation.apply(&mut self.m);
        permutation.apply(&mut self.h);
        permutation.apply(&mut self.kind);
        permutation.apply(&mut self.id);
        permutation.apply(&mut self.drho);
        permutation.apply(&mut self.dv);
        permutation.apply(&mut self.de);
        permutation.apply(&mut self.alpha);
        permutation.apply(&mut self.dalpha);
        permutation.apply(&mut self.lattice_volume);
    }

    /// The particle's volume m / rho.
    #[inline]
    pub fn volume(&self, i: usize) -> f64 {
        self.m[i] / self.rho[i]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn init(x: f64) -> ParticleInit<1> {
        ParticleInit {
            x: [x],
            v: [0.0],
            rho: 1.0,
            e: 1.0,
            m: 1.0,
            h: 0.1,
            kind: ParticleKind::Fluid,
        }
    }

    #[test]
    fn ids_are_stable_across_removal() {
        let mut p = Particles::<1>::new();
        for k in 0..5 {
            p.push(init(k as f64));
        }
        p.remove_many(&mut [1, 3]);
        assert_eq!(p.len(), 3);
        let mut ids = p.id.clone();
        ids.sort();
        assert_eq!(ids, vec![0, 2, 4]);
        for (i, &id) in p.id.iter().enumerate() {
            assert_eq!(p.x[i][0], id as f64, "position travels with its id");
        }
        assert_eq!(p.push(init(9.0)), 3);
        assert_eq!(p.id[3], 5, "ids are never reused");
    }

    #[test]
    fn permute_moves_every_field_with_its_id() {
        let mut p = Particles::<1>::new();
        for k in 0..4 {
            let i = p.push(init(k as f64));
            p.drho[i] = 10.0 * k as f64;
        }
        p.permute(&Permutation::new(&[2, 0, 3, 1]));
        assert_eq!(p.id, vec![2, 0, 3, 1]);
        for i in 0..4 {
            assert_eq!(p.x[i][0], p.id[i] as f64);
            assert_eq!(p.drho[i], 10.0 * p.id[i] as f64);
        }
        assert_eq!(p.push(init(4.0)), 4);
        assert_eq!(p.id[4], 4, "the next id is untouched");
    }

    #[test]
    fn kind_codes_round_trip() {
        for k in ParticleKind::ALL {
            assert_eq!(ParticleKind::from_code(k.code()), Some(k));
        }
        assert_eq!(ParticleKind::from_code(200), None);
    }
}
