//! The core's `SimulationState` <-> a flat dict of numpy arrays and scalars (what
//! `throughflow.io.checkpoint` writes to an .npz file): every value is kept bit for bit.

use numpy::{PyArray1, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use throughflow_core::boundary::{WallForce, ZoneBudget};
use throughflow_core::integrate::time_step::Limiter;
use throughflow_core::integrate::TimeStepLimit;
use throughflow_core::simulation::SimulationState;
use throughflow_core::{ParticleKind, Particles};

use crate::convert::vectors_to_numpy;

fn missing(key: &str) -> PyErr {
    PyValueError::new_err(format!(
        "checkpoint: '{key}' is missing (not a throughflow checkpoint?)"
    ))
}

fn item<'py>(d: &Bound<'py, PyDict>, key: &str) -> PyResult<Bound<'py, PyAny>> {
    d.get_item(key)?.ok_or_else(|| missing(key))
}

fn vec1<T: numpy::Element + Copy>(
    d: &Bound<'_, PyDict>,
    key: &str,
    n: Option<usize>,
) -> PyResult<Vec<T>> {
    let array: PyReadonlyArray1<T> = item(d, key)?.extract().map_err(|_| {
        PyValueError::new_err(format!(
            "checkpoint: '{key}' is not a 1-D array of the expected type"
        ))
    })?;
    let v = array.as_array().to_vec();
    if n.is_some_and(|n| v.len() != n) {
        return Err(PyValueError::new_err(format!(
            "checkpoint: '{key}' has {} entries, expected {}",
            v.len(),
            n.unwrap_or(0)
        )));
    }
    Ok(v)
}

fn rows<const D: usize>(
    d: &Bound<'_, PyDict>,
    key: &str,
    n: Option<usize>,
) -> PyResult<Vec<[f64; D]>> {
    let array: PyReadonlyArray2<f64> = item(d, key)?.extract().map_err(|_| {
        PyValueError::new_err(format!("checkpoint: '{key}' is not a 2-D float64 array"))
    })?;
    let view = array.as_array();
    if view.ncols() != D || n.is_some_and(|n| view.nrows() != n) {
        return Err(PyValueError::new_err(format!(
            "checkpoint: '{key}' has shape {:?}, expected ({}, {D})",
            view.shape(),
            n.map_or("N".to_string(), |n| n.to_string())
        )));
    }
    Ok(view
        .rows()
        .into_iter()
        .map(|r| std::array::from_fn(|k| r[k]))
        .collect())
}

fn force_rows<const D: usize>(f: &WallForce<D>) -> [[f64; D]; 4] {
    [f.pressure, f.viscous, f.artificial, f.repulsion]
}

/// Four rows; a checkpoint written before the repulsion had its own part has three, and
/// its repulsion is inside the pressure row.
fn force_from_rows<const D: usize>(d: &Bound<'_, PyDict>, key: &str) -> PyResult<WallForce<D>> {
    let r = rows::<D>(d, key, None)?;
    if r.len() != 4 && r.len() != 3 {
        return Err(PyValueError::new_err(format!(
            "checkpoint: '{key}' has {} rows, expected 4 (3 before the repulsion part)",
            r.len()
        )));
    }
    Ok(WallForce {
        pressure: r[0],
        viscous: r[1],
        artificial: r[2],
        repulsion: r.get(3).copied().unwrap_or([0.0; D]),
    })
}

