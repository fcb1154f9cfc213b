//! Fixed wall particles: a gas at rest against a wall stays at rest, and gas driven into a
//! wall does not cross it.

mod common;

use throughflow_core::settings::{
    KernelCorrection, PhysicalViscosity, ViscousForm, WallDensity, WallNormalVelocity,
};
use throughflow_core::{ParticleInit, ParticleKind, Particles, SearchBox, Simulation};

const GAMMA: f64 = 1.4;

/// A periodic-in-x channel: fluid above y = 0, `layers` rows of wall below it.
fn channel(n: usize, rows: usize, layers: usize, v_down: f64) -> (Particles<2>, SearchBox<2>) {
    let dx = 1.0 / n as f64;
    let mut p = Particles::new();
    for j in 0..rows + layers {
        for i in 0..n {
            let y = (j as f64 - layers as f64 + 0.5) * dx;
            let wall = j < layers;
            p.push(ParticleInit {
                x: [(i as f64 + 0.5) * dx, y],
                v: if wall { [0.0, 0.0] } else { [0.0, -v_down] },
                rho: 1.0,
                e: 1.0 / (GAMMA * (GAMMA - 1.0)),
                m: dx * dx,
                h: 2.0 * dx,
                kind: if wall {
                    ParticleKind::Wall
                } else {
                    ParticleKind::Fluid
                },
            });
        }
    }
    let sbox = SearchBox::new([0.0, 0.0], [1.0, 0.0], [true, false]).unwrap();
    (p, sbox)
}

#[test]
fn gas_at_rest_on_a_wall_stays_at_rest() {
    let (particles, sbox) = channel(20, 10, 4, 0.0);
    let mut settings = common::settings(KernelCorrection::BonetLok);
    settings.physical_viscosity = Some(PhysicalViscosity {
        mu: 0.01,
        form: ViscousForm::ProjectedOnSeparation,
    });
    let mut sim = Simulation::new(particles, settings, sbox).unwrap();
    sim.advance(0.05, None).unwrap();
    let p = sim.particles();
    // Away from the free top (within 3 rows of it the one-sided support acts), the fluid next
    // to the wall feels no force.
    let worst = (0..p.len())
        .filter(|&i| p.kind[i] == ParticleKind::Fluid && p.x[i][1] < 0.3)
        .map(|i| p.v[i][1].abs().max(p.v[i][0].abs()))
        .fold(0.0, f64::max);
    assert!(
        worst < 1e-10,
        "spurious velocity {worst:e} next to the wall"
    );
}

#[test]
fn gas_driven_into_a_wall_does_not_cross_it() {
    let (particles, sbox) = channel(20, 10, 4, 0.1);
    let mut settings = common::settings(KernelCorrection::BonetLok);
    settings.physical_viscosity = Some(PhysicalViscosity {
        mu: 0.01,
        form: ViscousForm::ProjectedOnSeparation,
    });
    let mut sim = Simulation::new(particles, settings, sbox).unwrap();
    sim.advance(0.5, None).unwrap(); // the gas would move 1 dx (0.05) into the wall
    let p = sim.particles();
    let lowest = (0..p.len())
        .filter(|&i| p.kind[i] == ParticleKind::Fluid)
        .map(|i| p.x[i][1])
        .fold(f64::INFINITY, f64::min);
    assert!(
        lowest > 0.0,
        "a fluid particle crossed the wall: y = {lowest}"
    );
    // The wall has pushed back: the gas next to it is compressed.
    let near_wall_max_rho = (0..p.len())
        .filter(|&i| p.kind[i] == ParticleKind::Fluid && p.x[i][1] < 0.1)
        .map(|i| p.rho[i])
        .fold(0.0, f64::max);
    assert!(
        near_wall_max_rho > 1.01,
        "no compression at the wall: {near_wall_max_rho}"
    );
    // The wall particles took the compressed fluid's pressure (they started at 1/gamma).
    let wall_max_p = (0..p.len())
        .filter(|&i| p.kind[i] == ParticleKind::Wall)
        .map(|i| p.p[i])
        .fold(0.0, f64::max);
    assert!(
        wall_max_p > 1.01 / GAMMA,
        "wall pressure did not follow the fluid: {wall_max_p}"
    );
}

