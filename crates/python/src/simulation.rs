//! `throughflow._core.Simulation`: one Python class over the three dimensions.

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use throughflow_core::diagnostics::global_sums;
use throughflow_core::error::ParticleReport;
use throughflow_core::simulation::TimeStepCollapse;
use throughflow_core::{SearchBox, SimError, Simulation};

use crate::checkpoint::{state_from_dict, state_to_dict};
use crate::convert::{particles_from_dict, particles_to_dict, vectors_to_numpy};
use crate::settings::physics_settings;
use crate::zones::zones_from_list;
use crate::SimulationError;

enum AnySimulation {
    D1(Simulation<1>),
    D2(Simulation<2>),
    D3(Simulation<3>),
}

/// Run `$body` with `$s` bound to the concrete `Simulation<D>`.
macro_rules! dispatch {
    ($sim:expr, $s:ident => $body:expr) => {
        match $sim {
            AnySimulation::D1($s) => $body,
            AnySimulation::D2($s) => $body,
            AnySimulation::D3($s) => $body,
        }
    };
}

/// `AnySimulation` of dimension `$dim` from `$body`, with `$d` bound as a const to 1, 2 or 3.
macro_rules! for_dim {
    ($dim:expr, $d:ident => $body:expr) => {
        match $dim {
            1 => AnySimulation::D1({
                const $d: usize = 1;
                $body
            }),
            2 => AnySimulation::D2({
                const $d: usize = 2;
                $body
            }),
            3 => AnySimulation::D3({
                const $d: usize = 3;
                $body
            }),
            other => {
                return Err(PyValueError::new_err(format!(
                    "dim = {other}: the dimension must be 1, 2 or 3"
                )))
            }
        }
    };
}

/// Bad input becomes ValueError; a failed run SimulationError, whose `particles` attribute
/// lists the particles involved (id, kind, position, quantity, value) for the failure file.
fn to_py_err(e: SimError) -> PyErr {
    let particles = match &e {
        SimError::InvalidInput(msg) => return PyValueError::new_err(msg.clone()),
        SimError::NonPhysical { particles, .. } => particles.clone(),
        _ => Vec::new(),
    };
    let err = SimulationError::new_err(e.to_string());
    Python::with_gil(|py| {
        let list = PyList::empty(py);
        for p in &particles {
            if report_dict(py, p).and_then(|d| list.append(d)).is_err() {
                break;
            }
        }
        // Attaching the list is best effort: the message already names the first particle.
        let _ = err.value(py).setattr("particles", list);
    });
    err
}

/// A particle the core names, as a dict: index, id, kind, position, quantity, value.
fn report_dict<'py>(py: Python<'py>, p: &ParticleReport) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("index", p.index)?;
    d.set_item("id", p.id)?;
    d.set_item("kind", p.kind)?;
    d.set_item("position", p.position.clone())?;
    d.set_item("quantity", p.quantity)?;
    d.set_item("value", p.value)?;
    Ok(d)
}

/// A collapse warning as a dict: step, time, dt, largest_recent_dt, limiter, message, and
/// particles (the one that set the step, then the density outlier, where known).
fn collapse_dict<'py>(py: Python<'py>, w: &TimeStepCollapse) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("step", w.step)?;
    d.set_item("time", w.time)?;
    d.set_item("dt", w.dt)?;
    d.set_item("largest_recent_dt", w.largest_recent)?;
    d.set_item("limiter", w.limiter)?;
    d.set_item("message", w.to_string())?;
    let particles = PyList::empty(py);
    for p in w.setter.iter().chain(&w.density_outlier) {
        particles.append(report_dict(py, p)?)?;
    }
    d.set_item("particles", particles)?;
    Ok(d)
}

#[pyclass(name = "Simulation", module = "throughflow._core")]
pub struct PySimulation {
    sim: AnySimulation,
    pool: rayon::ThreadPool,
}

fn search_box<const D: usize>(domain: &Bound<'_, PyDict>) -> PyResult<SearchBox<D>> {
    let get = |key: &str| -> PyResult<Bound<'_, PyAny>> {
        domain
            .get_item(key)?
            .ok_or_else(|| PyValueError::new_err(format!("domain['{key}'] is missing")))
    };
    let lo: Vec<f64> = get("lo")?.extract()?;
    let hi: Vec<f64> = get("hi")?.extract()?;
    let periodic: Vec<bool> = get("periodic")?.extract()?;
    if lo.len() != D || hi.len() != D || periodic.len() != D {
        return Err(PyValueError::new_err(format!(
            "domain lo, hi and periodic must each have {D} entries"
        )));
    }
    SearchBox::new(
        std::array::from_fn(|k| lo[k]),
        std::array::from_fn(|k| hi[k]),
        std::array::from_fn(|k| periodic[k]),
    )
    .map_err(|e| PyValueError::new_err(e.to_string()))
}

