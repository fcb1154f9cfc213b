"""The tables of a case file other than ``[setup]`` (whose models live with each setup).

Each field's ``description`` completes the sentence "set <key> to ..." and its first example
is what an error message proposes, so both are written to be read in an error.
"""

from typing import Annotated, Literal

from pydantic import BeforeValidator, Field

from throughflow.case_schema.base import CaseModel, whole_number


class CaseInfo(CaseModel):
    """``[case]``: what the case is and in which units its numbers are."""

    name: str = Field(min_length=1, description="a short name for the case", examples=["sod"])
    description: str = Field(default="", description="one line saying what the case shows",
                             examples=["Sod shock tube"])
    dimension: Annotated[Literal[1, 2, 3], BeforeValidator(whole_number)] = Field(
        description="the number of space dimensions", examples=[1])
    units: str = Field(min_length=1,
                       description="the unit system all numbers are in (stated in every case)",
                       examples=["nondimensional"])


class TimeSettings(CaseModel):
    """``[time]``: how long to simulate and how often to write outputs."""

    end: float = Field(gt=0, description="the simulated end time", examples=[0.2])
    output_interval: float = Field(
        gt=0, description="the simulated time between outputs (<= time.end)", examples=[0.02])
    progress_every_steps: int = Field(
        default=50, ge=1, description="the number of steps between progress-bar updates",
        examples=[50])


class GasSettings(CaseModel):
    """``[gas]``: the ideal gas, p = rho R T and e = R T / (gamma - 1)."""

    gamma: float = Field(default=1.4, gt=1, description="the ratio of specific heats",
                         examples=[1.4])
    gas_constant: float = Field(default=1.0, gt=0, description="the specific gas constant R",
                                examples=[1.0])


class ViscositySwitch(CaseModel):
    """``[physics.artificial_viscosity.switch]``: Morris & Monaghan (1997) switch."""

    alpha_min: float = Field(default=0.0, ge=0,
                             description="the coefficient away from compression (<= alpha)",
                             examples=[0.05])
    decay: float = Field(default=0.2, gt=0, le=1,
                         description="decay constant C: alpha relaxes to alpha_min over "
                         "h / (C c)", examples=[0.2])


class ArtificialViscosity(CaseModel):
    """``[physics.artificial_viscosity]``: Monaghan-Gingold viscosity (paper eqs. 5-6)."""

    alpha: float = Field(ge=0, description="the linear (bulk) coefficient; with the switch, "
                         "the largest", examples=[1.0])
    beta: float = Field(ge=0, description="the quadratic (von Neumann-Richtmyer) coefficient",
                        examples=[2.0])
    switch: ViscositySwitch | None = Field(
        default=None,
        description="per-particle alpha: D alpha/Dt = -(alpha - alpha_min) c C / h + "
        "max(-div u, 0) (alpha_max - alpha), beta scaled with it; absent: the paper's "
        "constant alpha, beta", examples=[{"alpha_min": 0.05, "decay": 0.2}])


class PhysicalViscosity(CaseModel):
    """``[physics.physical_viscosity]``: the physical viscous term, paper eq. 7 by default."""

    mu: float = Field(gt=0, description="the dynamic viscosity", examples=[0.01])
    form: Literal["paper", "morris"] = Field(
        default="paper",
        description=("the SPH operator for mu lap u: 'paper' is eq. 7 (a force along the "
                     "separation, whose viscosity on a lattice is 0.964 mu along its axes "
                     "and 1.010 mu along its diagonals at h = 2 dx); 'morris' is Morris et "
                     "al. (1997), a force along the velocity difference, the same 0.987 mu "
                     "in every direction (beyond the paper)"),
        examples=["paper"])


class Repulsion(CaseModel):
    """``[physics.repulsion]``: Monaghan's repulsive term (paper eqs. 8-9)."""

    zeta: float = Field(ge=0, description="the strength of the repulsive term", examples=[0.1])
    exponent: float = Field(default=1.0, gt=0,
                            description="the power of W(r)/W(dr) (1 is the paper's eq. 8)",
                            examples=[1.0])


class DensityDiffusion(CaseModel):
    """``[physics.density_diffusion]``: Molteni & Colagrossi's (2009) density diffusion
    (beyond the paper): damps particle-scale density noise, which at low Mach number is a
    large pressure noise."""

    delta: float = Field(default=0.1, ge=0, le=1,
                         description="the coefficient of the diffusion term (0.1 is usual)",
                         examples=[0.1])
    form: Literal["density", "pressure_isentropic"] = Field(
        default="density",
        description=("what is diffused: 'density' is Molteni & Colagrossi's term, the "
                     "density differences at constant internal energy, which moves each "
                     "particle off its isentrope (the acoustic noise it damps becomes a "
                     "temperature noise); 'pressure_isentropic' diffuses (p_a - p_b) / c^2 "
                     "instead and gives the diffused density its isentropic energy, "
                     "D e = (p / rho^2) D rho, so it makes no entropy and leaves an entropy "
                     "scatter at uniform pressure alone (beyond the paper; "
                     "crates/core/src/physics/density_diffusion.rs)"),
        examples=["density"])


