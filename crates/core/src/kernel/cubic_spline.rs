//! The cubic B-spline kernel of Monaghan & Lattanzio (1985), support radius 2h.
//!
//! W(r, h) = sigma_D / h^D * w(q), q = r / h, with
//! w(q) = 1 - 3/2 q^2 + 3/4 q^3 for 0 <= q < 1, 1/4 (2 - q)^3 for 1 <= q < 2, 0 beyond.
//! sigma_1 = 2/3, sigma_2 = 10 / (7 pi), sigma_3 = 1 / pi make the integral over space one.

use crate::kernel::KernelShape;
use crate::vector::Vector;

/// Cubic spline kernel for dimension `D`.
#[derive(Clone, Copy, Debug, Default)]
pub struct CubicSpline<const D: usize>;

impl<const D: usize> CubicSpline<D> {
    /// Normalisation constant sigma_D.
    pub const fn sigma() -> f64 {
        match D {
            1 => 2.0 / 3.0,
            2 => 10.0 / (7.0 * std::f64::consts::PI),
            _ => 1.0 / std::f64::consts::PI,
        }
    }

    #[inline]
    fn h_power(h: f64) -> f64 {
        match D {
            1 => h,
            2 => h * h,
            _ => h * h * h,
        }
    }

    /// W(r, h).
    #[inline]
    pub fn value(r: f64, h: f64) -> f64 {
        let q = r / h;
        let w = if q < 1.0 {
            1.0 - 1.5 * q * q + 0.75 * q * q * q
        } else if q < 2.0 {
            let t = 2.0 - q;
            0.25 * t * t * t
        } else {
            0.0
        };
        Self::sigma() / Self::h_power(h) * w
    }

    /// dW/dr at distance r.
    #[inline]
    pub fn derivative(r: f64, h: f64) -> f64 {
        let q = r / h;
        let dw = if q < 1.0 {
            -3.0 * q + 2.25 * q * q
        } else if q < 2.0 {
            let t = 2.0 - q;
            -0.75 * t * t
        } else {
            0.0
        };
        Self::sigma() / (Self::h_power(h) * h) * dw
    }

    /// W(r, h) and dW/dr together, from 1/h: the pair loops' form (no division; the same
    /// polynomial as `value` and `derivative`).
    #[inline(always)]
    pub fn value_and_derivative(r: f64, inverse_h: f64) -> (f64, f64) {
        let q = r * inverse_h;
        let (w, dw) = if q < 1.0 {
            (
                1.0 - 1.5 * q * q + 0.75 * q * q * q,
                -3.0 * q + 2.25 * q * q,
            )
        } else if q < 2.0 {
            let t = 2.0 - q;
            (0.25 * t * t * t, -0.75 * t * t)
        } else {
            (0.0, 0.0)
        };
        let norm = Self::sigma() * Self::h_power(inverse_h);
        (norm * w, norm * inverse_h * dw)
    }

    /// W(r, h) from 1/h.
    #[inline(always)]
    pub fn value_from_inverse(r: f64, inverse_h: f64) -> f64 {
        Self::value_and_derivative(r, inverse_h).0
    }

    /// Gradient with respect to x_a of W(x_a - x_b), given `dx = x_a - x_b` and r = |dx|.
    /// Zero at r = 0 (the kernel is smooth there).
    #[inline]
    pub fn gradient(dx: &Vector<D>, r: f64, h: f64) -> Vector<D> {
        if r <= 0.0 {
            return [0.0; D];
        }
        let f = Self::derivative(r, h) / r;
        let mut g = *dx;
        for v in g.iter_mut() {
            *v *= f;
        }
        g
    }
}

impl<const D: usize> KernelShape<D> for CubicSpline<D> {
    #[inline(always)]
    fn value_and_derivative(r: f64, inverse_h: f64) -> (f64, f64) {
        Self::value_and_derivative(r, inverse_h)
    }
}
