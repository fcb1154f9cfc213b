//! What a pair (a, b) has before any model looks at it: the minimum-image displacement, the
//! distance, 1/h_ab and the kernel's value and gradient, for one pair (the separate
//! Bonet-Lok pass, the wall force, the tests). The rates pass computes the same for all of a
//! particle's pairs at once, column-wise (physics/pair_batch.rs).

use throughflow_neighbors::SearchBox;

use crate::kernel::{gradient_from_derivative, Kernel};
use crate::physics::particle_factors::{inverse_pair_h, ParticleFactors};
use crate::vector::{norm_squared, Vector};

#[derive(Clone, Copy, Debug)]
pub struct PairGeometry<const D: usize> {
    /// x_a - x_b (minimum image).
    pub dx: Vector<D>,
    pub r_squared: f64,
    pub r: f64,
    /// h_ab = (h_a + h_b) / 2 and its inverse.
    pub h: f64,
    pub inverse_h: f64,
    /// W(r, h_ab) and its (plain) gradient with respect to x_a.
    pub w: f64,
    pub grad_w: Vector<D>,
}

impl<const D: usize> PairGeometry<D> {
    #[inline(always)]
    pub fn of(
        kernel: Kernel,
        factors: &ParticleFactors<D>,
        sbox: &SearchBox<D>,
        a: usize,
        b: usize,
    ) -> Self {
        let (fa, fb) = (&factors[a], &factors[b]);
        let dx = sbox.displacement(&fa.x, &fb.x);
        let r_squared = norm_squared(&dx);
        let r = r_squared.sqrt();
        let inverse_h = inverse_pair_h(fa, fb);
        let (w, dw) = kernel.value_and_derivative::<D>(r, inverse_h);
        Self {
            dx,
            r_squared,
            r,
            h: 0.5 * (fa.h + fb.h),
            inverse_h,
            w,
            grad_w: gradient_from_derivative(&dx, r, dw),
        }
    }
}