#[test]
fn a_fluid_particle_pressed_against_the_wall_raises_the_wall_pressure_under_it() {
    // The wall's density follows its kernel sum relative to the initial layout, so a fluid
    // particle moving toward the wall meets a higher wall pressure: the restoring force the
    // corrected pressure sum needs. The same with the wall part at the fluid's density.
    for form in [WallDensity::KernelSum, WallDensity::FluidReferenced] {
        pressed_particle_raises_the_wall_under_it(form);
    }
}

fn pressed_particle_raises_the_wall_under_it(form: WallDensity) {
    let (mut particles, sbox) = channel(20, 10, 4, 0.0);
    // the first fluid row, column 7, thrown at the wall at the sound speed (c = 1)
    let pushed = 4 * 20 + 7;
    particles.v[pushed] = [0.0, -1.0];
    let mut settings = common::settings(KernelCorrection::BonetLok);
    settings.wall_density = form;
    let mut sim = Simulation::new(particles, settings, sbox).unwrap();
    let p0 = sim.particles().p.clone();
    sim.advance(0.01, None).unwrap(); // it moves about 0.2 dx
    let p = sim.particles();
    // the store is re-sorted by cell as it runs: find particles by id (= initial index)
    let index_of = |id: usize| p.id.iter().position(|&i| i == id as u64).unwrap();
    let (below0, far0) = (3 * 20 + 7, 3 * 20 + 17); // the wall particle under it, one far
    let (below, far) = (index_of(below0), index_of(far0));
    // its density (the kernel sum) rose, not only its energy (the fluid's, averaged)
    assert!(
        p.rho[below] > 1.003,
        "{form:?}: wall density under the particle {}",
        p.rho[below]
    );
    assert!(
        p.p[below] > p0[below0] * 1.005,
        "{form:?}: wall pressure under the particle {} (was {})",
        p.p[below],
        p0[below0]
    );
    assert!(
        (p.p[far] / p0[far0] - 1.0).abs() < 1e-6,
        "{form:?}: far wall changed: {}",
        p.p[far]
    );
}

/// The lowest position the pushed particle of the first fluid row reaches when thrown at the
/// wall at `speed` (c = 1), over 0.1 time units, with the wall density `form`.
fn lowest_reach(
    speed: f64,
    contact: Option<throughflow_core::settings::WallContact>,
    form: WallDensity,
) -> f64 {
    let (mut particles, sbox) = channel(20, 10, 4, 0.0);
    let pushed = 4 * 20 + 7;
    particles.v[pushed] = [0.0, -speed];
    let mut settings = common::settings(KernelCorrection::BonetLok);
    settings.wall_contact = contact;
    settings.wall_density = form;
    let mut sim = Simulation::new(particles, settings, sbox).unwrap();
    let mut lowest = f64::INFINITY;
    while sim.time() < 0.1 {
        sim.advance(0.1, Some(1)).unwrap();
        let p = sim.particles();
        let i = p.id.iter().position(|&id| id == pushed as u64).unwrap();
        lowest = lowest.min(p.x[i][1]);
    }
    lowest
}

#[test]
fn the_contact_force_turns_back_a_particle_thrown_at_the_wall() {
    // The plain sum with a short range, and the Shepard wall (no restoring pressure of its
    // own: only the contact force, and the repulsive term, off here, turn a particle back)
    // and the linearly continued one, with the cylinder cases' range.
    for (form, range) in [
        (WallDensity::KernelSum, 0.75),
        (WallDensity::FluidShepard, 0.9),
        (WallDensity::FluidLinear, 0.9),
    ] {
        contact_turns_back_a_thrown_particle(form, range);
    }
}

