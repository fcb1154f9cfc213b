//! Monaghan & Gingold (1983) artificial viscosity, paper eqs. 5-6:
//! Pi_ab = (-alpha c_ab phi_ab + beta phi_ab^2) / rho_ab if approaching, else 0,
//! phi_ab = h u_ab . r_ab / (r_ab^2 + eta^2), eta^2 = 0.01 h^2; c_ab, rho_ab are pair means.

use crate::settings::{ArtificialViscosity, ViscositySwitch};

impl ViscositySwitch {
    /// D alpha / Dt of a particle with coefficient `alpha` under `compression` = max(-div u, 0).
    #[inline]
    pub fn rate(&self, alpha: f64, alpha_max: f64, compression: f64, h: f64, c: f64) -> f64 {
        let decay_rate = self.decay * c / h;
        -(alpha - self.alpha_min) * decay_rate + compression * (alpha_max - alpha)
    }
}

/// eta^2 / h^2: keeps phi finite when two particles meet.
pub const ETA_SQUARED_OVER_H_SQUARED: f64 = 0.01;

impl ArtificialViscosity {
    /// Pi_ab for a pair with `du_dot_dx` = (u_a - u_b).(x_a - x_b) = u_ab . r_ab.
    #[inline]
    pub fn pi(&self, h: f64, c_mean: f64, rho_mean: f64, du_dot_dx: f64, r_squared: f64) -> f64 {
        let inverse_softened = 1.0 / (r_squared + ETA_SQUARED_OVER_H_SQUARED * h * h);
        self.pi_from(h, c_mean, rho_mean, du_dot_dx, inverse_softened)
    }

    /// `pi` with 1 / (r^2 + eta^2) given (the pair loop computes it once for every term).
    #[inline(always)]
    pub fn pi_from(
        &self,
        h: f64,
        c_mean: f64,
        rho_mean: f64,
        du_dot_dx: f64,
        inverse_softened_r_squared: f64,
    ) -> f64 {
        if du_dot_dx >= 0.0 {
            return 0.0;
        }
        let phi = h * du_dot_dx * inverse_softened_r_squared;
        (-self.alpha * c_mean * phi + self.beta * phi * phi) / rho_mean
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn acts_only_on_approaching_pairs_and_is_positive() {
        let av = ArtificialViscosity {
            alpha: 1.0,
            beta: 2.0,
            switch: None,
        };
        assert_eq!(av.pi(0.1, 1.0, 1.0, 0.3, 0.01), 0.0);
        assert!(av.pi(0.1, 1.0, 1.0, -0.3, 0.01) > 0.0);
    }
}
