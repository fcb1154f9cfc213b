//! Against exact solutions of the linearised equations: the speed of a small acoustic wave
//! (1D) and the viscous decay of a shear wave (2D, paper eq. 7).

mod common;

use throughflow_core::settings::{KernelCorrection, PhysicalViscosity, ViscousForm};
use throughflow_core::{ParticleInit, ParticleKind, Particles, SearchBox, Simulation};

const TWO_PI: f64 = 2.0 * std::f64::consts::PI;

/// Complex amplitude of mode k of `field` sampled by particles: sum_b V_b f_b e^{-i k x_b}.
fn fourier_mode(x: &[f64], volume: &[f64], field: &[f64], k: f64) -> (f64, f64) {
    let mut re = 0.0;
    let mut im = 0.0;
    for i in 0..x.len() {
        re += volume[i] * field[i] * (k * x[i]).cos();
        im -= volume[i] * field[i] * (k * x[i]).sin();
    }
    (re, im)
}

/// Least-squares slope of y against t.
fn slope(t: &[f64], y: &[f64]) -> f64 {
    let n = t.len() as f64;
    let (mt, my) = (t.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let num: f64 = t.iter().zip(y).map(|(a, b)| (a - mt) * (b - my)).sum();
    let den: f64 = t.iter().map(|a| (a - mt) * (a - mt)).sum();
    num / den
}

/// Measured phase speed of a small right-going wave. Plain SPH carries an error of a few
/// per cent that does not shrink with resolution at fixed h/dx (the background pressure
/// times the kernel-sum error of the lattice: +4.5% at h/dx = 1.7, -5.7% at 2.5); the
/// Bonet-Lok correction removes it.
fn acoustic_wave_speed(correction: KernelCorrection) -> f64 {
    let (n, gamma, rho0) = (200, 1.4, 1.0);
    let p0 = 1.0 / gamma; // sound speed a = 1
    let eps = 1e-4;
    let k = TWO_PI;
    let dx = 1.0 / n as f64;
    let mut particles = Particles::<1>::new();
    for i in 0..n {
        let x = (i as f64 + 0.5) * dx;
        let wave = eps * (k * x).cos();
        // Right-going wave: u' = a rho'/rho0, p' = a^2 rho'. Equal masses would need moved
        // particles; equal spacing with the density perturbation carried by the mass instead.
        let rho = rho0 * (1.0 + wave);
        let p = p0 + rho0 * wave;
        particles.push(ParticleInit {
            x: [x],
            v: [wave],
            rho,
            e: p / ((gamma - 1.0) * rho),
            m: rho * dx,
            h: 1.7 * dx,
            kind: ParticleKind::Fluid,
        });
    }
    let sbox = SearchBox::new([0.0], [1.0], [true]).unwrap();
    let mut sim = Simulation::new(particles, common::settings(correction), sbox).unwrap();
    let (mut times, mut phases) = (Vec::new(), Vec::new());
    let mut last_phase = 0.0;
    for s in 1..=20 {
        let t = 0.05 * s as f64;
        sim.advance(t, None).unwrap();
        let p = sim.particles();
        let x: Vec<f64> = p.x.iter().map(|x| x[0]).collect();
        let volume: Vec<f64> = (0..p.len()).map(|i| p.volume(i)).collect();
        let drho: Vec<f64> = p.rho.iter().map(|r| r - rho0).collect();
        let (re, im) = fourier_mode(&x, &volume, &drho, k);
        // A right-going wave cos(k(x - a t)) has phase -k a t: unwrap continuously.
        let mut phase = im.atan2(re);
        while phase > last_phase + std::f64::consts::PI {
            phase -= TWO_PI;
        }
        while phase < last_phase - std::f64::consts::PI {
            phase += TWO_PI;
        }
        last_phase = phase;
        times.push(t);
        phases.push(phase);
    }
    let speed = -slope(&times, &phases) / k;
    println!("{correction:?}: wave speed {speed:.6} (exact 1)");
    speed
}

#[test]
fn acoustic_wave_travels_at_the_sound_speed() {
    let error = (acoustic_wave_speed(KernelCorrection::BonetLok) - 1.0).abs();
    assert!(error < 0.005, "wave speed error {error}");
}

/// Which way a shear wave's velocity varies on the square lattice.
#[derive(Clone, Copy, Debug)]
enum ShearAxis {
    /// u_x = U0 sin(k y): the shear is along a lattice axis.
    Lattice,
    /// u = U0 (1, -1)/sqrt 2 sin(k (x + y)): the shear is along a lattice diagonal.
    Diagonal,
}

fn shear_wave_decay(
    correction: KernelCorrection,
    form: ViscousForm,
    axis: ShearAxis,
    n: usize,
) -> f64 {
    let (gamma, rho0, u0, mu) = (1.4, 1.0, 0.01, 0.01);
    let dx = 1.0 / n as f64;
    let p0 = 1.0 / gamma;
    let k = TWO_PI;
    // the wave vector and the unit velocity direction
    let (wave, direction) = match axis {
        ShearAxis::Lattice => ([0.0, k], [1.0, 0.0]),
        ShearAxis::Diagonal => ([k, k], [0.5f64.sqrt(), -(0.5f64.sqrt())]),
    };
    let phase = |x: &[f64; 2]| wave[0] * x[0] + wave[1] * x[1];
    let mut particles = Particles::<2>::new();
    for j in 0..n {
        for i in 0..n {
            let x = [(i as f64 + 0.5) * dx, (j as f64 + 0.5) * dx];
            let amplitude = u0 * phase(&x).sin();
            particles.push(ParticleInit {
                x,
                v: [amplitude * direction[0], amplitude * direction[1]],
                rho: rho0,
                e: p0 / ((gamma - 1.0) * rho0),
                m: rho0 * dx * dx,
                h: 2.0 * dx,
                kind: ParticleKind::Fluid,
            });
        }
    }
    let mut settings = common::settings(correction);
    settings.physical_viscosity = Some(PhysicalViscosity { mu, form });
    let sbox = SearchBox::new([0.0, 0.0], [1.0, 1.0], [true, true]).unwrap();
    let mut sim = Simulation::new(particles, settings, sbox).unwrap();
    let (mut times, mut log_amp) = (Vec::new(), Vec::new());
    for s in 0..=10 {
        let t = 0.1 * s as f64;
        sim.advance(t, None).unwrap();
        let p = sim.particles();
        // Amplitude of the sin mode of u . direction.
        let mut num = 0.0;
        let mut den = 0.0;
        for i in 0..p.len() {
            let sine = phase(&p.x[i]).sin();
            let along = p.v[i][0] * direction[0] + p.v[i][1] * direction[1];
            num += p.volume(i) * along * sine;
            den += p.volume(i) * sine * sine;
        }
        times.push(t);
        log_amp.push((num / den).ln());
    }
    let measured = -slope(&times, &log_amp);
    let exact = mu / rho0 * (wave[0] * wave[0] + wave[1] * wave[1]);
    let error = (measured - exact) / exact;
    println!(
        "{correction:?}, {form:?}, {axis:?}, n = {n}: decay rate {measured:.5}, exact {exact:.5}, \
         error {:+.2}%",
        100.0 * error
    );
    error
}

#[test]
fn shear_wave_decays_at_the_viscous_rate() {
    // h/dx = 2, the paper's 2D ratio (1.3 is too few neighbours in 2D: 15-20% error).
    for n in [32, 64] {
        let error = shear_wave_decay(
            KernelCorrection::BonetLok,
            ViscousForm::ProjectedOnSeparation,
            ShearAxis::Lattice,
            n,
        );
        assert!(
            error.abs() < 0.05,
            "decay-rate error {error} at {n} particles per wavelength"
        );
    }
    // Morris's form: its lattice error is the eta^2 softening's -1.3% plus the finite
    // wavelength's (-1.2% at 32 per wavelength, a quarter of that at 64).
    let error = shear_wave_decay(
        KernelCorrection::BonetLok,
        ViscousForm::AlongVelocityDifference,
        ShearAxis::Lattice,
        64,
    );
    assert!(
        error.abs() < 0.02,
        "Morris: decay-rate error {error} at 64 per wavelength"
    );
}

#[test]
fn morris_viscosity_is_the_same_along_the_lattice_axes_and_diagonals() {
    // On the square lattice the paper's eq. 7 gives 0.964 mu for a shear along the axes and
    // 1.010 mu along the diagonals (its viscosity is a fourth moment of the kernel sum);
    // Morris's form gives 0.987 mu both ways (a second moment, less the eta^2 softening).
    // 32 particles per wavelength both ways (the diagonal wave is sqrt 2 shorter: 45 rows
    // give it 31.8), so the error of the finite wavelength is the same in both.
    let rate = |form, axis| {
        let n = match axis {
            ShearAxis::Lattice => 32,
            ShearAxis::Diagonal => 45,
        };
        shear_wave_decay(KernelCorrection::BonetLok, form, axis, n)
    };
    let morris = ViscousForm::AlongVelocityDifference;
    let paper = ViscousForm::ProjectedOnSeparation;
    let (morris_axis, morris_diagonal) = (
        rate(morris, ShearAxis::Lattice),
        rate(morris, ShearAxis::Diagonal),
    );
    let (paper_axis, paper_diagonal) = (
        rate(paper, ShearAxis::Lattice),
        rate(paper, ShearAxis::Diagonal),
    );
    assert!(
        (morris_axis - morris_diagonal).abs() < 0.005,
        "Morris: anisotropy {morris_axis:+.4} against {morris_diagonal:+.4}"
    );
    // the paper's anisotropy, which the test would not see if the two forms were swapped
    assert!(
        paper_diagonal - paper_axis > 0.03,
        "eq. 7: decay-rate errors {paper_axis:+.4} (axes) and {paper_diagonal:+.4} (diagonals)"
    );
    assert!(
        morris_axis.abs() < paper_axis.abs(),
        "Morris {morris_axis:+.4}, eq. 7 {paper_axis:+.4}"
    );
}
