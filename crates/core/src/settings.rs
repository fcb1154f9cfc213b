//! Typed physics settings. Python validates the case file and builds these; Rust checks the
//! ranges once more so that the core is safe to call from anywhere.

use crate::eos::IdealGas;
use crate::error::SimError;
pub use crate::kernel::Kernel;
use crate::physics::duct::DuctArea;

/// Consistency correction of the SPH operators.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum KernelCorrection {
    /// Plain SPH gradient (paper eq. 1): pairwise conservative, not zero-order consistent.
    None,
    /// Bonet & Lok (1999) mixed correction: Shepard-corrected kernel with a corrected gradient,
    /// first-order consistent (exact gradients of linear fields) at the price of pairwise
    /// symmetry.
    BonetLok,
}

/// Monaghan & Gingold artificial viscosity, paper eqs. 5-6.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ArtificialViscosity {
    /// The coefficient (the largest, with the switch).
    pub alpha: f64,
    pub beta: f64,
    /// Morris & Monaghan (1997) switch: each particle's alpha decays to `alpha_min` away from
    /// compression; beta scales with it. None: alpha and beta everywhere (the paper).
    pub switch: Option<ViscositySwitch>,
}

/// D alpha/Dt = -(alpha - alpha_min) / tau + max(-div u, 0) (alpha_max - alpha),
/// tau = h / (decay c).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ViscositySwitch {
    pub alpha_min: f64,
    /// The decay constant (Morris & Monaghan: 0.1 to 0.2).
    pub decay: f64,
}

/// Physical viscosity, in the paper's form (eq. 7) or Morris's (physics/physical_viscosity.rs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PhysicalViscosity {
    /// Dynamic viscosity mu.
    pub mu: f64,
    pub form: ViscousForm,
}

/// Which SPH operator stands for mu lap u.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum ViscousForm {
    /// Paper eq. 7 (Violeau & Issa; Monaghan): a force along x_ab from u_ab . x_ab / r^2. On
    /// a square lattice at h = 2 dx its shear viscosity is 0.964 mu along the lattice axes
    /// and 1.010 mu along the diagonals (a fourth moment of the kernel sum).
    #[default]
    ProjectedOnSeparation,
    /// Beyond the paper: Morris et al. (1997), a force along u_ab from x_ab . grad W / r^2.
    /// Its shear viscosity is a second moment of the kernel sum: 0.987 mu in every direction
    /// on the same lattice (0.999 but for the eta^2 softening).
    AlongVelocityDifference,
}

/// Monaghan's short-range repulsive term, paper eqs. 8-9.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Repulsion {
    pub zeta: f64,
    /// f_ab = (W(r_ab) / W(dr_ab))^exponent; the paper's eq. 8 has exponent 1.
    pub exponent: f64,
}

/// Particle shifting down the concentration gradient, physics/particle_shifting.rs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ParticleShifting {
    /// A in delta x = -A h U dt grad C (Skillen et al. 2013: 1-6; 2 is the usual choice).
    pub coefficient: f64,
    /// The largest shift per step as a fraction of the particle's spacing.
    pub max_fraction: f64,
    /// Whether fluid particles with a wall neighbour are shifted too.
    pub near_walls: bool,
    /// Whether a shifted particle's velocity, density and energy follow it by a
    /// first-order Taylor step.
    pub taylor_correction: bool,
    /// Which speed U scales the shift.
    pub speed: ShiftSpeed,
}

/// The speed U in the shift -A h U dt grad C.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ShiftSpeed {
    /// The largest fluid speed of the step: every particle is shifted alike.
    Largest,
    /// The particle's own speed |u_a| (Skillen et al. 2013): slow particles (a wall's
    /// boundary layer, a recirculation) are shifted less.
    Own,
}

/// Fluid-wall contact force (Monaghan 1994), physics/wall_contact.rs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WallContact {
    /// D, a velocity squared.
    pub strength: f64,
    /// r0 / the wall particle's spacing.
    pub range: f64,
}

