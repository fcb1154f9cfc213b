"""Two-dimensional flow past a circular cylinder (paper section 6.2, Figs. 6-9; issue 5).

Geometry (the paper's figure is lost; the issue fixes it): a cylinder of diameter D at the
origin, the inflow face at x = ``inflow_x``, the outflow face at x = ``outflow_x``, periodic
top and bottom at y = +-``width`` / 2. Particles from
:func:`throughflow.geometry.cylinder.cylinder_particles`: wall rings inside the body
(enough to cover the kernel support), fluid rings next to it blended into a lattice.

Units: D, the inlet velocity U and the inlet density rho are the setup's ``diameter``,
``velocity``, ``density``; the gas constant is ``[gas] gas_constant``. The inlet temperature
follows from the Mach number, T = (U / M)^2 / (gamma R), and the pressure p = rho R T.
The Reynolds number is rho U D / mu with mu from ``[physics.physical_viscosity]``.

Spacing: the lattice spacing dx_x tiles the domain [inflow_x, outflow_x] exactly (the
nearest to ``spacing_ratio`` D), and each zone is the smallest whole multiple of dx_x that
covers the support 2h, so a particle born one zone length upstream lands on the lattice.
The rings use the same spacing.

Grading (issue 6, ``coarse_spacing_ratio``): the lattice rows follow a spacing s(y), fine
(``spacing_ratio``) for |y| <= ``fine_half_width``, coarse for |y| >= ``coarse_from``; each
row takes the x spacing nearest its height that divides the zone length, and the zone
length divides the domain, so the zone births every row's particles on the row's own
lattice and the graded distribution is kept through the run. Lattice particles get h =
``smoothing_ratio`` times the square root of their cell; the rings and the walls h =
``smoothing_ratio`` dx.

Grading at the wall (``wall_spacing_ratio``, beyond the paper): the wall rings take that
spacing and the fluid rings grow from it by ``wall_growth`` per ring up to dx (see
:func:`throughflow.geometry.cylinder.cylinder_particles`); each ring particle and each wall
particle takes h = ``smoothing_ratio`` times its ring's spacing. The surface readings of the
summary (cp, the near-wall velocity, the wall traction) then use the wall's spacing and h.

Boundaries (``boundaries``): "prescribed" (paper set-up (a): u and T at the inlet, p at the
outlet, the outlet's density and velocity the particles' own or extrapolated), "giles"
(set-up (b): Giles non-reflecting inlet and outlet about the inlet state), or
"partially_reflecting" (Giles inlet, Poinsot-Lele outlet with ``sigma``).

Start: impulsive, the whole fluid at the inlet state; the start-up transient leaves through
the zones. The summary's time averages (cp(theta), the recirculation length, the separation
angle, Cd) are over outputs with t >= ``average_from`` (in D / U); see
``setups/cylinder_measures.py``.
"""

from __future__ import annotations

import math
from functools import cache
from typing import TYPE_CHECKING, Any, Literal

import numpy as np
from pydantic import Field

from throughflow.case_schema.base import CaseModel
from throughflow.case_schema.errors import Problem
from throughflow.geometry.cylinder import (
    FLUID_LATTICE,
    CylinderParticles,
    cylinder_particles,
    graded_ring_spacings,
)
from throughflow.geometry.lattice import graded_spacing
from throughflow.setups.base import InitialState, Perturbation, Setup, internal_energy, kind_codes

if TYPE_CHECKING:
    from throughflow.case import Case