class HeatConduction(CaseModel):
    """``[physics.heat_conduction]``: Fourier heat conduction between fluid particles
    (beyond the paper, whose model conducts no heat), with the conductivity of a gas of
    Prandtl number ``prandtl``: K = k / c_v = gamma mu / Pr. Walls are adiabatic. It damps
    the particle-scale scatter of internal energy, which at low Mach number is a large
    pressure noise. Needs ``[physics.physical_viscosity]``."""

    prandtl: float = Field(default=0.71, gt=0,
                           description="the Prandtl number mu c_p / k (air: 0.71)",
                           examples=[0.71])


class WallContact(CaseModel):
    """``[physics.wall_contact]``: a Lennard-Jones contact force between fluid and wall
    particles, acting only closer than ``range`` wall spacings (beyond the paper; Monaghan
    1994): it keeps fluid particles from slipping into a body."""

    strength: float = Field(gt=0, description="the strength D, a velocity squared of the "
                                              "order of the largest flow speed squared",
                            examples=[4.0])
    range: float = Field(default=0.9, gt=0, le=1,
                         description="the reach r0 in wall particle spacings (fluid particles "
                                     "in place sit a spacing away)", examples=[0.9])


class ParticleShifting(CaseModel):
    """``[physics.particle_shifting]``: each step, fluid particles move down the gradient of
    the particle concentration by -A h U dt grad C (beyond the paper; Skillen et al. 2013),
    which keeps the distribution regular without the momentum exchange of the repulsive
    term (``validation/taylor_green/README.md``)."""

    coefficient: float = Field(default=2.0, gt=0,
                               description="A, the strength (1-6 in the literature)",
                               examples=[2.0])
    max_fraction: float = Field(default=0.1, gt=0, le=0.5,
                                description="the largest shift per step, in particle spacings",
                                examples=[0.1])
    near_walls: bool = Field(default=True,
                             description="shift fluid particles within a support of a wall too "
                                         "(false: they keep their positions)",
                             examples=[True])
    taylor_correction: bool = Field(
        default=False,
        description="carry a shifted particle's velocity, density and energy to its new "
                    "position, f += delta x . grad f (Lind et al. 2012); false: it keeps "
                    "them, which conserves momentum and energy exactly",
        examples=[False])
    speed: Literal["largest", "own"] = Field(
        default="largest",
        description='U in the shift: "largest", the largest fluid speed of the step (every '
                    'particle alike), or "own", the particle\'s own speed (Skillen et al. '
                    "2013), which shifts slow particles (boundary layers, recirculation) less",
        examples=["largest"])


class PhysicsSettings(CaseModel):
    """``[physics]``: which terms are on. An absent sub-table means that term is off."""

    kernel: Literal["cubic_spline", "wendland_c2"] = Field(
        default="cubic_spline",
        description=('the smoothing kernel of every SPH sum, both of support 2h: '
                     '"cubic_spline", the paper\'s, or "wendland_c2" (beyond the paper), whose '
                     "positive Fourier transform leaves no pairing mode at any neighbour count "
                     "(Dehnen & Aly 2012; crates/core/src/kernel/)"),
        examples=["cubic_spline"])
    kernel_correction: Literal["none", "bonet_lok"] = Field(
        default="none", description='the kernel correction, "none" or "bonet_lok"',
        examples=["none"])
    adaptive_smoothing: float | None = Field(
        default=None, gt=0,
        description="k in h = k (m / rho)^(1/dim), recomputed every step (absent: h fixed)",
        examples=[1.5])
    artificial_viscosity: ArtificialViscosity | None = None
    physical_viscosity: PhysicalViscosity | None = None
    repulsion: Repulsion | None = None
    density_diffusion: DensityDiffusion | None = None
    heat_conduction: HeatConduction | None = None
    wall_contact: WallContact | None = None
    wall_density: Literal["kernel_sum", "fluid_referenced", "fluid_shepard",
                          "fluid_linear"] = Field(
        default="kernel_sum",
        description=("how a wall particle's density follows the fluid: 'kernel_sum' is "
                     "rho_w0 S_w / S_w0, its kernel sum against the initial layout's, whose "
                     "fixed wall part lets the wall's pressure fall behind a compressed "
                     "fluid's by about half the fluid's gauge pressure; 'fluid_referenced' "
                     "counts the wall part of the sum at the Shepard density of the fluid "
                     "around it, so a uniformly compressed fluid has the wall at its own "
                     "density; 'fluid_shepard' is the Shepard density of that fluid alone, "
                     "'fluid_linear' that fluid's density continued linearly to the wall "
                     "particle (a first-order fit, the Shepard density where the fit would "
                     "amplify noise); both need the wall contact force to keep the fluid out "
                     "(beyond the paper; crates/core/src/boundary/wall.rs)"),
        examples=["kernel_sum"])
    wall_proximity: float = Field(
        default=0.0, ge=0.0, le=1.0,
        description=("with wall_density = 'fluid_shepard' or 'fluid_linear': the share "
                     "kappa of the 'fluid_referenced' sum's answer to the fluid's approach "
                     "and retreat that the wall adds to the fluid's density (with the "
                     "Shepard density, 0 is it alone and 1 'fluid_referenced'); a wall that "
                     "answers gaps while "
                     "following the fluid's pressure (beyond the paper; "
                     "crates/core/src/boundary/wall.rs)"),
        examples=[0.2])
    wall_normal_velocity: Literal["reversed", "kept"] = Field(
        default="reversed",
        description=("with setup.wall_velocity = 'mirror': what the wall particles' viscous "
                     "velocity does with the normal part of the fluid velocity at their "
                     "mirror points. 'reversed' reverses the whole velocity (an odd "
                     "continuation through the surface); 'kept' reverses the tangential part "
                     "and keeps the normal part, the even continuation that a no-slip wall's "
                     "normal velocity (quadratic in the distance) has, so the viscous terms "
                     "see its second derivative across the wall (beyond the paper; "
                     "crates/core/src/boundary/wall.rs)"),
        examples=["kept"])
    particle_shifting: ParticleShifting | None = None