fn build<const D: usize>(
    settings: &Bound<'_, PyDict>,
    particles: &Bound<'_, PyDict>,
    domain: &Bound<'_, PyDict>,
    zones: Option<&Bound<'_, PyList>>,
    pool: &rayon::ThreadPool,
) -> PyResult<Simulation<D>> {
    let settings = physics_settings(settings)?;
    let particles = particles_from_dict::<D>(particles)?;
    let sbox = search_box::<D>(domain)?;
    let zones = zones_from_list::<D>(zones)?;
    pool.install(|| Simulation::with_zones(particles, settings, sbox, zones))
        .map_err(to_py_err)
}

fn restore<const D: usize>(
    settings: &Bound<'_, PyDict>,
    state: &Bound<'_, PyDict>,
    domain: &Bound<'_, PyDict>,
    zones: Option<&Bound<'_, PyList>>,
) -> PyResult<Simulation<D>> {
    let settings = physics_settings(settings)?;
    let state = state_from_dict::<D>(state)?;
    let sbox = search_box::<D>(domain)?;
    let zones = zones_from_list::<D>(zones)?;
    Simulation::from_state(settings, sbox, zones, state).map_err(to_py_err)
}

fn thread_pool(threads: Option<usize>) -> PyResult<rayon::ThreadPool> {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads.unwrap_or(0))
        .build()
        .map_err(|e| PyValueError::new_err(format!("cannot start threads: {e}")))
}

#[pymethods]
impl PySimulation {
    #[new]
    #[pyo3(signature = (dim, settings, particles, domain, threads=None, zones=None))]
    fn new(
        dim: usize,
        settings: &Bound<'_, PyDict>,
        particles: &Bound<'_, PyDict>,
        domain: &Bound<'_, PyDict>,
        threads: Option<usize>,
        zones: Option<&Bound<'_, PyList>>,
    ) -> PyResult<Self> {
        let pool = thread_pool(threads)?;
        let sim = for_dim!(dim, D => build::<D>(settings, particles, domain, zones, &pool)?);
        Ok(Self { sim, pool })
    }

    /// Rebuild a simulation from `state()`'s dict and the case's settings, domain and zones
    /// (see `_core.pyi`); no rates are re-evaluated, so it steps on bitwise as the original.
    #[staticmethod]
    #[pyo3(signature = (dim, settings, state, domain, threads=None, zones=None))]
    fn restore(
        dim: usize,
        settings: &Bound<'_, PyDict>,
        state: &Bound<'_, PyDict>,
        domain: &Bound<'_, PyDict>,
        threads: Option<usize>,
        zones: Option<&Bound<'_, PyList>>,
    ) -> PyResult<Self> {
        let pool = thread_pool(threads)?;
        let sim = for_dim!(dim, D => restore::<D>(settings, state, domain, zones)?);
        Ok(Self { sim, pool })
    }