class CylinderParams(CaseModel):
    kind: Literal["cylinder"]
    diameter: float = Field(default=1.0, gt=0, description="the cylinder diameter D",
                            examples=[1.0])
    velocity: float = Field(default=1.0, gt=0, description="the inlet velocity U (along +x)",
                            examples=[1.0])
    density: float = Field(default=1.0, gt=0, description="the inlet density rho",
                           examples=[1.0])
    mach: float = Field(default=0.1, gt=0, lt=0.5,
                        description="the inlet Mach number U / a (low: a nearly "
                                    "incompressible flow)", examples=[0.1])
    inflow_x: float = Field(default=-5.0, lt=0,
                            description="the x of the inflow face, in D (upstream: < 0)",
                            examples=[-5.0])
    outflow_x: float = Field(default=10.0, gt=0,
                             description="the x of the outflow face, in D (downstream: > 0)",
                             examples=[10.0])
    width: float = Field(default=8.0, gt=0,
                         description="the periodic width in y, in D (y from -width/2 to "
                                     "width/2)", examples=[8.0])
    spacing_ratio: float = Field(default=0.11, gt=0, le=0.25,
                                 description="the particle spacing dx / D (near the body and, "
                                             "when graded, in the band |y| <= "
                                             "fine_half_width)", examples=[0.11])
    coarse_spacing_ratio: float | None = Field(
        default=None, gt=0, le=0.5,
        description="grade the lattice rows in y: this spacing / D for |y| >= coarse_from, "
                    "spacing_ratio for |y| <= fine_half_width, a smooth transition between "
                    "(rows keep near-square cells; none: uniform)", examples=[0.165])
    fine_half_width: float = Field(default=1.5, gt=0,
                                   description="with coarse_spacing_ratio: the half-width (in "
                                               "D) of the band at the fine spacing",
                                   examples=[1.5])
    coarse_from: float = Field(default=3.0, gt=0,
                               description="with coarse_spacing_ratio: |y| (in D) from which "
                                           "the spacing is the coarse one", examples=[3.0])
    wall_spacing_ratio: float | None = Field(
        default=None, gt=0,
        description="grade the rings at the body: the wall rings' spacing / D, below "
                    "spacing_ratio; the fluid rings grow from it by wall_growth per ring up "
                    "to spacing_ratio (none: every ring at spacing_ratio; beyond the paper)",
        examples=[0.025])
    wall_growth: float = Field(default=1.1, ge=1.02, le=1.3,
                               description="with wall_spacing_ratio: each fluid ring's spacing "
                                           "over the one inside it", examples=[1.1])
    smoothing_ratio: float = Field(default=2.0, ge=1.5,
                                   description="h / dx (2D needs about 2)", examples=[2.0])
    boundaries: Literal["prescribed", "giles", "partially_reflecting"] = Field(
        default="giles",
        description='the zone conditions: "prescribed" (u, T in; p out: the paper\'s set-up '
                    '(a)), "giles" (non-reflecting in and out: set-up (b)) or '
                    '"partially_reflecting" (Giles in, Poinsot-Lele out)',
        examples=["giles"])
    sigma: float = Field(default=0.25, ge=0,
                         description='the outlet relaxation coefficient of '
                                     '"partially_reflecting"', examples=[0.25])
    inflow_sigma: float = Field(
        default=0.0, ge=0,
        description='with "giles" or "partially_reflecting": the Poinsot-Lele relaxation of '
                    "the inlet's mean velocity toward the free stream (0: the paper's "
                    "non-reflecting inlet, whose through-flow settles below U by the drag's "
                    "pressure drop over 2 rho a; beyond the paper)", examples=[0.25])
    outflow_scope: Literal["each_particle", "face_mean"] = Field(
        default="each_particle",
        description='with "giles" or "partially_reflecting": where the outlet sets its '
                    'incoming characteristic J3: at every particle ("each_particle", the '
                    'paper: in the wake it holds p - p_ref = rho a (u - U), a suction) or on '
                    'the face\'s mean ("face_mean": each particle\'s departure from the mean '
                    'passes from the interior; beyond the paper)',
        examples=["face_mean"])
    outflow_others: Literal["evolved", "extrapolated"] = Field(
        default="extrapolated",
        description='with "prescribed": the outlet particles\' density and velocity, their '
                    'own ("evolved", the paper) or RKPM-extrapolated from the interior',
        examples=["extrapolated"])
    rings: Literal["alternating", "off_axis"] = Field(
        default="alternating",
        description='the fluid rings around the body: "alternating" (every other ring '
                    'staggered; the unstaggered ones have a particle at each stagnation '
                    'point, which the symmetry holds there) or "off_axis" (every ring '
                    'staggered with an even count: none on the x axis)',
        examples=["alternating"])
    wall_velocity: Literal["shepard", "mirror"] = Field(
        default="shepard",
        description='the fluid velocity the wall particles reflect in the viscous terms: '
                    '"shepard" (the Shepard average around each wall particle, Adami et al.) '
                    'or "mirror" (first-order RKPM at its mirror point in the surface)',
        examples=["shepard"])
    start_perturbation: float = Field(
        default=0.0, ge=0, le=0.5,
        description="a transverse velocity bump, as a fraction of U (Gaussian, 0.5 D wide, "
                    "1.5 D behind the body), in the initial state or added at "
                    "perturbation_time: it breaks the mirror symmetry so that shedding "
                    "starts sooner (0: none)", examples=[0.1])
    perturbation_time: float = Field(
        default=0.0, ge=0,
        description="when the start_perturbation bump is added (in D / U): 0 puts it in the "
                    "initial state; later it is added to the fluid particles' velocity then, "
                    "when the symmetric wake it is to tip over has formed", examples=[10.0])
    average_from: float = Field(default=60.0, ge=0,
                                description="the time (in D / U) from which the summary "
                                            "averages cp, Cd and the wake", examples=[60.0])
    steady_span: float = Field(default=20.0, gt=0,
                               description="the steady criterion's span (in D / U): steady "
                                           "when Cd changed by < steady_tolerance over it",
                               examples=[20.0])
    steady_tolerance: float = Field(default=0.005, gt=0,
                                    description="the relative change of Cd over steady_span "
                                                "that counts as steady", examples=[0.005])


