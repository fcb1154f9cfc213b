//! Density diffusion (Molteni & Colagrossi 2009, the "delta-SPH" term; beyond the paper):
//! D rho_a/Dt += delta h c_ab 2 sum_b V_b (rho_a - rho_b) (x_a - x_b) . grad W_ab / (r^2 + eta^2),
//! i.e. delta h c times an SPH Laplacian of the density (plain kernel gradient; note
//! (x_a - x_b) . grad W_ab < 0, so a density peak decays).
//!
//! Why: the continuity equation carries particle-scale density noise along without damping
//! it. Where the particles are disordered (the ring-lattice blend around a body, a wake)
//! the noise grows into a pressure checkerboard; at low Mach number a 1% density noise is a
//! pressure noise of ~1.4 dynamic pressures at M = 0.1, which swamps the surface pressure.
//! The term is a numerical diffusion of O(delta h c dx^2 / h^2) that vanishes for linear
//! density fields, conserves mass exactly (masses never change), and is switched on with
//! `[physics.density_diffusion]`. Wall particles take part as neighbours (their density
//! is their kernel sum scaled to the initial layout's, boundary/wall.rs, so it rises with
//! the fluid's compression next to them), so a fluid particle next to a wall has a full
//! support; without them the one-sided sum would turn a density gradient normal to the
//! wall into a spurious source. Walls themselves get no diffusion.

use crate::settings::DensityDiffusion;

impl DensityDiffusion {
    /// The pair's contribution to D rho_a/Dt: `density_difference` = rho_a - rho_b,
    /// `dx_dot_grad` = (x_a - x_b) . grad W_ab (plain gradient), `c` the pair's mean sound
    /// speed, `volume_b` = m_b / rho_b, and 1 / (r^2 + eta^2) (the pair loop shares it with
    /// the viscosities).
    #[inline(always)]
    pub fn rate(
        &self,
        h: f64,
        c: f64,
        density_difference: f64,
        volume_b: f64,
        dx_dot_grad: f64,
        inverse_softened_r_squared: f64,
    ) -> f64 {
        2.0 * self.delta
            * h
            * c
            * volume_b
            * density_difference
            * dx_dot_grad
            * inverse_softened_r_squared
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_denser_particle_loses_density_to_its_neighbour() {
        let d = DensityDiffusion { delta: 0.1 };
        // a at x = 0 denser than b at x = -0.5 (dx = x_a - x_b = 0.5, grad W_ab along -dx)
        let dx_dot_grad = -0.3;
        assert!(d.rate(1.0, 1.0, 0.1, 1.0, dx_dot_grad, 1.0 / 0.26) < 0.0);
        assert!(d.rate(1.0, 1.0, -0.1, 1.0, dx_dot_grad, 1.0 / 0.26) > 0.0);
        assert_eq!(d.rate(1.0, 1.0, 0.0, 1.0, dx_dot_grad, 1.0 / 0.26), 0.0);
    }
}