class TimeStepSettings(CaseModel):
    """``[time_step]``: the stepping scheme and the adaptive time-step criteria."""

    scheme: Literal["two_evaluations", "one_evaluation"] = Field(
        default="two_evaluations",
        description="two_evaluations re-evaluates the rates at the corrected state each step "
        "(velocity Verlet proper); one_evaluation costs about 0.6 of it but needs viscous <= "
        "1/16 and lets undamped sound waves grow slightly",
        examples=["two_evaluations"])

    cfl: float = Field(default=0.25, gt=0, le=1,
                       description="the CFL coefficient in dt <= cfl h / (c + |u|)",
                       examples=[0.25])
    viscous: float = Field(default=0.05, gt=0, le=0.0625,
                           description="the coefficient in dt <= viscous h^2 / nu; at most 1/16, "
                           "since the time integrator is stable for viscous rates only while "
                           "dt |lambda| <= 1 and eq. 7 has |lambda| up to ~16 nu / h^2",
                           examples=[0.05])
    force: float = Field(default=0.25, gt=0,
                         description="the coefficient in dt <= force sqrt(h / |a|)",
                         examples=[0.25])
    dt_max: float = Field(default=float("inf"), gt=0, allow_inf_nan=True,
                          description="the largest time step allowed (inf for no cap)",
                          examples=[0.001])
    dt_min: float = Field(default=1e-12, gt=0,
                          description="the smallest time step before the run counts as "
                                      "blown up", examples=[1e-12])


class OutputSettings(CaseModel):
    """``[output]``: which files a run writes into its output folder."""

    snapshots: bool = Field(default=True, description="true to write HDF5 snapshots",
                            examples=[True])
    paraview: bool = Field(default=True, description="true to write VTU files and a .pvd series",
                           examples=[True])
    plots: bool = Field(default=True, description="true to write the case's PNG plots",
                        examples=[True])
    snapshot_every: int = Field(default=1, ge=1,
                                description="the number of output intervals per snapshot",
                                examples=[1])


class RunSettings(CaseModel):
    """``[run]``: how to run (nothing here changes the physics or the results)."""

    threads: int = Field(default=0, ge=0, description="the number of threads, 0 for all cores",
                         examples=[0])
    checkpoint_wall_seconds: float = Field(
        default=600.0, gt=0, allow_inf_nan=True,
        description="the wall-clock seconds between checkpoints (inf for none by the clock)",
        examples=[600.0])
    checkpoint_interval: float = Field(
        default=float("inf"), gt=0, allow_inf_nan=True,
        description="the simulated time between checkpoints (inf for none by simulated time)",
        examples=[1.0])
    checkpoints_kept: int = Field(default=2, ge=1,
                                  description="the number of newest checkpoints kept",
                                  examples=[2])
    max_particles: int | None = Field(
        default=None, ge=1,
        description="the particle count at which the run stops with an error (none for no "
                    "limit)", examples=[1000000])
    collapse_warning: float = Field(
        default=4.0, gt=1, allow_inf_nan=True,
        description="warn (and keep that state as warning_step<N>.vtu) when the stable step "
        "falls below 1/this of its largest value over the last 100 steps, the first sign of "
        "a slow blow-up; inf for no warning",
        examples=[4.0])