PERTURBATION_CENTRE = 1.5  # D behind the centre: in the near wake, where shedding begins
PERTURBATION_WIDTH = 0.5  # D: the Gaussian's e-folding radius


# --- the reference state and the geometry ----------------------------------------------------

def reference_state(case: Case) -> dict[str, float]:
    """rho, u, p, T, a, mu, Re of the inlet (free-stream) state."""
    params: CylinderParams = case.setup
    gamma, gas_constant = case.gas.gamma, case.gas.gas_constant
    a = params.velocity / params.mach
    temperature = a * a / (gamma * gas_constant)
    viscosity = case.physics.physical_viscosity
    mu = viscosity.mu if viscosity is not None else 0.0
    reynolds = (params.density * params.velocity * params.diameter / mu) if mu > 0 else math.inf
    return {"rho": params.density, "u": params.velocity,
            "p": params.density * gas_constant * temperature, "T": temperature, "a": a,
            "mu": mu, "Re": reynolds}


def time_unit(case: Case) -> float:
    """D / U."""
    return case.setup.diameter / case.setup.velocity


def graded(params: CylinderParams) -> bool:
    """Whether the lattice rows are graded in y (``coarse_spacing_ratio`` given)."""
    return params.coarse_spacing_ratio is not None


def _graded_period(params: CylinderParams) -> float:
    """The zone length of a graded lattice: length / k (k whole), covering the coarsest
    particles' support 2 h, so that every row's x spacing (length / k / n) tiles the domain
    [inflow_x, outflow_x] and the zones. Of the k that do, the one whose fine spacing
    length / k / n comes nearest spacing_ratio D (ties: the shortest zone)."""
    length = (params.outflow_x - params.inflow_x) * params.diameter
    support = 2.0 * params.smoothing_ratio * params.coarse_spacing_ratio * params.diameter
    target = params.spacing_ratio * params.diameter
    k_max = max(1, math.floor(length / support + 1e-9))

    def error(k: int) -> float:
        period = length / k
        return abs(period / max(1, round(period / target)) / target - 1.0)

    return length / min(range(k_max, max(1, k_max // 2) - 1, -1), key=error)


def lattice_spacing(params: CylinderParams) -> float:
    """dx_x: the spacing nearest to spacing_ratio D that tiles [inflow_x, outflow_x] D (with
    grading: that divides the zone length, so the fine rows tile it too)."""
    target = params.spacing_ratio * params.diameter
    if graded(params):
        period = _graded_period(params)
        return period / max(1, round(period / target))
    length = (params.outflow_x - params.inflow_x) * params.diameter
    return length / max(1, round(length / target))


def zone_length(params: CylinderParams) -> float:
    """The smallest whole multiple of dx_x covering the support 2h (with grading: the
    period of every row, covering the coarse particles' support)."""
    if graded(params):
        return _graded_period(params)
    dx = lattice_spacing(params)
    return math.ceil(2.0 * params.smoothing_ratio - 1e-9) * dx


def smoothing_length(params: CylinderParams) -> float:
    """h of the uniform rings and the lattice near the body (everywhere, without grading)."""
    return params.smoothing_ratio * lattice_spacing(params)


def wall_spacing(params: CylinderParams) -> float:
    """The wall rings' spacing: wall_spacing_ratio D when graded at the wall, else dx."""
    if params.wall_spacing_ratio is None:
        return lattice_spacing(params)
    return params.wall_spacing_ratio * params.diameter


def wall_smoothing_length(params: CylinderParams) -> float:
    """h of the wall particles and of the fluid ring next to them."""
    return params.smoothing_ratio * wall_spacing(params)


def wall_graded_depth(params: CylinderParams) -> float:
    """How far out from the surface the graded rings reach (0 without wall grading)."""
    if params.wall_spacing_ratio is None:
        return 0.0
    return float(np.sum(graded_ring_spacings(wall_spacing(params), lattice_spacing(params),
                                              params.wall_growth)))


@cache
def _particles(diameter: float, dx: float, x_min: float, x_max: float, half_width: float,
               h: float, grading: tuple[float, float, float, float] | None,
               off_axis: bool, wall: tuple[float, float] | None) -> CylinderParticles:
    at_wall = {} if wall is None else {"wall_spacing": wall[0], "growth": wall[1]}
    if grading is None:
        return cylinder_particles(diameter, dx, x_min, x_max, -half_width, half_width,
                                  smoothing_length=h, periodic_y=True, off_axis=off_axis,
                                  **at_wall)
    coarse, y_fine, y_coarse, period = grading
    return cylinder_particles(diameter, dx, x_min, x_max, -half_width, half_width,
                              smoothing_length=h, periodic_y=True,
                              graded_y=graded_spacing(dx, coarse, y_fine, y_coarse),
                              row_period=period, off_axis=off_axis, **at_wall)


def particles(case: Case) -> CylinderParticles:
    """The wall and fluid particles over the domain and both zones (cached per geometry)."""
    params: CylinderParams = case.setup
    D, zone = params.diameter, zone_length(params)
    grading = None
    if graded(params):
        grading = (params.coarse_spacing_ratio * D, params.fine_half_width * D,
                   params.coarse_from * D, zone)
    wall = None
    if params.wall_spacing_ratio is not None:
        wall = (wall_spacing(params), params.wall_growth)
    return _particles(D, lattice_spacing(params), params.inflow_x * D - zone,
                      params.outflow_x * D + zone, 0.5 * params.width * D,
                      smoothing_length(params), grading, params.rings == "off_axis", wall)


def fluid_smoothing_lengths(case: Case, body: CylinderParticles) -> np.ndarray:
    """h of each fluid particle: h / dx times its local spacing, the square root of its
    cell for a lattice particle of a graded lattice, its ring's spacing for a ring particle,
    dx for the blend."""
    params: CylinderParams = case.setup
    h = params.smoothing_ratio * body.fluid_spacing
    if graded(params):
        on_lattice = body.fluid_kind == FLUID_LATTICE
        h[on_lattice] = params.smoothing_ratio * np.sqrt(body.fluid_volume[on_lattice])
    return h


def check(case: Case) -> list[Problem]:
    params: CylinderParams = case.setup
    problems = []
    if case.physics.physical_viscosity is None:
        problems.append(Problem(
            "physics.physical_viscosity",
            "the cylinder needs a viscous fluid: add [physics.physical_viscosity] with mu = "
            "rho U D / Re, e.g. mu = 0.025 for Re = 40 with rho = U = D = 1"))
    fine = params.wall_spacing_ratio
    if fine is not None and not 0.25 * params.spacing_ratio <= fine < params.spacing_ratio:
        problems.append(Problem(
            "setup.wall_spacing_ratio",
            f"setup.wall_spacing_ratio = {fine:g} is not finer than setup.spacing_ratio = "
            f"{params.spacing_ratio:g}: lower it, or remove it for rings at the uniform spacing"
            if fine >= params.spacing_ratio else
            f"setup.wall_spacing_ratio = {fine:g} is below a quarter of setup.spacing_ratio = "
            f"{params.spacing_ratio:g} (the time step follows the finest h): raise it, or "
            "refine setup.spacing_ratio as well"))
        return problems
    # the ring region and its blend band, in D
    reach = 0.5 + wall_graded_depth(params) / params.diameter + (6 + 4) * params.spacing_ratio
    for key, distance in (("setup.inflow_x", -params.inflow_x),
                          ("setup.outflow_x", params.outflow_x),
                          ("setup.width", 0.5 * params.width)):
        if distance < reach + 2.0 * params.smoothing_ratio * params.spacing_ratio:
            problems.append(Problem(
                key, f"{key} puts a boundary {distance:g} D from the centre, inside the "
                     f"cylinder's ring region ({reach:.3g} D plus the kernel support 2h = "
                     f"{2.0 * params.smoothing_ratio * params.spacing_ratio:.3g} D): move it "
                     f"out (e.g. inflow_x = -5, outflow_x = 10, width = 8) or lower "
                     f"setup.smoothing_ratio or setup.spacing_ratio"))
    if graded(params):
        if params.coarse_spacing_ratio <= params.spacing_ratio:
            problems.append(Problem(
                "setup.coarse_spacing_ratio",
                f"setup.coarse_spacing_ratio = {params.coarse_spacing_ratio:g} is not coarser "
                f"than setup.spacing_ratio = {params.spacing_ratio:g}: raise it, or remove it "
                "for a uniform lattice"))
        if not params.fine_half_width < params.coarse_from <= 0.5 * params.width:
            problems.append(Problem(
                "setup.coarse_from",
                f"need setup.fine_half_width ({params.fine_half_width:g}) < setup.coarse_from "
                f"({params.coarse_from:g}) <= setup.width / 2 ({0.5 * params.width:g}): move "
                "setup.coarse_from between the two"))
        if params.fine_half_width < reach:
            problems.append(Problem(
                "setup.fine_half_width",
                f"the fine band |y| <= setup.fine_half_width = {params.fine_half_width:g} D must "
                f"hold the ring region and its blend band ({reach:.3g} D): widen it"))
    return problems


# --- the initial state and the zones ---------------------------------------------------------

def zone_settings(case: Case) -> list[dict[str, Any]]:
    """The inlet and outlet as ``_core.ZoneSettings`` dicts."""
    params: CylinderParams = case.setup
    ref = reference_state(case)
    D, length = params.diameter, zone_length(params)
    reference = {"reference_density": ref["rho"], "reference_velocity": ref["u"],
                 "reference_pressure": ref["p"]}
    if params.boundaries == "prescribed":
        inflow = {"type": "prescribed_inflow", "velocity": [ref["u"], 0.0],
                  "temperature": ref["T"]}
        outflow = {"type": "prescribed_outflow", "pressure": ref["p"],
                   "extrapolate_others": params.outflow_others == "extrapolated"}
    else:
        sigma = params.sigma if params.boundaries == "partially_reflecting" else 0.0
        relaxation_length = (params.outflow_x - params.inflow_x) * D
        inflow = {"type": "giles_inflow", "tangential_velocity": [0.0, 0.0],
                  "sigma": params.inflow_sigma, "relaxation_length": relaxation_length,
                  **reference}
        outflow = {"type": "giles_outflow", "sigma": sigma,
                   "relaxation_length": relaxation_length, "scope": params.outflow_scope,
                   **reference}
    return [
        {"name": "inlet", "kind": "inflow", "face_point": [params.inflow_x * D, 0.0],
         "normal": [1.0, 0.0], "length": length, "condition": inflow},
        {"name": "outlet", "kind": "outflow", "face_point": [params.outflow_x * D, 0.0],
         "normal": [-1.0, 0.0], "length": length, "condition": outflow},
    ]


def _bump(case: Case, x: np.ndarray) -> np.ndarray:
    """The transverse velocity of the start perturbation at the points ``x``."""
    params: CylinderParams = case.setup
    D = params.diameter
    offset = (x[:, :2] - [PERTURBATION_CENTRE * D, 0.0]) / (PERTURBATION_WIDTH * D)
    return params.start_perturbation * reference_state(case)["u"] * np.exp(
        -np.sum(offset**2, axis=1))


def perturbations(case: Case) -> list[Perturbation]:
    """The start perturbation, when it comes after the start: added then to the fluid
    particles' transverse velocity (the wake is near the body, so no zone particle is
    touched; the bump is zero to round-off a body length away)."""
    params: CylinderParams = case.setup
    if params.start_perturbation == 0 or params.perturbation_time == 0:
        return []
    fluid = kind_codes()["fluid"]

    def velocity(arrays: dict[str, np.ndarray]) -> np.ndarray:
        dv = np.zeros_like(arrays["v"])
        is_fluid = arrays["kind"] == fluid
        dv[is_fluid, 1] = _bump(case, arrays["x"][is_fluid])
        return dv

    return [Perturbation(params.perturbation_time, velocity)]


def make_initial(case: Case) -> InitialState:
    params: CylinderParams = case.setup
    ref = reference_state(case)
    body = particles(case)
    n_fluid, n_wall = body.n_fluid, body.n_wall
    x = np.vstack([body.fluid, body.wall])
    volume = np.concatenate([body.fluid_volume, body.wall_volume])
    n = n_fluid + n_wall
    v = np.zeros((n, 2))
    v[:n_fluid, 0] = ref["u"]  # impulsive start; the walls are at rest
    if params.start_perturbation > 0 and params.perturbation_time == 0:
        v[:n_fluid, 1] = _bump(case, body.fluid)
    rho = np.full(n, ref["rho"])
    codes = kind_codes()
    kind = np.concatenate([np.full(n_fluid, codes["fluid"], np.uint8),
                           np.full(n_wall, codes["wall"], np.uint8)])
    D, zone = params.diameter, zone_length(params)
    half = 0.5 * params.width * D
    # each wall particle's reflection in the surface r = R: 2 (R - r_w) along the normal
    depth = 0.5 * D - np.hypot(body.wall[:, 0], body.wall[:, 1])
    mirrors = np.zeros((n, 2))
    mirrors[n_fluid:] = 2.0 * depth[:, None] * body.wall_normal
    return InitialState(
        x=x, v=v, rho=rho,
        e=internal_energy(np.full(n, ref["p"]), rho, case.gas.gamma),
        m=rho * volume,
        h=np.concatenate([fluid_smoothing_lengths(case, body),
                          np.full(n_wall, wall_smoothing_length(params))]),
        kind=kind,
        domain={"lo": [params.inflow_x * D - zone, -half],
                "hi": [params.outflow_x * D + zone, half], "periodic": [False, True]},
        zones=zone_settings(case),
        wall_force_gauge=ref["p"],  # forces from p - p_inf: see boundary/wall_force.rs
        wall_mirror_offsets=mirrors if params.wall_velocity == "mirror" else None,
    )


def _summarize(result: Any) -> dict[str, Any]:
    from throughflow.setups.cylinder_measures import summarize

    return summarize(result)


def _figures_so_far(case: Any, diagnostics: Any, start: float | None) -> dict[str, Any]:
    from throughflow.setups.cylinder_measures import figures_so_far

    return figures_so_far(case, diagnostics, start)


def _plot(result: Any, plot_dir: Any) -> list[Any]:
    from throughflow.setups.cylinder_plots import plot

    return plot(result, plot_dir)


# "id" labels the particles by their material coordinate (cylinder_plots.py, Fig. 10); the
# force on each wall particle gives the surface traction (cylinder_measures.py).
SNAPSHOT_FIELDS = ("x", "v", "p", "kind", "id", "wall_force_id", "wall_force_pressure",
                   "wall_force_repulsion", "wall_force_viscous", "wall_force_artificial")

SETUP = Setup(
    params=CylinderParams,
    dimensions=(2,),
    make_initial=make_initial,
    summarize=_summarize,
    plot=_plot,
    check=check,
    snapshot_fields=SNAPSHOT_FIELDS,
    perturbations=perturbations,
    figures_so_far=_figures_so_far,
)
