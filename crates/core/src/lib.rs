//! throughflow-core: the SPH solver of throughflow, with no Python in it.
//!
//! Paper: Lastiwka, Basa & Quinlan (2009), "Permeable and non-reflecting boundary conditions
//! in SPH". One code serves 1D, 2D and 3D through the const generic `D`.

pub mod boundary;
pub mod correction;
pub mod diagnostics;
pub mod eos;
pub mod error;
pub mod integrate;
pub mod kernel;
pub mod particles;
pub mod permutation;
pub mod physics;
pub mod settings;
pub mod simulation;
pub mod vector;

pub use error::SimError;
pub use particles::{ParticleInit, ParticleKind, Particles};
pub use settings::PhysicsSettings;
pub use simulation::Simulation;
pub use throughflow_neighbors::SearchBox;
