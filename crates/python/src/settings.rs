//! The settings dict (shaped as `PhysicsSettings` in `_core.pyi`) to the core's typed settings.

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use throughflow_core::eos::IdealGas;
use throughflow_core::physics::duct::DuctArea;
use throughflow_core::settings::{
    ArtificialViscosity, DensityDiffusion, DiffusionForm, HeatConduction, Kernel, KernelCorrection,
    ParticleShifting, PhysicalViscosity, PhysicsSettings, Repulsion, ShiftSpeed, SmoothingLength,
    StepScheme, TimeStepControl, ViscositySwitch, ViscousForm, WallContact, WallDensity,
    WallNormalVelocity,
};

/// The named option of a string key `dotted` (its last part in `d`): the first of
/// `options` when the key is absent, an error naming the choices when it is none of them.
fn choice<T: Copy>(d: &Bound<'_, PyDict>, dotted: &str, options: &[(&str, T)]) -> PyResult<T> {
    let key = dotted.rsplit('.').next().unwrap_or(dotted);
    let Some(value) = d.get_item(key)? else {
        return Ok(options[0].1);
    };
    let name = value.extract::<String>()?;
    options
        .iter()
        .find(|(option, _)| *option == name)
        .map(|(_, v)| *v)
        .ok_or_else(|| {
            let names: Vec<String> = options.iter().map(|(o, _)| format!("'{o}'")).collect();
            PyValueError::new_err(format!(
                "{dotted} '{name}' is not one of {}",
                names.join(", ")
            ))
        })
}

fn required<'py, T: FromPyObject<'py>>(d: &Bound<'py, PyDict>, key: &str) -> PyResult<T> {
    match d.get_item(key)? {
        Some(v) => v.extract().map_err(|e| {
            PyValueError::new_err(format!("settings key '{key}' has the wrong type: {e}"))
        }),
        None => Err(PyValueError::new_err(format!(
            "settings key '{key}' is missing"
        ))),
    }
}

fn optional_table<'py>(d: &Bound<'py, PyDict>, key: &str) -> PyResult<Option<Bound<'py, PyDict>>> {
    match d.get_item(key)? {
        None => Ok(None),
        Some(v) if v.is_none() => Ok(None),
        Some(v) => Ok(Some(v.downcast_into::<PyDict>().map_err(|_| {
            PyValueError::new_err(format!("settings key '{key}' must be a dict or None"))
        })?)),
    }
}