pub fn state_to_dict<'py, const D: usize>(
    py: Python<'py>,
    s: &SimulationState<D>,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let p = &s.particles;
    d.set_item("x", vectors_to_numpy(py, &p.x)?)?;
    d.set_item("v", vectors_to_numpy(py, &p.v)?)?;
    d.set_item("dv", vectors_to_numpy(py, &p.dv)?)?;
    for (name, values) in [
        ("rho", &p.rho),
        ("e", &p.e),
        ("p", &p.p),
        ("c", &p.c),
        ("m", &p.m),
        ("h", &p.h),
        ("drho", &p.drho),
        ("de", &p.de),
        ("alpha", &p.alpha),
        ("dalpha", &p.dalpha),
        ("lattice_volume", &p.lattice_volume),
    ] {
        d.set_item(name, PyArray1::from_slice(py, values))?;
    }
    let kind: Vec<u8> = p.kind.iter().map(|k| k.code()).collect();
    d.set_item("kind", PyArray1::from_vec(py, kind))?;
    d.set_item("id", PyArray1::from_slice(py, &p.id))?;
    d.set_item("next_id", p.next_id())?;
    let membership: Vec<i32> = s
        .membership
        .iter()
        .map(|z| z.map_or(-1, i32::from))
        .collect();
    d.set_item("membership", PyArray1::from_vec(py, membership))?;
    d.set_item("zone_velocity", vectors_to_numpy(py, &s.zone_velocity)?)?;
    let lengths: Vec<u64> = s.zone_conditions.iter().map(|c| c.len() as u64).collect();
    let flat: Vec<f64> = s.zone_conditions.iter().flatten().copied().collect();
    d.set_item("zone_condition_lengths", PyArray1::from_vec(py, lengths))?;
    d.set_item("zone_conditions", PyArray1::from_vec(py, flat))?;
    let b = &s.budgets;
    let floats: Vec<f64> = b.iter().map(|b| b.mass_through_face).collect();
    d.set_item("budget_mass_through_face", PyArray1::from_vec(py, floats))?;
    let net: Vec<i64> = b.iter().map(|b| b.particles_through_face).collect();
    d.set_item("budget_particles_through_face", PyArray1::from_vec(py, net))?;
    for (name, get) in [
        (
            "budget_particles_born",
            (|b: &ZoneBudget| b.particles_born) as fn(&ZoneBudget) -> u64,
        ),
        ("budget_particles_removed", |b| b.particles_removed),
        ("budget_face_fallbacks", |b| b.face_fallbacks),
        ("budget_unsupported", |b| b.unsupported),
    ] {
        d.set_item(name, PyArray1::from_vec(py, b.iter().map(get).collect()))?;
    }
    let (ids, scales): (Vec<u64>, Vec<f64>) = s.wall_density_scale.iter().copied().unzip();
    d.set_item("wall_scale_id", PyArray1::from_vec(py, ids))?;
    d.set_item("wall_scale", PyArray1::from_vec(py, scales))?;
    let (ids, densities): (Vec<u64>, Vec<f64>) = s.wall_density0.iter().copied().unzip();
    d.set_item("wall_density0_id", PyArray1::from_vec(py, ids))?;
    d.set_item("wall_density0", PyArray1::from_vec(py, densities))?;
    let (ids, offsets): (Vec<u64>, Vec<[f64; D]>) = s.wall_mirror_offset.iter().copied().unzip();
    d.set_item("wall_mirror_id", PyArray1::from_vec(py, ids))?;
    d.set_item("wall_mirror_offset", vectors_to_numpy(py, &offsets)?)?;
    d.set_item("wall_force_gauge", s.wall_force_gauge)?;
    d.set_item(
        "wall_force",
        vectors_to_numpy(py, &force_rows(&s.wall_force))?,
    )?;
    d.set_item(
        "wall_impulse",
        vectors_to_numpy(py, &force_rows(&s.wall_impulse))?,
    )?;
    d.set_item("time", s.time)?;
    d.set_item("step_count", s.step_count)?;
    d.set_item("next_dt", s.next_step.dt)?;
    d.set_item("next_limiter", s.next_step.limiter.name())?;
    d.set_item("max_particles", s.max_particles.map_or(-1, |m| m as i64))?;
    Ok(d)
}

