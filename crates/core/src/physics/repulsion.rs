//! Monaghan's (2000) short-range repulsive term, paper eqs. 8-9: R_ab f_ab added to the
//! pressure factor, with f_ab = (W(r_ab) / W(dr_ab))^n and R_ab = zeta (p_a/rho_a^2 +
//! p_b/rho_b^2); dr_ab is the mean local particle spacing of the pair, (V_a^(1/D) +
//! V_b^(1/D)) / 2. It keeps the particle distribution regular in separated flow.

use crate::kernel::{CubicSpline, Kernel, KernelShape, WendlandC2};
use crate::settings::Repulsion;

impl Repulsion {
    /// zeta f_ab: multiply the pressure factor by (1 + this).
    #[inline]
    pub fn relative_strength<const D: usize>(
        &self,
        kernel: Kernel,
        r: f64,
        h: f64,
        spacing: f64,
    ) -> f64 {
        self.relative_strength_from::<D>(kernel, kernel.value::<D>(r, h), 1.0 / h, spacing)
    }

    /// `relative_strength` from the pair's kernel value `w` = W(r, h) and 1/h.
    #[inline(always)]
    pub fn relative_strength_from<const D: usize>(
        &self,
        kernel: Kernel,
        w: f64,
        inverse_h: f64,
        spacing: f64,
    ) -> f64 {
        let ratio = match kernel {
            Kernel::CubicSpline => kernel_ratio::<D, CubicSpline<D>>(w, inverse_h, spacing),
            Kernel::WendlandC2 => kernel_ratio::<D, WendlandC2<D>>(w, inverse_h, spacing),
        };
        if self.exponent == 1.0 {
            self.zeta * ratio
        } else {
            self.zeta * ratio.powf(self.exponent)
        }
    }
}

/// W(r_ab) / W(dr_ab) from the pair's W and 1/h (0 where W(dr_ab) is 0: dr_ab >= 2 h).
#[inline(always)]
pub fn kernel_ratio<const D: usize, K: KernelShape<D>>(
    w: f64,
    inverse_h: f64,
    spacing: f64,
) -> f64 {
    let reference = K::value_and_derivative(spacing, inverse_h).0;
    if reference <= 0.0 {
        0.0
    } else {
        w / reference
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