fn contact_turns_back_a_thrown_particle(form: WallDensity, range: f64) {
    // dx = 0.05: the first fluid row sits at y = dx/2, the top wall row at -dx/2.
    let dx = 0.05;
    let contact = throughflow_core::settings::WallContact {
        strength: 1.0,
        range,
    };
    let without = lowest_reach(2.0, None, form);
    let with = lowest_reach(2.0, Some(contact), form);
    eprintln!("{form:?}: lowest reach {without} without, {with} with the contact force");
    // Without it the corrected pressure lets the particle through to the wall row; with it
    // the particle stops short of the surface's wall side.
    assert!(
        without < 0.0,
        "{form:?}: the wall alone already stops it at {without}"
    );
    assert!(
        with > -0.5 * dx + 0.3 * dx,
        "{form:?}: reached {with} with the contact force"
    );
    assert!(with > without + 0.2 * dx, "{form:?}: {with} vs {without}");
}

/// The densities of the wall row next to the fluid (y = -dx/2, in x order) after the walls
/// took their reference sums in the channel's initial layout and `change` then altered the
/// fluid, one step of 1e-12 later.
fn top_wall_row_after(form: WallDensity, change: impl Fn(&mut Particles<2>)) -> Vec<f64> {
    let (particles, sbox) = channel(20, 10, 4, 0.0);
    let mut settings = common::settings(KernelCorrection::BonetLok);
    settings.wall_density = form;
    let mut sim = Simulation::new(particles, settings.clone(), sbox).unwrap();
    sim.advance(1e-12, Some(1)).unwrap(); // the walls take their reference sums
    let mut state = sim.state();
    change(&mut state.particles);
    let mut sim = Simulation::from_state(settings, sbox, Vec::new(), state).unwrap();
    let t = sim.time();
    sim.advance(t + 1e-12, Some(1)).unwrap();
    let p = sim.particles();
    let dx = 1.0 / 20.0;
    let mut top: Vec<(f64, f64)> = (0..p.len())
        .filter(|&i| p.kind[i] == ParticleKind::Wall && (p.x[i][1] + 0.5 * dx).abs() < 1e-9)
        .map(|i| (p.x[i][0], p.rho[i]))
        .collect();
    assert_eq!(top.len(), 20);
    top.sort_by(|a, b| a.0.total_cmp(&b.0));
    top.into_iter().map(|(_, rho)| rho).collect()
}

/// The wall's density beside a fluid compressed uniformly by `eps` after the wall took its
/// reference (the fluid's rows pressed toward the surface y = 0 by 1 / (1 + eps), its
/// density raised by (1 + eps) to match), as a fraction of the fluid's rise it falls short
/// by: (rho_f - rho_w) / (rho_f - rho_0), for the wall row next to the fluid.
fn wall_shortfall_after_compression(form: WallDensity, eps: f64) -> f64 {
    let top = top_wall_row_after(form, |p| {
        for i in 0..p.len() {
            if p.kind[i] == ParticleKind::Fluid {
                p.x[i][1] /= 1.0 + eps;
                p.rho[i] *= 1.0 + eps;
                p.p[i] *= 1.0 + eps;
            }
        }
    });
    let rho_w = top.iter().sum::<f64>() / top.len() as f64;
    ((1.0 + eps) - rho_w) / eps
}

#[test]
fn a_fluid_referenced_wall_keeps_the_density_of_a_uniformly_compressed_fluid() {
    // A 1% compression (the front stagnation point of a cylinder at M = 0.14): the plain
    // kernel sum's wall part is fixed, so the wall row follows only the fluid's share of it.
    let plain = wall_shortfall_after_compression(WallDensity::KernelSum, 0.01);
    let referenced = wall_shortfall_after_compression(WallDensity::FluidReferenced, 0.01);
    assert!(
        (0.6..0.72).contains(&plain),
        "the plain kernel sum fell short by {plain:.3} of the fluid's rise (0.66 measured)"
    );
    assert!(
        referenced.abs() < 0.015,
        "the fluid-referenced wall fell short by {referenced:.4} of the fluid's rise \
         (plain sum: {plain:.3})"
    );
}

#[test]
fn the_fluid_density_walls_take_a_uniformly_compressed_fluid_density_exactly() {
    // The fluid's own Shepard density, or its linear fit, with nothing of the kernel sum:
    // under a uniform compression the wall row has the fluid's density to round-off.
    for form in [WallDensity::FluidShepard, WallDensity::FluidLinear] {
        let shortfall = wall_shortfall_after_compression(form, 0.01);
        assert!(
            shortfall.abs() < 1e-9,
            "{form:?}: the wall fell short by {shortfall:e} of the fluid's rise"
        );
    }
}

