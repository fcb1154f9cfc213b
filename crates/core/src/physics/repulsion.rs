//! Monaghan's (2000) short-range repulsive term, paper eqs. 8-9: R_ab f_ab added to the
//! pressure factor, with f_ab = (W(r_ab) / W(dr_ab))^n and R_ab = zeta (p_a/rho_a^2 +
//! p_b/rho_b^2); dr_ab is the mean local particle spacing of the pair, (V_a^(1/D) +
//! V_b^(1/D)) / 2. It keeps the particle distribution regular in separated flow.

use crate::kernel::CubicSpline;
use crate::settings::Repulsion;

impl Repulsion {
    /// zeta f_ab: multiply the pressure factor by (1 + this).
    #[inline]
    pub fn relative_strength<const D: usize>(&self, r: f64, h: f64, spacing: f64) -> f64 {
        self.relative_strength_from::<D>(CubicSpline::<D>::value(r, h), 1.0 / h, spacing)
    }

    /// `relative_strength` from the pair's kernel value `w` = W(r, h) and 1/h.
    #[inline(always)]
    pub fn relative_strength_from<const D: usize>(
        &self,
        w: f64,
        inverse_h: f64,
        spacing: f64,
    ) -> f64 {
        let reference = CubicSpline::<D>::value_from_inverse(spacing, inverse_h);
        if reference <= 0.0 {
            return 0.0;
        }
        let ratio = w / reference;
        if self.exponent == 1.0 {
            self.zeta * ratio
        } else {
            self.zeta * ratio.powf(self.exponent)
        }
    }
}

/// Local spacing of a particle: V^(1/D).
#[inline]
pub fn local_spacing<const D: usize>(volume: f64) -> f64 {
    match D {
        1 => volume,
        2 => volume.sqrt(),
        _ => volume.cbrt(),
    }
}
