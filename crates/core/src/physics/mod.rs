//! The rate equations, one module per physical model, assembled in [`rates`].
//!
//! Sign conventions in all pair terms: `dx = x_a - x_b` (minimum image), `du = u_a - u_b`,
//! `grad` = the (possibly corrected) kernel gradient with respect to x_a. The paper writes
//! r_ab = r_b - r_a and u_ab = u_b - u_a; their dot product equals `du . dx`.

pub mod artificial_viscosity;
pub mod continuity;
pub mod density_diffusion;
pub mod duct;
pub mod heat_conduction;
pub mod pair_batch;
pub mod pair_geometry;
pub mod particle_factors;
pub mod particle_shifting;
pub mod physical_viscosity;
pub mod pressure;
pub mod rate_columns;
pub mod rates;
pub mod repulsion;
pub mod wall_contact;

pub use rates::{compute_rates, RateInputs};
