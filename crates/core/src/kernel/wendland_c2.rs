//! The Wendland C2 kernel (Wendland 1995), support radius 2h, as SPH uses it (Dehnen & Aly
//! 2012, eqs. 4 and Table 1, with their support H = 2h).
//!
//! With q = r / h and t = 1 - q/2 (zero beyond q = 2):
//! - 2D and 3D: w(q) = t^4 (1 + 2q), dw/dq = -5 q t^3;
//!   sigma_2 = 7 / (4 pi), sigma_3 = 21 / (16 pi).
//! - 1D: w(q) = t^3 (1 + 3q/2), dw/dq = -3 q t^2; sigma_1 = 5 / 8.
//!
//! Why it is offered beside the paper's cubic spline: its Fourier transform is positive, so a
//! particle distribution under pressure has no pairing mode at any neighbour count (Dehnen &
//! Aly 2012), where the cubic spline's gradient falls to zero inside q = 2/3 and lets close
//! pairs form at h = 2 dx (the clumped pairs of `validation/cylinder_re100`).

use crate::kernel::KernelShape;

/// Wendland C2 kernel for dimension `D`.
#[derive(Clone, Copy, Debug, Default)]
pub struct WendlandC2<const D: usize>;

impl<const D: usize> WendlandC2<D> {
    /// Normalisation constant sigma_D (W = sigma_D / h^D w(q)).
    pub const fn sigma() -> f64 {
        match D {
            1 => 5.0 / 8.0,
            2 => 7.0 / (4.0 * std::f64::consts::PI),
            _ => 21.0 / (16.0 * std::f64::consts::PI),
        }
    }

    /// w(q) and dw/dq, without branches: t = (1 - q/2)_+.
    #[inline(always)]
    fn shape(q: f64) -> (f64, f64) {
        let t = (1.0 - 0.5 * q).max(0.0);
        let t2 = t * t;
        if D == 1 {
            (t2 * t * (1.0 + 1.5 * q), -3.0 * q * t2)
        } else {
            let t3 = t2 * t;
            (t3 * t * (1.0 + 2.0 * q), -5.0 * q * t3)
        }
    }

    /// W(r, h) and dW/dr from 1/h.
    #[inline(always)]
    pub fn value_and_derivative(r: f64, inverse_h: f64) -> (f64, f64) {
        let (w, dw) = Self::shape(r * inverse_h);
        let mut norm = Self::sigma();
        for _ in 0..D {
            norm *= inverse_h;
        }
        (norm * w, norm * inverse_h * dw)
    }
}

impl<const D: usize> KernelShape<D> for WendlandC2<D> {
    #[inline(always)]
    fn value_and_derivative(r: f64, inverse_h: f64) -> (f64, f64) {
        Self::value_and_derivative(r, inverse_h)
    }
}