    /// Everything the next step depends on, as a dict of numpy arrays and scalars.
    fn state<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        dispatch!(&self.sim, s => state_to_dict(py, &s.state()))
    }

    /// Stop the run with SimulationError when births take the count above `max` (None: no
    /// limit).
    #[pyo3(signature = (max=None))]
    fn set_max_particles(&mut self, max: Option<usize>) -> PyResult<()> {
        dispatch!(&mut self.sim, s => s.set_max_particles(max)).map_err(to_py_err)
    }

    /// Warn (`take_warnings`) when the stable step falls below 1 / `factor` of its largest
    /// over the last steps (None: no watch).
    #[pyo3(signature = (factor=None))]
    fn set_collapse_warning(&mut self, factor: Option<f64>) -> PyResult<()> {
        dispatch!(&mut self.sim, s => s.set_collapse_warning(factor)).map_err(to_py_err)
    }

    #[getter]
    fn dim(&self) -> usize {
        match self.sim {
            AnySimulation::D1(_) => 1,
            AnySimulation::D2(_) => 2,
            AnySimulation::D3(_) => 3,
        }
    }

    #[getter]
    fn time(&self) -> f64 {
        dispatch!(&self.sim, s => s.time())
    }

    #[getter]
    fn step_count(&self) -> u64 {
        dispatch!(&self.sim, s => s.step_count())
    }

    #[getter]
    fn dt(&self) -> f64 {
        dispatch!(&self.sim, s => s.next_time_step().dt)
    }

    #[getter]
    fn n_particles(&self) -> usize {
        dispatch!(&self.sim, s => s.particles().len())
    }

    #[getter]
    fn threads(&self) -> usize {
        self.pool.current_num_threads()
    }

    /// Add an (N, dim) float64 array to the fluid particles' velocities (see `_core.pyi`).
    fn add_fluid_velocity(&mut self, dv: numpy::PyReadonlyArray2<'_, f64>) -> PyResult<()> {
        let view = dv.as_array();
        check_columns("add_fluid_velocity", &view, self.dim())?;
        match &mut self.sim {
            AnySimulation::D1(s) => s.add_fluid_velocity(&rows::<1>(&view)),
            AnySimulation::D2(s) => s.add_fluid_velocity(&rows::<2>(&view)),
            AnySimulation::D3(s) => s.add_fluid_velocity(&rows::<3>(&view)),
        }
        .map_err(to_py_err)
    }

    /// Measure the wall force's pressure part from `gauge` (see `_core.pyi`).
    fn set_wall_force_gauge(&mut self, gauge: f64) -> PyResult<()> {
        dispatch!(&mut self.sim, s => s.set_wall_force_gauge(gauge)).map_err(to_py_err)
    }

    /// Mirror points of the wall particles (see `_core.pyi`): an (N, dim) float64 array.
    fn set_wall_mirror_offsets(
        &mut self,
        offsets: numpy::PyReadonlyArray2<'_, f64>,
    ) -> PyResult<()> {
        let view = offsets.as_array();
        check_columns("set_wall_mirror_offsets", &view, self.dim())?;
        match &mut self.sim {
            AnySimulation::D1(s) => s.set_wall_mirror_offsets(&rows::<1>(&view)),
            AnySimulation::D2(s) => s.set_wall_mirror_offsets(&rows::<2>(&view)),
            AnySimulation::D3(s) => s.set_wall_mirror_offsets(&rows::<3>(&view)),
        }
        .map_err(to_py_err)
    }

    #[pyo3(signature = (until, max_steps=None))]
    fn advance(&mut self, py: Python<'_>, until: f64, max_steps: Option<u64>) -> PyResult<u64> {
        if !until.is_finite() {
            return Err(PyValueError::new_err(
                "advance(until): until must be finite",
            ));
        }
        let pool = &self.pool;
        let sim = &mut self.sim;
        py.allow_threads(|| pool.install(|| dispatch!(sim, s => s.advance(until, max_steps))))
            .map_err(to_py_err)
    }

    /// The time-step collapse warnings since the last call (each a dict, see
    /// `collapse_dict`); `advance` returns after the step that raised one.
    fn take_warnings<'py>(&mut self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let warnings = dispatch!(&mut self.sim, s => s.take_warnings());
        let list = PyList::empty(py);
        for w in &warnings {
            list.append(collapse_dict(py, w)?)?;
        }
        Ok(list)
    }

    fn arrays<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        dispatch!(&self.sim, s => {
            let d = particles_to_dict(py, s.particles())?;
            // Zone index per particle, -1 outside zones.
            let zone: Vec<i32> = s
                .membership()
                .iter()
                .map(|z| z.map_or(-1, i32::from))
                .collect();
            d.set_item("zone", numpy::PyArray1::from_vec(py, zone))?;
            if let Some(duct) = &s.settings().duct {
                // Cross-section at each particle: rho / area and p / area are physical.
                let area: Vec<f64> = s.particles().x.iter().map(|x| duct.at(x[0]).0).collect();
                d.set_item("area", numpy::PyArray1::from_vec(py, area))?;
            }
            Ok(d)
        })
    }

    /// The force on each wall particle at the end of the last step (boundary/wall_force.rs):
    /// {"id": (n,), "pressure": (n, D), "repulsion": (n, D), "viscous": (n, D),
    /// "artificial": (n, D)}, wall
    /// particles in index order; empty arrays before the first step.
    fn wall_particle_forces<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        dispatch!(&self.sim, s => {
            let forces = s.wall_particle_forces();
            let d = PyDict::new(py);
            let ids: Vec<u64> = forces.iter().map(|(id, _)| *id).collect();
            d.set_item("id", numpy::PyArray1::from_vec(py, ids))?;
            let pressure: Vec<_> = forces.iter().map(|(_, f)| f.pressure).collect();
            let repulsion: Vec<_> = forces.iter().map(|(_, f)| f.repulsion).collect();
            let viscous: Vec<_> = forces.iter().map(|(_, f)| f.viscous).collect();
            let artificial: Vec<_> = forces.iter().map(|(_, f)| f.artificial).collect();
            d.set_item("pressure", vectors_to_numpy(py, &pressure)?)?;
            d.set_item("repulsion", vectors_to_numpy(py, &repulsion)?)?;
            d.set_item("viscous", vectors_to_numpy(py, &viscous)?)?;
            d.set_item("artificial", vectors_to_numpy(py, &artificial)?)?;
            Ok(d)
        })
    }

    /// Wall-clock seconds spent in each pass of the step since construction or restore:
    /// {pass name: seconds}, in step order (core simulation/pass_times.rs).
    fn pass_seconds<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        dispatch!(&self.sim, s => {
            for (name, seconds) in s.pass_times().table() {
                d.set_item(name, seconds)?;
            }
        });
        Ok(d)
    }

    fn diagnostics<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        dispatch!(&self.sim, s => {
            let sums = global_sums(s.particles());
            d.set_item("n_particles", sums.n_particles)?;
            d.set_item("mass", sums.mass)?;
            d.set_item("momentum", sums.momentum.to_vec())?;
            d.set_item("kinetic_energy", sums.kinetic_energy)?;
            d.set_item("internal_energy", sums.internal_energy)?;
            d.set_item("total_energy", sums.total_energy())?;
            d.set_item("domain_mass", sums.domain_mass)?;
            // How evenly the fluid is spread (simulation/distribution.rs); NaN and 0 if its
            // search failed.
            let spread = s.particle_distribution();
            d.set_item(
                "closest_fluid_pair_h",
                spread.map_or(f64::NAN, |x| x.closest_pair_in_h),
            )?;
            d.set_item("close_fluid_pairs", spread.map_or(0, |x| x.close_pairs))?;
            // The force on the wall particles at the end of the last step, by model, and its
            // time integral since the start (differences give interval-mean forces).
            d.set_item("wall_force", force_dict(py, &s.wall_force())?)?;
            d.set_item("wall_impulse", force_dict(py, &s.wall_impulse())?)?;
            let zones = PyList::empty(py);
            for (index, (zone, b)) in s.zones().iter().zip(s.budgets()).enumerate() {
                let z = PyDict::new(py);
                z.set_item("name", &zone.name)?;
                z.set_item("kind", format!("{:?}", zone.kind).to_lowercase())?;
                z.set_item("mass_through_face", b.mass_through_face)?;
                z.set_item("particles_through_face", b.particles_through_face)?;
                z.set_item("particles_born", b.particles_born)?;
                z.set_item("particles_removed", b.particles_removed)?;
                z.set_item("face_fallbacks", b.face_fallbacks)?;
                z.set_item("unsupported", b.unsupported)?;
                let count = s
                    .membership()
                    .iter()
                    .filter(|m| m.map(usize::from) == Some(index))
                    .count();
                z.set_item("particles_in_zone", count)?;
                // The zone particles' mean state: the mean velocity along the flow direction
                // is the through-flow a non-reflecting inlet lets drift.
                let mean = s.zone_mean(index);
                z.set_item("mean_normal_velocity", mean.map_or(f64::NAN, |m| m.velocity))?;
                z.set_item("mean_pressure", mean.map_or(f64::NAN, |m| m.pressure))?;
                zones.append(z)?;
            }
            d.set_item("zones", zones)?;
        });
        Ok(d)
    }
}