/// How a wall particle's density follows the fluid beside it (boundary/wall.rs).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum WallDensity {
    /// rho_w = rho_w0 S_w / S_w0: the kernel sum relative to the initial layout's. The
    /// wall's own particles are a fixed part of S_w, so a uniform compression of the fluid
    /// raises rho_w by only the fluid's share of the sum.
    #[default]
    KernelSum,
    /// The same sum with the wall's own particles counted at the Shepard density of the
    /// fluid around the wall particle: rho_w = (rho_f A_w + rho_w0 B_w) / S_w0, with A_w the
    /// wall part and B_w the fluid part of S_w. A uniformly compressed fluid then has the
    /// wall at its own density, and a fluid particle pressed closer raises it as before.
    FluidReferenced,
    /// The Shepard density of the fluid around the wall particle alone, rho_w = rho_f:
    /// the fluid's density continued into the wall (with the Shepard energy, Adami, Hu &
    /// Adams 2012's pressure for a wall at rest), free of the kernel sum's particle-scale
    /// noise. It exerts no restoring pressure on an approaching particle, so it leans on
    /// the wall contact force and the repulsive term to keep the fluid out.
    FluidShepard,
    /// The fluid's density continued linearly into the wall: the first-order RKPM fit over
    /// the fluid around the wall particle, evaluated at the wall particle, so that a
    /// density (pressure) gradient in the fluid next to the wall carries on into it.
    /// Where that fit is impossible or would amplify the fluid's noise (a wall particle
    /// deep in the body sees a sliver of fluid), the Shepard density. Like `FluidShepard`
    /// it leans on the wall contact force to keep the fluid out.
    FluidLinear,
}

/// What the wall particles' viscous velocity does with the normal part of the fluid
/// velocity at their mirror points (boundary/wall.rs).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum WallNormalVelocity {
    /// v_w = -v_f(x_m): the whole velocity reversed, an odd continuation through the
    /// surface (exact for a velocity that is linear in the distance from the wall).
    #[default]
    Reversed,
    /// The tangential part reversed, the normal part kept: v_w = 2 (v_f . n) n - v_f. At a
    /// no-slip wall the normal velocity starts quadratically (continuity: d(v.n)/dn = 0
    /// there), so its continuation is even; the odd one halves its second derivative
    /// across the wall's kernel support. Needs the mirror points (their offset gives n).
    Kept,
}

/// Density diffusion (Molteni & Colagrossi 2009), physics/density_diffusion.rs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DensityDiffusion {
    /// The coefficient (0.1 is the usual choice).
    pub delta: f64,
    /// What is diffused, and whether the internal energy moves with it.
    pub form: DiffusionForm,
}

/// The forms of the density diffusion (physics/density_diffusion.rs says why there are
/// two).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DiffusionForm {
    /// Molteni & Colagrossi's: the density differences of the pairs; the internal energy
    /// is left as it is.
    Density,
    /// The pressure differences over the pair's mean c^2 (what the term is there to damp),
    /// and each particle's diffused density comes with the isentropic change of its
    /// internal energy, D e = (p / rho^2) D rho: a particle-scale scatter of entropy at
    /// uniform pressure is left alone, and the diffusion makes none.
    PressureIsentropic,
}

impl DiffusionForm {
    /// Whether the diffusion's density change carries the isentropic energy change.
    pub fn is_isentropic(self) -> bool {
        matches!(self, DiffusionForm::PressureIsentropic)
    }
}

/// Heat conduction (Fourier's law; beyond the paper), physics/heat_conduction.rs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HeatConduction {
    /// K = k / c_v, the thermal conductivity over the specific heat at constant volume
    /// (a dynamic viscosity's units): D e/Dt = (1/rho) div(K grad e). For an ideal gas of
    /// Prandtl number Pr, K = gamma mu / Pr.
    pub conductivity: f64,
}

/// Largest stable viscous time-step coefficient (see `integrate::time_step`).
pub const MAX_VISCOUS_COEFFICIENT: f64 = 1.0 / 16.0;

/// How the smoothing length evolves.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SmoothingLength {
    /// Each particle keeps its initial h (the paper's choice).
    Fixed,
    /// h = h_over_spacing * (m / rho)^(1/D), refreshed every step from the density, so the
    /// number of neighbours stays about constant through strong expansions (shock tubes).
    Adaptive { h_over_spacing: f64 },
}

