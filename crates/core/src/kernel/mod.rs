//! The smoothing kernels, W(r, h) = sigma_D / h^D w(r / h), both of support radius 2h:
//! the paper's cubic B-spline (`cubic_spline.rs`, the default) and the Wendland C2 kernel
//! (`wendland_c2.rs`, beyond the paper). `physics.kernel` picks one for every pair term,
//! the kernel corrections, the wall states and the particle shifting. The boundary zones'
//! least-squares fits (`boundary/extrapolate.rs`, `correction/rkpm.rs`) weight their samples
//! with the cubic spline whatever the choice: there it is a fit's weight function, not the
//! discretisation.
//!
//! Both have the same support, so the neighbour search does not depend on the choice.

mod cubic_spline;
mod wendland_c2;

pub use cubic_spline::CubicSpline;
pub use wendland_c2::WendlandC2;

use crate::vector::Vector;

/// The kernels' support radius in units of h.
pub const SUPPORT_RADIUS_IN_H: f64 = 2.0;

/// Support radius 2h (the same for every kernel here).
#[inline]
pub fn support(h: f64) -> f64 {
    SUPPORT_RADIUS_IN_H * h
}

/// One kernel's W and dW/dr from 1/h, for loops monomorphised per kernel (the pair
/// loops match on `Kernel` once, outside the loop, so each loop vectorises).
pub trait KernelShape<const D: usize> {
    fn value_and_derivative(r: f64, inverse_h: f64) -> (f64, f64);
}

/// Which kernel the SPH sums use.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Kernel {
    /// Monaghan & Lattanzio's cubic B-spline: the paper's.
    #[default]
    CubicSpline,
    /// Wendland C2: no pairing instability at any neighbour count.
    WendlandC2,
}

impl Kernel {
    /// W(r, h) and dW/dr at distance r, from 1/h.
    #[inline(always)]
    pub fn value_and_derivative<const D: usize>(self, r: f64, inverse_h: f64) -> (f64, f64) {
        match self {
            Self::CubicSpline => CubicSpline::<D>::value_and_derivative(r, inverse_h),
            Self::WendlandC2 => WendlandC2::<D>::value_and_derivative(r, inverse_h),
        }
    }

    /// W(r, h). (The cubic spline's own form, from r / h: the wall sums and the shifting
    /// tests were written with it, and 1/h would change their last digits.)
    #[inline]
    pub fn value<const D: usize>(self, r: f64, h: f64) -> f64 {
        match self {
            Self::CubicSpline => CubicSpline::<D>::value(r, h),
            Self::WendlandC2 => WendlandC2::<D>::value_and_derivative(r, 1.0 / h).0,
        }
    }

    /// W(r, h) from 1/h.
    #[inline(always)]
    pub fn value_from_inverse<const D: usize>(self, r: f64, inverse_h: f64) -> f64 {
        self.value_and_derivative::<D>(r, inverse_h).0
    }

    /// Gradient with respect to x_a of W(x_a - x_b), given `dx = x_a - x_b` and r = |dx|
    /// (zero at r = 0, where both kernels are smooth).
    #[inline]
    pub fn gradient<const D: usize>(self, dx: &Vector<D>, r: f64, h: f64) -> Vector<D> {
        match self {
            Self::CubicSpline => CubicSpline::<D>::gradient(dx, r, h),
            Self::WendlandC2 => {
                let (_, dw) = WendlandC2::<D>::value_and_derivative(r, 1.0 / h);
                gradient_from_derivative(dx, r, dw)
            }
        }
    }
}

/// grad W = dW/dr dx / r from a derivative already computed (0 at r = 0).
#[inline(always)]
pub fn gradient_from_derivative<const D: usize>(dx: &Vector<D>, r: f64, dw: f64) -> Vector<D> {
    if r > 0.0 {
        let scale = dw / r;
        dx.map(|d| d * scale)
    } else {
        [0.0; D]
    }
}

#[cfg(test)]
mod tests;
