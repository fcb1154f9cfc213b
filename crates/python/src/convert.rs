//! numpy arrays <-> the core's particle store.

use numpy::{PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use throughflow_core::{ParticleInit, ParticleKind, Particles};

fn vector_array<const D: usize>(
    d: &Bound<'_, PyDict>,
    key: &str,
    n: Option<usize>,
) -> PyResult<Vec<[f64; D]>> {
    let item = d
        .get_item(key)?
        .ok_or_else(|| PyValueError::new_err(format!("particles['{key}'] is missing")))?;
    let arr: PyReadonlyArray2<f64> = item.extract().map_err(|_| {
        PyValueError::new_err(format!(
            "particles['{key}'] must be a float64 array of shape (N, {D})"
        ))
    })?;
    let view = arr.as_array();
    if view.ncols() != D || n.is_some_and(|n| view.nrows() != n) {
        return Err(PyValueError::new_err(format!(
            "particles['{key}'] has shape {:?}; expected (N, {D}) with the same N as 'x'",
            view.shape()
        )));
    }
    Ok(view
        .rows()
        .into_iter()
        .map(|row| std::array::from_fn(|k| row[k]))
        .collect())
}

fn scalar_array(d: &Bound<'_, PyDict>, key: &str, n: usize) -> PyResult<Vec<f64>> {
    let item = d
        .get_item(key)?
        .ok_or_else(|| PyValueError::new_err(format!("particles['{key}'] is missing")))?;
    let arr: PyReadonlyArray1<f64> = item.extract().map_err(|_| {
        PyValueError::new_err(format!("particles['{key}'] must be a 1-D float64 array"))
    })?;
    let v = arr.as_array().to_vec();
    if v.len() != n {
        return Err(PyValueError::new_err(format!(
            "particles['{key}'] has length {}; expected {n} (the length of 'x')",
            v.len()
        )));
    }
    Ok(v)
}

pub fn particles_from_dict<const D: usize>(d: &Bound<'_, PyDict>) -> PyResult<Particles<D>> {
    let x = vector_array::<D>(d, "x", None)?;
    let n = x.len();
    let v = vector_array::<D>(d, "v", Some(n))?;
    let rho = scalar_array(d, "rho", n)?;
    let e = scalar_array(d, "e", n)?;
    let m = scalar_array(d, "m", n)?;
    let h = scalar_array(d, "h", n)?;
    let kind_item = d
        .get_item("kind")?
        .ok_or_else(|| PyValueError::new_err("particles['kind'] is missing"))?;
    let kind: PyReadonlyArray1<u8> = kind_item.extract().map_err(|_| {
        PyValueError::new_err(
            "particles['kind'] must be a uint8 array of kind codes (see kind_codes())",
        )
    })?;
    let kind = kind.as_array().to_vec();
    if kind.len() != n {
        return Err(PyValueError::new_err(
            "particles['kind'] length differs from 'x'",
        ));
    }
    let mut particles = Particles::new();
    for i in 0..n {
        let kind = ParticleKind::from_code(kind[i]).ok_or_else(|| {
            PyValueError::new_err(format!(
                "particles['kind'][{i}] = {} is not a kind code (see kind_codes())",
                kind[i]
            ))
        })?;
        particles.push(ParticleInit {
            x: x[i],
            v: v[i],
            rho: rho[i],
            e: e[i],
            m: m[i],
            h: h[i],
            kind,
        });
    }
    Ok(particles)
}

pub fn vectors_to_numpy<'py, const D: usize>(
    py: Python<'py>,
    v: &[[f64; D]],
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let flat: Vec<f64> = v.iter().flat_map(|a| a.iter().copied()).collect();
    PyArray1::from_vec(py, flat).reshape([v.len(), D])
}

pub fn particles_to_dict<'py, const D: usize>(
    py: Python<'py>,
    p: &Particles<D>,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("x", vectors_to_numpy(py, &p.x)?)?;
    d.set_item("v", vectors_to_numpy(py, &p.v)?)?;
    d.set_item("rho", PyArray1::from_slice(py, &p.rho))?;
    d.set_item("e", PyArray1::from_slice(py, &p.e))?;
    d.set_item("p", PyArray1::from_slice(py, &p.p))?;
    d.set_item("c", PyArray1::from_slice(py, &p.c))?;
    d.set_item("m", PyArray1::from_slice(py, &p.m))?;
    d.set_item("h", PyArray1::from_slice(py, &p.h))?;
    let kind: Vec<u8> = p.kind.iter().map(|k| k.code()).collect();
    d.set_item("kind", PyArray1::from_vec(py, kind))?;
    d.set_item("id", PyArray1::from_slice(py, &p.id))?;
    Ok(d)
}
