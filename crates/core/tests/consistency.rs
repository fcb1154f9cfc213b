//! The corrected operators are exact for linear fields on irregular particles, with
//! truncated support at the edges of an open cloud, in 1D, 2D and 3D.

mod common;

use throughflow_core::correction::{rkpm_weights, BonetLok, RkpmSample};
use throughflow_core::kernel::Kernel;
use throughflow_core::physics::particle_factors::ParticleFactors;
use throughflow_core::settings::KernelCorrection;
use throughflow_core::vector::norm;
use throughflow_core::{SearchBox, Simulation};
use throughflow_neighbors::brute_force_neighbor_list;

fn linear<const D: usize>(x: &[f64; D]) -> f64 {
    let g = [0.7, -1.3, 0.4];
    1.5 + (0..D).map(|k| g[k] * x[k]).sum::<f64>()
}

const KERNELS: [Kernel; 2] = [Kernel::CubicSpline, Kernel::WendlandC2];

/// sum_b V_b (f_b - f_a) grad^ W~_ab must equal grad f at every particle, edges included,
/// with either kernel.
fn corrected_gradient_is_exact<const D: usize>(n: usize) {
    for kernel in KERNELS {
        corrected_gradient_is_exact_with::<D>(kernel, n);
    }
}

fn corrected_gradient_is_exact_with<const D: usize>(kernel: Kernel, n: usize) {
    let dx = 0.1;
    let particles = common::jittered_lattice::<D>(n, dx, 0.3, 1.3, 7 + D as u64);
    let sbox = SearchBox::<D>::open();
    let radii: Vec<f64> = particles.h.iter().map(|&h| 2.0 * h).collect();
    let list = brute_force_neighbor_list(&sbox, &particles.x, &radii).unwrap();
    let mut corr = BonetLok::<D>::default();
    corr.compute(
        &particles,
        &ParticleFactors::of(&particles),
        &list,
        &sbox,
        kernel,
        |_| true,
    );
    assert_eq!(corr.singular_count, 0);
    let g = [0.7, -1.3, 0.4];
    let mut worst: f64 = 0.0;
    for a in 0..particles.len() {
        let fa = linear(&particles.x[a]);
        let mut grad = [0.0; D];
        for &b in list.neighbors(a) {
            let b = b as usize;
            let d = sbox.displacement(&particles.x[a], &particles.x[b]);
            let r = norm(&d);
            let h = 0.5 * (particles.h[a] + particles.h[b]);
            let raw = kernel.gradient::<D>(&d, r, h);
            let cg = corr.corrected_gradient(a, kernel.value::<D>(r, h), &raw);
            let df = linear(&particles.x[b]) - fa;
            for k in 0..D {
                grad[k] += particles.volume(b) * df * cg[k];
            }
        }
        for k in 0..D {
            worst = worst.max((grad[k] - g[k]).abs());
        }
    }
    assert!(
        worst < 1e-11,
        "{kernel:?}, D = {D}: worst gradient error {worst:e}"
    );
}

#[test]
fn corrected_gradient_exact_for_linear_fields_1d() {
    corrected_gradient_is_exact::<1>(40);
}

#[test]
fn corrected_gradient_exact_for_linear_fields_2d() {
    corrected_gradient_is_exact::<2>(14);
}

#[test]
fn corrected_gradient_exact_for_linear_fields_3d() {
    corrected_gradient_is_exact::<3>(7);
}

/// With the correction on, the momentum equation gives -grad p / rho exactly for a linear
/// pressure at constant density (self term included), at the edges of the cloud too, with
/// either kernel.
#[test]
fn corrected_pressure_acceleration_is_exact_2d() {
    for kernel in KERNELS {
        corrected_pressure_acceleration_is_exact_with(kernel);
    }
}

fn corrected_pressure_acceleration_is_exact_with(kernel: Kernel) {
    let mut particles = common::jittered_lattice::<2>(12, 0.1, 0.25, 1.5, 3);
    let gamma = 1.4;
    for i in 0..particles.len() {
        let p = 2.0 + 0.5 * particles.x[i][0] - 0.25 * particles.x[i][1];
        particles.e[i] = p / ((gamma - 1.0) * particles.rho[i]);
    }
    let mut settings = common::settings(KernelCorrection::BonetLok);
    settings.kernel = kernel;
    let sim = Simulation::new(particles, settings, SearchBox::open()).unwrap();
    let mut worst: f64 = 0.0;
    for a in 0..sim.particles().len() {
        let dv = sim.particles().dv[a];
        worst = worst.max((dv[0] + 0.5).abs()).max((dv[1] - 0.25).abs());
    }
    assert!(
        worst < 1e-10,
        "{kernel:?}: worst acceleration error {worst:e}"
    );
}

/// RKPM reproduces a linear field at a point outside a cloud that lies on one side of it
/// (the situation of a boundary zone fed by interior particles only).
fn rkpm_exact_one_sided<const D: usize>() {
    let dx = 0.1;
    let particles = common::jittered_lattice::<D>(8, dx, 0.3, 1.5, 11);
    // Evaluation points just beyond the x0 = 0 face of the cloud, samples only with x0 > 0.
    let mut weights = Vec::new();
    for &xe in &[-0.02, -0.08, 0.0] {
        let mut point = [0.4; D];
        point[0] = xe;
        let samples: Vec<RkpmSample<D>> = (0..particles.len())
            .map(|b| RkpmSample {
                offset: std::array::from_fn(|k| particles.x[b][k] - point[k]),
                volume: particles.volume(b),
                h: particles.h[b],
            })
            .collect();
        rkpm_weights(&samples, &mut weights).unwrap();
        let value: f64 = (0..particles.len())
            .map(|b| weights[b] * linear(&particles.x[b]))
            .sum();
        let exact = linear(&point);
        assert!(
            (value - exact).abs() < 1e-11,
            "D = {D}, x = {xe}: {value} vs {exact}"
        );
    }
}

#[test]
fn rkpm_reproduces_linear_fields_from_one_sided_support() {
    rkpm_exact_one_sided::<1>();
    rkpm_exact_one_sided::<2>();
    rkpm_exact_one_sided::<3>();
}

#[test]
fn rkpm_reports_missing_support() {
    let mut w = Vec::new();
    let far = [RkpmSample {
        offset: [5.0, 0.0],
        volume: 1.0,
        h: 0.1,
    }];
    assert!(rkpm_weights(&far, &mut w).is_err());
}
