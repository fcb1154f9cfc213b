//! The cubic B-spline kernel of Monaghan & Lattanzio (1985), support radius 2h.
//!
//! W(r, h) = sigma_D / h^D * w(q), q = r / h, with
//! w(q) = 1 - 3/2 q^2 + 3/4 q^3 for 0 <= q < 1, 1/4 (2 - q)^3 for 1 <= q < 2, 0 beyond.
//! sigma_1 = 2/3, sigma_2 = 10 / (7 pi), sigma_3 = 1 / pi make the integral over space one.

use crate::vector::Vector;

/// The kernel's support radius in units of h.
pub const SUPPORT_RADIUS_IN_H: f64 = 2.0;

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

    /// Support radius 2h.
    #[inline]
    pub fn support(h: f64) -> f64 {
        SUPPORT_RADIUS_IN_H * h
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

    /// Gradient with respect to x_a of W(x_a - x_b), given `dx = x_a - x_b` and r = |dx|.
    /// Zero at r = 0 (the kernel is smooth there).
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

    /// grad W = dW/dr dx / r from a derivative already computed (0 at r = 0).
    #[inline(always)]
    pub fn gradient_from_derivative(dx: &Vector<D>, r: f64, dw: f64) -> Vector<D> {
        if r > 0.0 {
            let scale = dw / r;
            dx.map(|d| d * scale)
        } else {
            [0.0; D]
        }
    }

    /// W(r, h) from 1/h.
    #[inline(always)]
    pub fn value_from_inverse(r: f64, inverse_h: f64) -> f64 {
        Self::value_and_derivative(r, inverse_h).0
    }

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

#[cfg(test)]
mod tests {
    use super::*;

    /// Integrate W over space with the midpoint rule on a fine lattice and check it is one,
    /// and check the first moment of the gradient: integral of x_i dW/dx_j = -delta_ij.
    fn moments<const D: usize>(n: usize) -> (f64, f64, f64) {
        let h = 1.0;
        let dx = 4.0 * h / n as f64;
        let mut total = 0.0;
        let mut diag = 0.0;
        let mut off = 0.0;
        let count = n.pow(D as u32);
        for flat in 0..count {
            let mut p = [0.0; D];
            let mut rest = flat;
            for v in p.iter_mut() {
                *v = -2.0 * h + (rest % n) as f64 * dx + 0.5 * dx;
                rest /= n;
            }
            let r = crate::vector::norm(&p);
            let vol = dx.powi(D as i32);
            total += CubicSpline::<D>::value(r, h) * vol;
            let g = CubicSpline::<D>::gradient(&p, r, h);
            diag += p[0] * g[0] * vol;
            if D > 1 {
                off += p[0] * g[D - 1] * vol;
            }
        }
        (total, diag, off)
    }

    #[test]
    fn normalised_in_1d_2d_3d() {
        let (t1, d1, _) = moments::<1>(4000);
        let (t2, d2, o2) = moments::<2>(800);
        let (t3, d3, o3) = moments::<3>(120);
        for (t, d) in [(t1, d1), (t2, d2), (t3, d3)] {
            assert!((t - 1.0).abs() < 1e-4, "integral of W = {t}");
            assert!((d + 1.0).abs() < 1e-3, "integral of x dW/dx = {d}");
        }
        assert!(o2.abs() < 1e-10 && o3.abs() < 1e-10);
    }

    #[test]
    fn the_inverse_h_forms_match_value_and_derivative() {
        for &r in &[0.0, 0.1, 0.7, 0.999, 1.0, 1.001, 1.5, 1.99, 2.0, 2.5] {
            let h = 1.3;
            let (w, dw) = CubicSpline::<2>::value_and_derivative(r * h, 1.0 / h);
            let close = |a: f64, b: f64| (a - b).abs() <= 1e-14 * (1.0 + b.abs());
            assert!(close(w, CubicSpline::<2>::value(r * h, h)), "W at q = {r}");
            assert!(
                close(dw, CubicSpline::<2>::derivative(r * h, h)),
                "dW at q = {r}"
            );
            let w3 = CubicSpline::<3>::value_from_inverse(r * h, 1.0 / h);
            assert!(close(w3, CubicSpline::<3>::value(r * h, h)));
        }
    }

    #[test]
    fn derivative_matches_finite_difference() {
        for &r in &[0.1, 0.7, 0.999, 1.001, 1.5, 1.99] {
            let e = 1e-6;
            let fd = (CubicSpline::<2>::value(r + e, 1.3) - CubicSpline::<2>::value(r - e, 1.3))
                / (2.0 * e);
            assert!((fd - CubicSpline::<2>::derivative(r, 1.3)).abs() < 1e-7);
        }
        assert_eq!(CubicSpline::<3>::value(2.0, 1.0), 0.0);
        assert_eq!(CubicSpline::<3>::derivative(2.0, 1.0), 0.0);
    }
}