pub fn physics_settings(d: &Bound<'_, PyDict>) -> PyResult<PhysicsSettings> {
    let correction: String = required(d, "kernel_correction")?;
    let kernel_correction = match correction.as_str() {
        "none" => KernelCorrection::None,
        "bonet_lok" => KernelCorrection::BonetLok,
        other => {
            return Err(PyValueError::new_err(format!(
                "kernel_correction '{other}' is not one of 'none', 'bonet_lok'"
            )))
        }
    };
    // Absent or None: fixed h; a float: adaptive h = value * (m / rho)^(1/D).
    let smoothing_length = match d.get_item("adaptive_smoothing")? {
        Some(v) if !v.is_none() => SmoothingLength::Adaptive {
            h_over_spacing: v.extract().map_err(|_| {
                PyValueError::new_err("settings key 'adaptive_smoothing' must be a float or None")
            })?,
        },
        _ => SmoothingLength::Fixed,
    };
    let artificial_viscosity = optional_table(d, "artificial_viscosity")?
        .map(|t| -> PyResult<_> {
            let switch = optional_table(&t, "switch")?
                .map(|sw| -> PyResult<_> {
                    Ok(ViscositySwitch {
                        alpha_min: required(&sw, "alpha_min")?,
                        decay: required(&sw, "decay")?,
                    })
                })
                .transpose()?;
            Ok(ArtificialViscosity {
                alpha: required(&t, "alpha")?,
                beta: required(&t, "beta")?,
                switch,
            })
        })
        .transpose()?;
    let physical_viscosity = optional_table(d, "physical_viscosity")?
        .map(|t| -> PyResult<_> {
            Ok(PhysicalViscosity {
                mu: required(&t, "mu")?,
                form: choice(
                    &t,
                    "physical_viscosity.form",
                    &[
                        ("paper", ViscousForm::ProjectedOnSeparation),
                        ("morris", ViscousForm::AlongVelocityDifference),
                    ],
                )?,
            })
        })
        .transpose()?;
    let repulsion = optional_table(d, "repulsion")?
        .map(|t| -> PyResult<_> {
            Ok(Repulsion {
                zeta: required(&t, "zeta")?,
                exponent: required(&t, "exponent")?,
            })
        })
        .transpose()?;
    let density_diffusion = optional_table(d, "density_diffusion")?
        .map(|t| -> PyResult<_> {
            Ok(DensityDiffusion {
                delta: required(&t, "delta")?,
                form: choice(
                    &t,
                    "density_diffusion.form",
                    &[
                        ("density", DiffusionForm::Density),
                        ("pressure_isentropic", DiffusionForm::PressureIsentropic),
                    ],
                )?,
            })
        })
        .transpose()?;
    let heat_conduction = optional_table(d, "heat_conduction")?
        .map(|t| -> PyResult<_> {
            Ok(HeatConduction {
                conductivity: required(&t, "conductivity")?,
            })
        })
        .transpose()?;
    let wall_contact = optional_table(d, "wall_contact")?
        .map(|t| -> PyResult<_> {
            Ok(WallContact {
                strength: required(&t, "strength")?,
                range: required(&t, "range")?,
            })
        })
        .transpose()?;
    // Absent: the paper's cubic spline.
    let kernel = choice(
        d,
        "kernel",
        &[
            ("cubic_spline", Kernel::CubicSpline),
            ("wendland_c2", Kernel::WendlandC2),
        ],
    )?;
    // Absent: the kernel sum relative to the initial layout's (boundary/wall.rs).
    let wall_density = choice(
        d,
        "wall_density",
        &[
            ("kernel_sum", WallDensity::KernelSum),
            ("fluid_referenced", WallDensity::FluidReferenced),
            ("fluid_shepard", WallDensity::FluidShepard),
            ("fluid_linear", WallDensity::FluidLinear),
        ],
    )?;
    // Absent: the whole mirrored velocity reversed (boundary/wall.rs).
    let wall_normal_velocity = choice(
        d,
        "wall_normal_velocity",
        &[
            ("reversed", WallNormalVelocity::Reversed),
            ("kept", WallNormalVelocity::Kept),
        ],
    )?;
    // Absent: the Shepard wall without the kernel sum's answer to the fluid's approach.
    let wall_proximity: f64 = match d.get_item("wall_proximity")? {
        Some(v) if !v.is_none() => v.extract().map_err(|_| {
            PyValueError::new_err("settings key 'wall_proximity' must be a float or None")
        })?,
        _ => 0.0,
    };
    let particle_shifting = optional_table(d, "particle_shifting")?
        .map(|t| -> PyResult<_> {
            Ok(ParticleShifting {
                coefficient: required(&t, "coefficient")?,
                max_fraction: required(&t, "max_fraction")?,
                near_walls: required(&t, "near_walls")?,
                taylor_correction: required(&t, "taylor_correction")?,
                speed: choice(
                    &t,
                    "particle_shifting.speed",
                    &[("largest", ShiftSpeed::Largest), ("own", ShiftSpeed::Own)],
                )?,
            })
        })
        .transpose()?;
    let ts = optional_table(d, "time_step")?
        .ok_or_else(|| PyValueError::new_err("settings key 'time_step' is missing"))?;
    // Absent: two evaluations per step (the robust default).
    let scheme = choice(
        &ts,
        "time_step.scheme",
        &[
            ("two_evaluations", StepScheme::TwoEvaluations),
            ("one_evaluation", StepScheme::OneEvaluation),
        ],
    )?;
    let time_step = TimeStepControl {
        scheme,
        cfl: required(&ts, "cfl")?,
        viscous: required(&ts, "viscous")?,
        force: required(&ts, "force")?,
        dt_max: required(&ts, "dt_max")?,
        dt_min: required(&ts, "dt_min")?,
    };
    let duct = optional_table(d, "duct_area")?
        .map(|t| -> PyResult<_> {
            Ok(DuctArea {
                x: required(&t, "x")?,
                area: required(&t, "area")?,
                slope: required(&t, "slope")?,
            })
        })
        .transpose()?;
    let settings = PhysicsSettings {
        gas: IdealGas {
            gamma: required(d, "gamma")?,
            gas_constant: required(d, "gas_constant")?,
        },
        kernel,
        kernel_correction,
        smoothing_length,
        artificial_viscosity,
        physical_viscosity,
        repulsion,
        density_diffusion,
        heat_conduction,
        wall_contact,
        wall_density,
        wall_proximity,
        wall_normal_velocity,
        particle_shifting,
        time_step,
        duct,
    };
    settings
        .validate()
        .map_err(|e| PyValueError::new_err(e.to_string()))?;
    Ok(settings)
}