#[test]
fn a_fluid_linear_wall_continues_a_density_gradient_into_the_wall() {
    // The fluid's density rising away from the wall, rho = 1 + g y (at the shoulder of a
    // cylinder the pressure rises away from the surface): the first-order fit gives the
    // wall row the field's value at y = -dx/2; the Shepard average gives the value about
    // a kernel's reach out in the fluid.
    let (g, dx) = (0.2, 1.0 / 20.0);
    let gradient = |p: &mut Particles<2>| {
        for i in 0..p.len() {
            if p.kind[i] == ParticleKind::Fluid {
                let factor = 1.0 + g * p.x[i][1];
                p.rho[i] *= factor;
                p.p[i] *= factor;
            }
        }
    };
    let exact = 1.0 - g * 0.5 * dx;
    let worst = |rows: &[f64]| rows.iter().map(|r| (r - exact).abs()).fold(0.0, f64::max);
    let linear = worst(&top_wall_row_after(WallDensity::FluidLinear, gradient));
    let shepard = worst(&top_wall_row_after(WallDensity::FluidShepard, gradient));
    assert!(
        linear < 1e-12,
        "the linear wall is off the field by {linear:e}"
    );
    assert!(
        shepard > 0.5 * g * dx,
        "the Shepard wall was expected a spacing or more out along the field, off by {shepard:e}"
    );
}

/// The density of the wall particle under a fluid particle of the first row that is thrown
/// away from the wall at `speed` (c = 1) for 0.01 time units (about 0.2 dx at speed 1), less
/// that of a wall particle far from it, with the Shepard wall and proximity weight `kappa`.
fn wall_density_drop_under_a_gap(kappa: f64) -> f64 {
    let (mut particles, sbox) = channel(20, 10, 4, 0.0);
    let lifted = 4 * 20 + 7;
    particles.v[lifted] = [0.0, 1.0];
    let mut settings = common::settings(KernelCorrection::BonetLok);
    settings.wall_density = WallDensity::FluidShepard;
    settings.wall_proximity = kappa;
    let mut sim = Simulation::new(particles, settings, sbox).unwrap();
    sim.advance(0.01, None).unwrap();
    let p = sim.particles();
    let index_of = |id: usize| p.id.iter().position(|&i| i == id as u64).unwrap();
    let (below, far) = (index_of(3 * 20 + 7), index_of(3 * 20 + 17));
    p.rho[far] - p.rho[below]
}

#[test]
fn the_proximity_weight_lets_the_shepard_wall_answer_a_gap() {
    // kappa = 0: the Shepard density alone, which follows the fluid the lifted particle
    // pushes up against (it rises a little under the gap). kappa > 0 adds kappa times the
    // fluid-referenced sum's answer to the gap, which lowers the wall there and draws the
    // fluid back: the drop runs linearly from kappa = 0 to 1 (up to the small change the
    // different walls make to the motion over the run).
    let none = wall_density_drop_under_a_gap(0.0);
    let half = wall_density_drop_under_a_gap(0.5);
    let full = wall_density_drop_under_a_gap(1.0);
    eprintln!(
        "wall density drop under the gap: {none:e} / {half:e} / {full:e} at kappa 0 / 0.5 / 1"
    );
    let answer = full - none;
    assert!(
        full > 5e-3 && answer > 5e-3,
        "kappa = 1 does not answer the gap: {full:e} ({none:e} at 0)"
    );
    let midway = 0.5 * (none + full);
    assert!(
        (half - midway).abs() < 0.05 * answer,
        "kappa = 0.5 gives {half:e}, midway is {midway:e}"
    );
}

