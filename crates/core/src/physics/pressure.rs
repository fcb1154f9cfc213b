//! Pressure terms of the momentum and energy equations, paper eqs. 3-4:
//! D u_a / Dt = -sum_b m_b (p_a/rho_a^2 + p_b/rho_b^2) grad W_ab,
//! D e_a / Dt = 1/2 sum_b m_b (p_a/rho_a^2 + p_b/rho_b^2) (u_a - u_b) . grad W_ab.
//! The symmetric factor makes each pair conserve momentum and energy with the plain
//! gradient; with the Bonet-Lok gradient the sum (self term included) is first-order
//! consistent: it reproduces grad(p)/rho for linear p and rho.

/// A particle's half of the pressure factor, p / rho^2, from p and 1/rho (computed once
/// per particle, physics/particle_factors.rs).
#[inline]
pub fn pressure_half(p: f64, inverse_rho: f64) -> f64 {
    p * inverse_rho * inverse_rho
}

/// p_a / rho_a^2 + p_b / rho_b^2 from the two halves.
#[inline(always)]
pub fn pressure_factor(half_a: f64, half_b: f64) -> f64 {
    half_a + half_b
}
