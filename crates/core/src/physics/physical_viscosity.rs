//! Physical viscosity, paper eq. 7 (Violeau & Issa 2007; Monaghan's form):
//! Pi_ab = -K mu (1/rho_a + 1/rho_b) / (rho_a + rho_b) u_ab . r_ab / (r_ab^2 + eta^2),
//! used as D u_a/Dt = -sum_b m_b Pi_ab grad W_ab. K = 2 (D + 2) makes the sum converge to
//! (mu/rho) (lap u + 2 grad div u): K = 8 in 2D, the paper's constant.

use crate::physics::artificial_viscosity::ETA_SQUARED_OVER_H_SQUARED;
use crate::settings::PhysicalViscosity;

impl PhysicalViscosity {
    /// The constant K = 2 (D + 2).
    pub const fn factor(dim: usize) -> f64 {
        2.0 * (dim as f64 + 2.0)
    }

    /// Pi_ab; `du_dot_dx` = (u_a - u_b).(x_a - x_b).
    #[inline]
    pub fn pi(
        &self,
        dim: usize,
        h: f64,
        rho_a: f64,
        rho_b: f64,
        du_dot_dx: f64,
        r_squared: f64,
    ) -> f64 {
        self.pi_from(
            dim,
            1.0 / rho_a + 1.0 / rho_b,
            rho_a + rho_b,
            du_dot_dx,
            1.0 / (r_squared + ETA_SQUARED_OVER_H_SQUARED * h * h),
        )
    }

    /// Pi_ab from factors the pair loop already holds: 1/rho_a + 1/rho_b, rho_a + rho_b
    /// and 1 / (r^2 + eta^2) (one division left).
    #[inline(always)]
    pub fn pi_from(
        &self,
        dim: usize,
        inverse_density_sum: f64,
        density_sum: f64,
        du_dot_dx: f64,
        inverse_softened_r_squared: f64,
    ) -> f64 {
        -Self::factor(dim) * self.mu * inverse_density_sum * du_dot_dx * inverse_softened_r_squared
            / density_sum
    }
}
