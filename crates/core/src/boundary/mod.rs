//! Open boundaries (paper sections 3-5): inflow and outflow zones outside the domain.
//!
//! - [`zone`]: the geometry of a zone (planar face, inward normal, length) and its kind;
//! - [`lifecycle`]: particles crossing faces change kind, are born and removed, and every
//!   transfer is booked in the zone's [`budget`];
//! - [`extrapolate`]: first-order RKPM extrapolation from interior particles only;
//! - [`conditions`]: what each zone prescribes (one module per condition);
//! - [`reference`]: reference values, constant or tabulated in time;
//! - [`wall`]: the state fixed wall particles show the fluid;
//! - [`wall_force`]: the force the fluid exerts on them (drag and lift of a body).
//!
//! The life cycle knows nothing of the conditions and the conditions nothing of the life
//! cycle: both only see a zone and the particle store.

pub mod budget;
pub mod conditions;
pub mod extrapolate;
pub mod lifecycle;
pub mod reference;
pub mod wall;
pub mod wall_force;
pub mod zone;

pub use budget::ZoneBudget;
pub use conditions::Condition;
pub use reference::TimeSeries;
pub use wall_force::WallForce;
pub use zone::{Zone, ZoneKind};