/// {"pressure", "repulsion", "viscous", "artificial"}, each a list of D components.
fn force_dict<'py, const D: usize>(
    py: Python<'py>,
    force: &throughflow_core::boundary::WallForce<D>,
) -> PyResult<Bound<'py, PyDict>> {
    let f = PyDict::new(py);
    f.set_item("pressure", force.pressure.to_vec())?;
    f.set_item("repulsion", force.repulsion.to_vec())?;
    f.set_item("viscous", force.viscous.to_vec())?;
    f.set_item("artificial", force.artificial.to_vec())?;
    Ok(f)
}

/// An (N, dim) array must have the simulation's dimension as its column count.
fn check_columns(
    method: &str,
    view: &numpy::ndarray::ArrayView2<'_, f64>,
    dim: usize,
) -> PyResult<()> {
    if view.ncols() == dim {
        Ok(())
    } else {
        Err(PyValueError::new_err(format!(
            "{method}: the array has {} columns; the simulation is {dim}-dimensional",
            view.ncols()
        )))
    }
}

/// The rows of an (N, D) array as points.
fn rows<const D: usize>(view: &numpy::ndarray::ArrayView2<'_, f64>) -> Vec<[f64; D]> {
    view.rows()
        .into_iter()
        .map(|r| std::array::from_fn(|k| r[k]))
        .collect()
}
