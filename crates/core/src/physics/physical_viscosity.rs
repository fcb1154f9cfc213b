//! Physical viscosity, two SPH operators for mu lap u (`ViscousForm`).
//!
//! Paper eq. 7 (Violeau & Issa 2007; Monaghan's form):
//! Pi_ab = -K mu (1/rho_a + 1/rho_b) / (rho_a + rho_b) u_ab . r_ab / (r_ab^2 + eta^2),
//! used as D u_a/Dt = -sum_b m_b Pi_ab grad W_ab. K = 2 (D + 2) makes the sum converge to
//! (mu/rho) (lap u + 2 grad div u): K = 8 in 2D, the paper's constant. With the plain
//! gradient the force is along x_ab and conserves angular momentum (the Bonet-Lok gradient
//! turns it slightly); its viscosity comes from a fourth moment of the kernel sum, which a
//! lattice makes anisotropic (`ViscousForm`).
//!
//! Morris, Fox & Zhu (1997), beyond the paper:
//! D u_a/Dt = sum_b m_b C_ab u_ab, C_ab = 2 mu / (rho_a rho_b) x_ab . grad W_ab / (r^2 + eta^2)
//! with the plain (uncorrected, symmetric) gradient, so C_ab = C_ba <= 0: the pair forces are
//! equal and opposite and always dissipate, D e_a/Dt = -1/2 sum_b m_b C_ab |u_ab|^2 conserves
//! the total energy. Its viscosity is a second moment of the kernel sum, the one the kernel
//! normalisation fixes, so it is the same in every direction. It converges to (mu/rho)
//! lap u (no grad div u term) and does not conserve angular momentum.
//!
//! In both, a wall particle's u_b is its no-slip velocity (boundary/wall.rs), and a wall
//! pair's heating is half the pair's dissipation, as for a fluid pair.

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

    /// Morris's C_ab from 1 / (rho_a rho_b), x_ab . grad W_ab (plain gradient) and
    /// 1 / (r^2 + eta^2): D u_a/Dt gets m_b C_ab u_ab.
    #[inline(always)]
    pub fn velocity_difference_coefficient(
        &self,
        inverse_density_product: f64,
        dx_dot_plain_grad: f64,
        inverse_softened_r_squared: f64,
    ) -> f64 {
        2.0 * self.mu * inverse_density_product * dx_dot_plain_grad * inverse_softened_r_squared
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