pub fn state_from_dict<const D: usize>(d: &Bound<'_, PyDict>) -> PyResult<SimulationState<D>> {
    let x = rows::<D>(d, "x", None)?;
    let n = x.len();
    let kind: Vec<u8> = vec1(d, "kind", Some(n))?;
    let kind = kind
        .into_iter()
        .map(|code| {
            ParticleKind::from_code(code).ok_or_else(|| {
                PyValueError::new_err(format!("checkpoint: kind code {code} is unknown"))
            })
        })
        .collect::<PyResult<Vec<_>>>()?;
    // Field by field: the store's id counter is private and set through its check below.
    let mut particles = Particles::<D>::default();
    particles.x = x;
    particles.v = rows(d, "v", Some(n))?;
    particles.rho = vec1(d, "rho", Some(n))?;
    particles.e = vec1(d, "e", Some(n))?;
    particles.p = vec1(d, "p", Some(n))?;
    particles.c = vec1(d, "c", Some(n))?;
    particles.m = vec1(d, "m", Some(n))?;
    particles.h = vec1(d, "h", Some(n))?;
    particles.kind = kind;
    particles.id = vec1(d, "id", Some(n))?;
    particles.drho = vec1(d, "drho", Some(n))?;
    particles.dv = rows(d, "dv", Some(n))?;
    particles.de = vec1(d, "de", Some(n))?;
    particles.alpha = vec1(d, "alpha", Some(n))?;
    particles.dalpha = vec1(d, "dalpha", Some(n))?;
    particles.lattice_volume = vec1(d, "lattice_volume", Some(n))?;
    let next_id: u64 = item(d, "next_id")?.extract()?;
    particles
        .set_next_id(next_id)
        .map_err(|msg| PyValueError::new_err(format!("checkpoint: {msg}")))?;
    let membership: Vec<i32> = vec1(d, "membership", Some(n))?;
    let membership = membership
        .into_iter()
        .map(|z| {
            if z < 0 {
                Ok(None)
            } else {
                u16::try_from(z).map(Some)
            }
        })
        .collect::<Result<Vec<_>, _>>()
        .map_err(|_| PyValueError::new_err("checkpoint: a zone index is out of range"))?;
    let zone_velocity = rows::<D>(d, "zone_velocity", None)?;
    let nz = zone_velocity.len();
    let lengths: Vec<u64> = vec1(d, "zone_condition_lengths", Some(nz))?;
    let flat: Vec<f64> = vec1(d, "zone_conditions", None)?;
    if lengths.iter().sum::<u64>() != flat.len() as u64 {
        return Err(PyValueError::new_err(
            "checkpoint: zone_conditions does not match zone_condition_lengths",
        ));
    }
    let mut rest = flat.as_slice();
    let zone_conditions = lengths
        .iter()
        .map(|&len| {
            let (head, tail) = rest.split_at(len as usize);
            rest = tail;
            head.to_vec()
        })
        .collect();
    let mass: Vec<f64> = vec1(d, "budget_mass_through_face", Some(nz))?;
    let net: Vec<i64> = vec1(d, "budget_particles_through_face", Some(nz))?;
    let born: Vec<u64> = vec1(d, "budget_particles_born", Some(nz))?;
    let removed: Vec<u64> = vec1(d, "budget_particles_removed", Some(nz))?;
    let fallbacks: Vec<u64> = vec1(d, "budget_face_fallbacks", Some(nz))?;
    let unsupported: Vec<u64> = vec1(d, "budget_unsupported", Some(nz))?;
    let budgets = (0..nz)
        .map(|z| ZoneBudget {
            mass_through_face: mass[z],
            particles_through_face: net[z],
            particles_born: born[z],
            particles_removed: removed[z],
            face_fallbacks: fallbacks[z],
            unsupported: unsupported[z],
        })
        .collect();
    let scale_ids: Vec<u64> = vec1(d, "wall_scale_id", None)?;
    let scales: Vec<f64> = vec1(d, "wall_scale", Some(scale_ids.len()))?;
    // Checkpoints written before the wall's initial density was kept (2026-12-21) have
    // none: a restart under `wall_density = "kernel_sum"` never reads it.
    let (density0_ids, densities0): (Vec<u64>, Vec<f64>) = match d.get_item("wall_density0_id")? {
        Some(_) => {
            let ids: Vec<u64> = vec1(d, "wall_density0_id", None)?;
            let values = vec1(d, "wall_density0", Some(ids.len()))?;
            (ids, values)
        }
        None => (Vec::new(), Vec::new()),
    };
    let mirror_ids: Vec<u64> = vec1(d, "wall_mirror_id", None)?;
    let offsets = rows::<D>(d, "wall_mirror_offset", Some(mirror_ids.len()))?;
    let limiter_name: String = item(d, "next_limiter")?.extract()?;
    let limiter = Limiter::ALL
        .into_iter()
        .find(|l| l.name() == limiter_name)
        .ok_or_else(|| {
            PyValueError::new_err(format!(
                "checkpoint: time-step limiter '{limiter_name}' is unknown"
            ))
        })?;
    let max_particles: i64 = item(d, "max_particles")?.extract()?;
    Ok(SimulationState {
        particles,
        membership,
        zone_velocity,
        zone_conditions,
        budgets,
        wall_density_scale: scale_ids.into_iter().zip(scales).collect(),
        wall_density0: density0_ids.into_iter().zip(densities0).collect(),
        wall_mirror_offset: mirror_ids.into_iter().zip(offsets).collect(),
        wall_force_gauge: item(d, "wall_force_gauge")?.extract()?,
        wall_force: force_from_rows(d, "wall_force")?,
        wall_impulse: force_from_rows(d, "wall_impulse")?,
        time: item(d, "time")?.extract()?,
        step_count: item(d, "step_count")?.extract()?,
        next_step: TimeStepLimit {
            dt: item(d, "next_dt")?.extract()?,
            limiter,
            particle: None, // not checkpointed: only the collapse warning names it
        },
        max_particles: usize::try_from(max_particles).ok(),
    })
}
