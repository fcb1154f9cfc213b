//! PyO3 glue: exposes throughflow-core as the Python module `throughflow._core`.
//! Glue only: conversions between numpy/dicts and the core's typed structures.

use pyo3::prelude::*;

mod checkpoint;
mod convert;
mod settings;
mod simulation;
mod zones;

pyo3::create_exception!(_core, SimulationError, pyo3::exceptions::PyRuntimeError);

#[pyfunction]
fn version() -> &'static str {
    env!("CARGO_PKG_VERSION")
}

/// Map from particle-kind name to the uint8 code of the `kind` array.
#[pyfunction]
fn kind_codes() -> std::collections::BTreeMap<&'static str, u8> {
    throughflow_core::ParticleKind::ALL
        .into_iter()
        .map(|k| (k.name(), k.code()))
        .collect()
}

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(version, m)?)?;
    m.add_function(wrap_pyfunction!(kind_codes, m)?)?;
    m.add_class::<simulation::PySimulation>()?;
    m.add("SimulationError", m.py().get_type::<SimulationError>())?;
    // The distance under which diagnostics.csv counts a fluid pair as clumped, in mean h.
    m.add(
        "CLOSE_PAIR_IN_H",
        throughflow_core::simulation::CLOSE_PAIR_IN_H,
    )?;
    Ok(())
}
