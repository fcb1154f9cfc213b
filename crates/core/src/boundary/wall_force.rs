//! The force the fluid exerts on the wall particles (a body's drag and lift).
//!
//! It is measured from the same pair terms the fluid feels (physics/rates.rs): a fluid
//! particle a next to wall particles b gets D u_a/Dt contributions
//! -sum_b m_b Pi_ab grad W~_ab, so the body receives the reaction
//! F = sum_a m_a sum_{b in walls} m_b Pi_ab grad W~_ab,
//! split into the pressure part (p_a/rho_a^2 + p_b/rho_b^2), the repulsion part (the
//! repulsive term of eqs. 8-9 and the wall contact force of physics/wall_contact.rs, when
//! they are on), the physical viscous part (eq. 7) and the artificial viscous part.
//!
//! Why the repulsion apart: its strength scales with the absolute pressure (eq. 8: zeta
//! times the pressure factor, about 71 dynamic pressures at M = 0.1). Over a closed body it
//! nearly cancels, but per wall particle it adds +1.9 to +2.6 to the traction's cp on the
//! Re = 40 cylinder, so a surface pressure read from a pressure part that held it would not
//! be one.
//!
//! Gauge: a uniform pressure exerts no net force on a closed body, but the discrete sum
//! over an irregular layout (rings blended into a lattice) does not cancel exactly; at low
//! Mach number the pressure is ~2 / (gamma M^2) times the dynamic pressure (143 at M = 0.1),
//! so a cancellation error of 3e-4 would be 5% of the drag. The pressure part is therefore
//! summed with p - p_gauge in the pressure factor (the repulsive term keeps the absolute
//! pressure it acts with): the force is the same in the continuum for any gauge, and with
//! the free-stream pressure as the gauge the error is that small factor times the
//! pressure *variations* only. With the
//! Bonet-Lok gradient this is the momentum the fluid loses to the walls each unit of time,
//! which is the force the paper's momentum balance puts on the body. Zone particles take
//! part as the fluid does (a body inside a zone is allowed, though unusual).
//!
//! Gathered per wall particle in parallel (each wall particle sums over its fluid and zone
//! neighbours: the per-particle forces are the surface traction, and only the wall
//! particles' lists are read) and then summed over the walls in index order, so the force
//! is bitwise the same for any thread count.

use rayon::prelude::*;

use crate::correction::bonet_lok::Correction;
use crate::particles::ParticleKind;
use crate::physics::pair_geometry::PairGeometry;
use crate::physics::rates::{pair_terms, RateInputs};
use crate::vector::Vector;

/// The force on all wall particles, by model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WallForce<const D: usize> {
    /// Pressure.
    pub pressure: Vector<D>,
    /// The repulsive term (eqs. 8-9) and the wall contact force (zero when they are off).
    pub repulsion: Vector<D>,
    /// Physical viscosity, eq. 7.
    pub viscous: Vector<D>,
    /// Artificial viscosity (zero when it is off).
    pub artificial: Vector<D>,
}

impl<const D: usize> Default for WallForce<D> {
    fn default() -> Self {
        Self {
            pressure: [0.0; D],
            repulsion: [0.0; D],
            viscous: [0.0; D],
            artificial: [0.0; D],
        }
    }
}

impl<const D: usize> WallForce<D> {
    pub fn total(&self) -> Vector<D> {
        std::array::from_fn(|k| {
            self.pressure[k] + self.repulsion[k] + self.viscous[k] + self.artificial[k]
        })
    }

    /// self += scale * other.
    pub fn add_scaled(&mut self, other: &Self, scale: f64) {
        for k in 0..D {
            self.pressure[k] += scale * other.pressure[k];
            self.repulsion[k] += scale * other.repulsion[k];
            self.viscous[k] += scale * other.viscous[k];
            self.artificial[k] += scale * other.artificial[k];
        }
    }
}

/// The force on the walls from the pair terms of the current state and neighbour lists,
/// with the pressure measured from `gauge` (see the module notes; 0 for the absolute).
pub fn wall_force<const D: usize>(inputs: &RateInputs<'_, D>, gauge: f64) -> WallForce<D> {
    total_force(&wall_particle_forces(inputs, gauge))
}

/// The sum of per-wall-particle forces, in their (index) order.
pub fn total_force<const D: usize>(forces: &[(u64, WallForce<D>)]) -> WallForce<D> {
    let mut total = WallForce::default();
    for (_, f) in forces {
        total.add_scaled(f, 1.0);
    }
    total
}

/// The force on each wall particle (by particle id, in index order): summed over the walls
/// (`total_force`) it is the body's force. Binned along a body's surface it is the
/// traction there: the pressure part gives the surface pressure and the viscous part the
/// wall shear, both consistent with the body's drag by construction.
pub fn wall_particle_forces<const D: usize>(
    inputs: &RateInputs<'_, D>,
    gauge: f64,
) -> Vec<(u64, WallForce<D>)> {
    let p = inputs.particles;
    (0..p.len())
        .into_par_iter()
        .filter(|&b| p.kind[b] == ParticleKind::Wall)
        .map(|b| {
            let mut force = WallForce::default();
            for &a in inputs.neighbors.neighbors(b) {
                let a = a as usize;
                if p.kind[a].has_rates() {
                    let correction = inputs.correction.map(|c| c.at(a));
                    force.add_scaled(&pair_force(inputs, a, b, correction.as_ref(), gauge), 1.0);
                }
            }
            (p.id[b], force)
        })
        .collect()
}

/// The force on wall particle b from fluid (or zone) particle a: the reaction to the pair
/// terms of a's momentum equation, its pressure part measured from `gauge`.
#[inline]
fn pair_force<const D: usize>(
    inputs: &RateInputs<'_, D>,
    a: usize,
    b: usize,
    correction: Option<&Correction<D>>,
    gauge: f64,
) -> WallForce<D> {
    let p = inputs.particles;
    let geometry = PairGeometry::of(inputs.settings.kernel, inputs.factors, inputs.sbox, a, b);
    let pair = pair_terms(inputs, a, b, &geometry, correction);
    let mass = p.m[a] * p.m[b];
    let gauged =
        pair.plain_pressure - gauge * (1.0 / (p.rho[a] * p.rho[a]) + 1.0 / (p.rho[b] * p.rho[b]));
    let repulsion = pair.pressure - pair.plain_pressure;
    let mut force = WallForce::default();
    for k in 0..D {
        let g = mass * pair.grad[k];
        force.pressure[k] = gauged * g;
        force.repulsion[k] = repulsion * g - p.m[a] * pair.wall_contact * pair.dx[k];
        // eq. 7's part is along the gradient, Morris's along the velocity difference
        force.viscous[k] = pair.viscous * g - mass * pair.velocity_difference * pair.du_viscous[k];
        force.artificial[k] = pair.artificial * g;
    }
    force
}