/// mu lap(v) of the fluid rows within `near` spacings of a flat wall when the fluid moves
/// at `velocity(y)`, from one short step: (v(dt) - v(0)) / dt with the pressure uniform.
fn viscous_acceleration_near_the_wall(
    form: ViscousForm,
    normal: WallNormalVelocity,
    velocity: impl Fn(f64) -> [f64; 2],
    near: f64,
) -> Vec<(f64, [f64; 2])> {
    let (n, rows, layers) = (20, 16, 4);
    let dx = 1.0 / n as f64;
    let (mut particles, sbox) = channel(n, rows, layers, 0.0);
    for i in 0..particles.len() {
        if particles.kind[i] == ParticleKind::Fluid {
            particles.v[i] = velocity(particles.x[i][1]);
        }
    }
    let offsets: Vec<[f64; 2]> = (0..particles.len())
        .map(|i| [0.0, -2.0 * particles.x[i][1].min(0.0)])
        .collect();
    let mut settings = common::settings(KernelCorrection::BonetLok);
    settings.physical_viscosity = Some(PhysicalViscosity { mu: 0.01, form });
    settings.wall_normal_velocity = normal;
    let mut sim = Simulation::new(particles, settings, sbox).unwrap();
    sim.set_wall_mirror_offsets(&offsets).unwrap();
    let dt = 1e-7;
    // a first step so that the rates the next one starts from have the mirror points
    sim.step(dt).unwrap();
    // by id: the step may reorder the store
    let before: std::collections::HashMap<u64, [f64; 2]> = sim
        .particles()
        .id
        .iter()
        .copied()
        .zip(sim.particles().v.iter().copied())
        .collect();
    sim.step(dt).unwrap();
    let p = sim.particles();
    let mut rows: Vec<(f64, [f64; 2])> = Vec::new();
    for row in 0..(near as usize) {
        let y = (row as f64 + 0.5) * dx;
        let members: Vec<usize> = (0..p.len())
            .filter(|&i| p.kind[i] == ParticleKind::Fluid && (p.x[i][1] - y).abs() < 0.1 * dx)
            .collect();
        let mean = |k: usize| {
            members
                .iter()
                .map(|&i| (p.v[i][k] - before[&p.id[i]][k]) / dt)
                .sum::<f64>()
                / members.len() as f64
        };
        rows.push((y, [mean(0), mean(1)]));
    }
    rows
}

#[test]
fn keeping_the_normal_velocity_gives_its_second_derivative_at_a_no_slip_wall() {
    // Near a no-slip wall the normal velocity starts quadratically, v_y = -y^2: its second
    // derivative is what raises the pressure at a stagnation point. Each viscous operator
    // has its own interior value on this lattice at h = 2 dx: Morris's 0.987 of mu lap v,
    // the paper's eq. 7 2.99 of it (it adds 2 mu grad div v for a compressible field).
    let exact = -2.0 * 0.01;
    for (form, interior) in [
        (ViscousForm::AlongVelocityDifference, 0.987),
        (ViscousForm::ProjectedOnSeparation, 2.986),
    ] {
        let ratios = |normal| -> Vec<f64> {
            viscous_acceleration_near_the_wall(form, normal, |y| [0.0, -y * y], 4.0)
                .iter()
                .map(|(_, acc)| acc[1] / exact / interior)
                .collect()
        };
        let reversed = ratios(WallNormalVelocity::Reversed);
        let kept = ratios(WallNormalVelocity::Kept);
        // The odd continuation about halves it in the first row (0.50 and 0.46 measured) ...
        assert!(
            (0.4..0.55).contains(&reversed[0]),
            "{form:?}, reversed: {reversed:?}"
        );
        // ... the even one gives the interior's in every row, to the mirror fit's error
        // (1.016 and 1.032 in the first row).
        for ratio in &kept {
            assert!((ratio - 1.0).abs() < 0.04, "{form:?}, kept: {kept:?}");
        }
    }
}

#[test]
fn a_linear_shear_feels_no_viscous_force_at_the_wall_either_way() {
    // v_x = y is continued exactly by the reversed tangential part in both forms.
    for normal in [WallNormalVelocity::Reversed, WallNormalVelocity::Kept] {
        let form = ViscousForm::AlongVelocityDifference;
        for (y, acc) in viscous_acceleration_near_the_wall(form, normal, |y| [y, 0.0], 4.0) {
            assert!(
                acc[0].abs() < 1e-8 && acc[1].abs() < 1e-8,
                "{normal:?}, y = {y}: {acc:?}"
            );
        }
    }
}