/// How many rate evaluations a step makes (see `integrate::leapfrog`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StepScheme {
    /// One evaluation: the next step starts from the rates of the predicted state. Cheapest;
    /// stable for viscous rates only while dt |lambda| <= 1 and it amplifies undamped sound
    /// waves slightly (<= 1.0014 per step at CFL 0.25).
    OneEvaluation,
    /// A second evaluation at the corrected state (same positions, so the neighbour lists are
    /// reused) gives the next step consistent starting rates: velocity Verlet proper.
    TwoEvaluations,
}

/// Adaptive time step: dt = min(cfl h/(c+|u|), viscous h^2/nu, force sqrt(h/|a|), dt_max).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TimeStepControl {
    pub scheme: StepScheme,
    pub cfl: f64,
    /// At most 1/16: the one-evaluation kick-drift-kick is stable for a velocity-dependent
    /// rate only while dt |lambda| <= 1 (not 2), and the viscous operator of eq. 7 has
    /// |lambda| up to ~14 nu/h^2 (h = 2 dx) to ~16 nu/h^2 (h = 1.3 dx) on a 2D lattice.
    pub viscous: f64,
    pub force: f64,
    pub dt_max: f64,
    /// A step below this is treated as a blow-up.
    pub dt_min: f64,
}

impl Default for TimeStepControl {
    fn default() -> Self {
        Self {
            scheme: StepScheme::TwoEvaluations,
            cfl: 0.25,
            viscous: 0.05,
            force: 0.25,
            dt_max: f64::INFINITY,
            dt_min: 1e-12,
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct PhysicsSettings {
    pub gas: IdealGas,
    /// The smoothing kernel of every SPH sum (the paper's cubic spline by default).
    pub kernel: Kernel,
    pub kernel_correction: KernelCorrection,
    pub smoothing_length: SmoothingLength,
    pub artificial_viscosity: Option<ArtificialViscosity>,
    pub physical_viscosity: Option<PhysicalViscosity>,
    pub repulsion: Option<Repulsion>,
    /// Beyond the paper: diffusion of particle-scale density noise.
    pub density_diffusion: Option<DensityDiffusion>,
    /// Beyond the paper: heat conduction between fluid particles (adiabatic walls).
    pub heat_conduction: Option<HeatConduction>,
    /// Beyond the paper: a contact force that keeps fluid out of walls.
    pub wall_contact: Option<WallContact>,
    /// How wall particles take their density from the fluid (boundary/wall.rs).
    pub wall_density: WallDensity,
    /// Under `WallDensity::FluidShepard` or `FluidLinear`: the share kappa in [0, 1] of the
    /// fluid-referenced sum's answer to the fluid's approach and retreat that the wall adds
    /// to the fluid's density (with the Shepard density, 0 gives it alone and 1
    /// `FluidReferenced`). Must be 0 otherwise.
    pub wall_proximity: f64,
    /// The normal part of the viscous wall velocity (boundary/wall.rs).
    pub wall_normal_velocity: WallNormalVelocity,
    /// Beyond the paper: fluid particles shifted down the concentration gradient each step.
    pub particle_shifting: Option<ParticleShifting>,
    pub time_step: TimeStepControl,
    /// Quasi-1D duct of varying cross-section (1D only); None for plain 1D/2D/3D flow.
    pub duct: Option<DuctArea>,
}

fn require(ok: bool, key: &str, message: &str) -> Result<(), SimError> {
    if ok {
        Ok(())
    } else {
        Err(SimError::InvalidInput(format!("{key}: {message}")))
    }
}

impl PhysicsSettings {
    /// Check every range; the message names the setting and the allowed range.
    pub fn validate(&self) -> Result<(), SimError> {
        require(
            self.gas.gamma > 1.0 && self.gas.gamma.is_finite(),
            "gas.gamma",
            "must be a finite number > 1",
        )?;
        require(
            self.gas.gas_constant > 0.0 && self.gas.gas_constant.is_finite(),
            "gas.gas_constant",
            "must be a finite number > 0",
        )?;
        if let SmoothingLength::Adaptive { h_over_spacing } = self.smoothing_length {
            require(
                h_over_spacing > 0.0 && h_over_spacing.is_finite(),
                "physics.smoothing_length.h_over_spacing",
                "must be finite and > 0 (the paper's cases use 1.3 to 2)",
            )?;
        }
        if let Some(av) = self.artificial_viscosity {
            require(
                av.alpha >= 0.0 && av.beta >= 0.0 && av.alpha.is_finite() && av.beta.is_finite(),
                "physics.artificial_viscosity",
                "alpha and beta must be finite and >= 0",
            )?;
            if let Some(sw) = av.switch {
                require(
                    sw.alpha_min >= 0.0 && sw.alpha_min <= av.alpha && sw.decay > 0.0,
                    "physics.artificial_viscosity.switch",
                    "needs 0 <= alpha_min <= alpha and decay > 0",
                )?;
            }
        }
        if let Some(v) = self.physical_viscosity {
            require(
                v.mu > 0.0 && v.mu.is_finite(),
                "physics.physical_viscosity.mu",
                "must be finite and > 0 (remove the table to switch viscosity off)",
            )?;
        }
        if let Some(r) = self.repulsion {
            require(
                r.zeta >= 0.0 && r.exponent > 0.0 && r.zeta.is_finite() && r.exponent.is_finite(),
                "physics.repulsion",
                "zeta must be >= 0 and exponent > 0",
            )?;
        }
        if let Some(c) = self.wall_contact {
            require(
                c.strength > 0.0 && c.strength.is_finite() && c.range > 0.0 && c.range <= 1.0,
                "physics.wall_contact",
                "strength must be finite and > 0, range in (0, 1] wall spacings",
            )?;
        }
        require(
            (0.0..=1.0).contains(&self.wall_proximity)
                && (self.wall_proximity == 0.0
                    || matches!(self.wall_density, WallDensity::FluidShepard | WallDensity::FluidLinear)),
            "physics.wall_proximity",
            "must be in [0, 1], and above 0 only with physics.wall_density = \"fluid_shepard\" or \"fluid_linear\"",
        )?;
        if let Some(s) = self.particle_shifting {
            require(
                s.coefficient > 0.0
                    && s.coefficient.is_finite()
                    && s.max_fraction > 0.0
                    && s.max_fraction <= 0.5,
                "physics.particle_shifting",
                "coefficient must be finite and > 0 (2 is the usual value), max_fraction in (0, 0.5]",
            )?;
        }
        if let Some(d) = self.density_diffusion {
            require(
                d.delta >= 0.0 && d.delta <= 1.0,
                "physics.density_diffusion.delta",
                "must be in [0, 1] (0.1 is the usual value)",
            )?;
            require(
                d.form != DiffusionForm::PressureIsentropic || self.duct.is_none(),
                "physics.density_diffusion.form",
                "'pressure_isentropic' is not defined for a quasi-1D duct (its state holds rho A and p A, whose differences mix the area in); use 'density'",
            )?;
        }
        if let Some(c) = self.heat_conduction {
            require(
                c.conductivity >= 0.0 && c.conductivity.is_finite(),
                "physics.heat_conduction",
                "the conductivity must be finite and >= 0 (set prandtl > 0)",
            )?;
        }
        if let Some(duct) = &self.duct {
            duct.validate()?;
        }
        let ts = &self.time_step;
        for (name, value) in [
            ("cfl", ts.cfl),
            ("viscous", ts.viscous),
            ("force", ts.force),
        ] {
            require(
                value > 0.0 && value <= 1.0,
                &format!("time_step.{name}"),
                "must be in (0, 1]",
            )?;
        }
        require(
            ts.viscous <= MAX_VISCOUS_COEFFICIENT,
            "time_step.viscous",
            "must be <= 1/16: above it the grid-scale viscous mode grows (the integrator is stable for viscous rates only while dt |lambda| <= 1)",
        )?;
        require(ts.dt_max > 0.0, "time_step.dt_max", "must be > 0")?;
        require(
            ts.dt_min >= 0.0 && ts.dt_min < ts.dt_max,
            "time_step.dt_min",
            "must be >= 0 and below dt_max",
        )?;
        Ok(())
    }
}
