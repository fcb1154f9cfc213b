use super::*;

const KERNELS: [Kernel; 2] = [Kernel::CubicSpline, Kernel::WendlandC2];

/// Integrate W over space with the midpoint rule on a fine lattice and check it is one,
/// and check the first moment of the gradient: integral of x_i dW/dx_j = -delta_ij.
fn moments<const D: usize>(kernel: Kernel, n: usize) -> (f64, f64, f64) {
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
        total += kernel.value::<D>(r, h) * vol;
        let g = kernel.gradient::<D>(&p, r, h);
        diag += p[0] * g[0] * vol;
        if D > 1 {
            off += p[0] * g[D - 1] * vol;
        }
    }
    (total, diag, off)
}

#[test]
fn every_kernel_is_normalised_in_1d_2d_3d() {
    for kernel in KERNELS {
        let (t1, d1, _) = moments::<1>(kernel, 4000);
        let (t2, d2, o2) = moments::<2>(kernel, 800);
        let (t3, d3, o3) = moments::<3>(kernel, 120);
        for (t, d) in [(t1, d1), (t2, d2), (t3, d3)] {
            assert!((t - 1.0).abs() < 1e-4, "{kernel:?}: integral of W = {t}");
            assert!(
                (d + 1.0).abs() < 1e-3,
                "{kernel:?}: integral of x dW/dx = {d}"
            );
        }
        assert!(o2.abs() < 1e-10 && o3.abs() < 1e-10);
    }
}

#[test]
fn the_cubic_spline_forms_agree() {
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
        // the enum's dispatch is the struct's own function
        assert_eq!(
            Kernel::CubicSpline.value_and_derivative::<2>(r * h, 1.0 / h),
            (w, dw)
        );
    }
}

#[test]
fn every_derivative_matches_a_finite_difference() {
    for kernel in KERNELS {
        for &r in &[0.1, 0.7, 0.999, 1.001, 1.5, 1.99] {
            let e = 1e-6;
            let fd = |dim: usize| match dim {
                1 => (kernel.value::<1>(r + e, 1.3) - kernel.value::<1>(r - e, 1.3)) / (2.0 * e),
                _ => (kernel.value::<2>(r + e, 1.3) - kernel.value::<2>(r - e, 1.3)) / (2.0 * e),
            };
            let (_, d1) = kernel.value_and_derivative::<1>(r, 1.0 / 1.3);
            let (_, d2) = kernel.value_and_derivative::<2>(r, 1.0 / 1.3);
            assert!((fd(1) - d1).abs() < 1e-7, "{kernel:?} 1D at r = {r}");
            assert!((fd(2) - d2).abs() < 1e-7, "{kernel:?} 2D at r = {r}");
        }
        for q in [2.0, 2.5] {
            assert_eq!(kernel.value_and_derivative::<3>(q, 1.0), (0.0, 0.0));
        }
    }
}

/// The 2D Fourier transform of W(|x|, 1) at wavenumber k: 2 pi int_0^2 W(r) J0(k r) r dr,
/// with J0(z) = (1/pi) int_0^pi cos(z cos theta) d theta (the midpoint rule is spectrally
/// accurate on that periodic integrand).
fn fourier_2d(kernel: Kernel, k: f64) -> f64 {
    let (nr, nt) = (4000, 256);
    let dr = 2.0 / nr as f64;
    let dt = std::f64::consts::PI / nt as f64;
    let mut sum = 0.0;
    for i in 0..nr {
        let r = (i as f64 + 0.5) * dr;
        let j0: f64 = (0..nt)
            .map(|j| (k * r * ((j as f64 + 0.5) * dt).cos()).cos())
            .sum::<f64>()
            / nt as f64;
        sum += kernel.value::<2>(r, 1.0) * j0 * r * dr;
    }
    2.0 * std::f64::consts::PI * sum
}

/// The property the Wendland kernel is offered for (Dehnen & Aly 2012): a particle
/// distribution is stable against pairing when the kernel's Fourier transform is nowhere
/// negative. The 2D cubic spline's dips to -6.4e-4 of its k = 0 value near k h = 7.3; the
/// Wendland C2 kernel's stays positive.
#[test]
fn the_wendland_fourier_transform_is_positive_and_the_cubic_one_is_not() {
    assert!((fourier_2d(Kernel::CubicSpline, 0.0) - 1.0).abs() < 1e-6);
    let ks: Vec<f64> = (1..=120).map(|i| i as f64 * 0.125).collect();
    let cubic_min = ks
        .iter()
        .map(|&k| fourier_2d(Kernel::CubicSpline, k))
        .fold(f64::INFINITY, f64::min);
    assert!(
        cubic_min < -5e-4,
        "cubic spline's smallest transform {cubic_min}"
    );
    for &k in &ks {
        let f = fourier_2d(Kernel::WendlandC2, k);
        assert!(f > 0.0, "Wendland's transform {f} at k h = {k}");
    }
}
