//! The collapse warning end to end: a particle kicked to five times the sound speed makes
//! the stable step fall six-fold or more in one step; `advance` returns after that step with
//! a warning that names it or a neighbour, and a twin run without the watch takes the same
//! trajectory.

mod common;

use throughflow_core::settings::{ArtificialViscosity, KernelCorrection, PhysicsSettings};
use throughflow_core::{SearchBox, Simulation};

const KICKED: usize = 37;
/// Far past any end time: the tests end their `advance` calls by step counts.
const NEVER: f64 = 1e9;

fn box_simulation(collapse_warning: Option<f64>) -> Simulation<2> {
    let n = 16;
    let dx = 1.0 / n as f64;
    let particles = common::jittered_lattice::<2>(n, dx, 0.1, 1.3, 5);
    let mut settings: PhysicsSettings = common::settings(KernelCorrection::BonetLok);
    settings.artificial_viscosity = Some(ArtificialViscosity {
        alpha: 1.0,
        beta: 2.0,
        switch: None,
    });
    let sbox = SearchBox::new([0.0, 0.0], [1.0, 1.0], [true, true]).unwrap();
    let mut sim = Simulation::new(particles, settings, sbox).unwrap();
    sim.set_collapse_warning(collapse_warning).unwrap();
    sim
}

/// A velocity change of five sound speeds for the particle at `index`, none for the rest:
/// its CFL bound alone falls six-fold.
fn kick(sim: &Simulation<2>, index: usize) -> Vec<[f64; 2]> {
    let mut dv = vec![[0.0; 2]; sim.particles().len()];
    dv[index] = [5.0 * sim.particles().c[index], 0.0];
    dv
}

#[test]
fn a_kicked_particle_is_named_and_the_trajectory_is_unchanged() {
    let mut watched = box_simulation(Some(4.0));
    let mut twin = box_simulation(None);
    for sim in [&mut watched, &mut twin] {
        assert_eq!(sim.advance(NEVER, Some(250)).unwrap(), 250);
    }
    assert!(
        watched.take_warnings().is_empty(),
        "a quiet box warns of nothing"
    );

    let kicked_id = watched.particles().id[KICKED];
    let dv = kick(&watched, KICKED);
    watched.add_fluid_velocity(&dv).unwrap();
    twin.add_fluid_velocity(&dv).unwrap();
    let before = watched.next_time_step().dt;
    // The first step after the kick raises the warning, and `advance` returns after it.
    assert_eq!(watched.advance(NEVER, Some(50)).unwrap(), 1);
    let warnings = watched.take_warnings();
    assert_eq!(warnings.len(), 1, "{warnings:?}");
    let warning = &warnings[0];
    assert_eq!(warning.step, 251);
    assert!(warning.dt * 4.0 < warning.largest_recent, "{warning:?}");
    assert!(warning.largest_recent >= before);
    // The kicked particle or a neighbour it decelerates on impact (the force bound).
    let setter = warning
        .setter
        .as_ref()
        .expect("the particle that set the step");
    let kicked = watched
        .particles()
        .id
        .iter()
        .position(|&id| id == kicked_id)
        .unwrap();
    let (x, h) = (watched.particles().x[kicked], watched.particles().h[kicked]);
    let gap = [setter.position[0] - x[0], setter.position[1] - x[1]];
    assert!(gap[0].hypot(gap[1]) < 2.0 * h, "{warning}");
    assert!(warning.density_outlier.is_some());
    assert!(warning
        .to_string()
        .contains(&format!("particle id {}", setter.id)));

    // The same steps for both, then the same state to the bit.
    assert_eq!(watched.advance(NEVER, Some(4)).unwrap(), 4);
    assert_eq!(twin.advance(NEVER, Some(5)).unwrap(), 5);
    assert_eq!(watched.step_count(), twin.step_count());
    let (a, b) = (watched.particles(), twin.particles());
    assert_eq!(a.id, b.id);
    assert_eq!(a.x, b.x);
    assert_eq!(a.v, b.v);
    assert_eq!(a.rho, b.rho);
    assert_eq!(a.e, b.e);
    assert_eq!(watched.time(), twin.time());
}

#[test]
fn no_warning_in_the_first_two_windows() {
    let mut sim = box_simulation(Some(4.0));
    assert_eq!(sim.advance(NEVER, Some(120)).unwrap(), 120);
    let dv = kick(&sim, KICKED);
    sim.add_fluid_velocity(&dv).unwrap();
    assert_eq!(sim.advance(NEVER, Some(5)).unwrap(), 5);
    assert!(sim.take_warnings().is_empty());
}
