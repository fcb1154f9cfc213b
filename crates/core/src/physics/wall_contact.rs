//! A contact force between fluid and wall particles (beyond the paper): Monaghan's (1994)
//! Lennard-Jones boundary force, acting only closer than `range` wall spacings,
//!
//!   D u_a/Dt += D ((r0 / r)^12 - (r0 / r)^4) (x_a - x_b) / r^2   for r < r0,
//!
//! with D = `strength` (a velocity squared, of the order of the largest flow speed squared)
//! and r0 = `range` times the wall particle's spacing.
//!
//! Why: with the Bonet-Lok correction, sum_b V_b grad W~_ab = 0, so a wall pushes a fluid
//! particle only by the pressure difference p_w - p_a. A particle driven at the wall
//! compresses itself by continuity about as fast as it raises the wall's kernel sum, and a
//! few slip between the wall particles of a curved body (issue 5). Fluid particles in their
//! regular place sit a spacing or more from the nearest wall particle and feel nothing;
//! the force switches on only for a particle past ~3/4 of a spacing, i.e. one at the wall
//! surface or already through it. Its reaction is part of the force on the walls.

use crate::settings::WallContact;

impl WallContact {
    /// The coefficient c of the acceleration c (x_a - x_b) on a fluid particle at distance
    /// `r` from a wall particle of spacing `wall_spacing` (0 beyond the range).
    #[inline]
    pub fn coefficient(&self, r: f64, wall_spacing: f64) -> f64 {
        let r0 = self.range * wall_spacing;
        if r >= r0 || r <= 0.0 {
            return 0.0;
        }
        let q4 = (r0 / r).powi(4);
        self.strength * (q4 * q4 * q4 - q4) / (r * r)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pushes_out_inside_the_range_only_and_grows_steeply() {
        let contact = WallContact {
            strength: 1.0,
            range: 0.75,
        };
        assert_eq!(contact.coefficient(0.8, 1.0), 0.0);
        assert_eq!(contact.coefficient(0.75, 1.0), 0.0);
        let (near, nearer) = (contact.coefficient(0.6, 1.0), contact.coefficient(0.4, 1.0));
        assert!(near > 0.0 && nearer > 50.0 * near, "{near} {nearer}");
    }
}
