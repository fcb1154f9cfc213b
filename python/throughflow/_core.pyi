"""Type stubs for the Rust extension ``throughflow._core`` (crates/python).

The extension is glue only: it converts numpy arrays and plain dicts into the typed Rust
structures of ``throughflow-core`` and back. All validation with helpful messages happens in
``throughflow.case`` before anything reaches here; the Rust side still checks shapes and
ranges and raises ``ValueError`` (bad input) or ``SimulationError`` (the run failed).
"""

from typing import Any, Literal, NotRequired, TypedDict

import numpy as np
import numpy.typing as npt

class SimulationError(RuntimeError):
    """The solver stopped: non-finite values, negative density/energy, dt below the floor."""

class ViscositySwitchSettings(TypedDict):
    alpha_min: float
    decay: float

class ArtificialViscositySettings(TypedDict):
    alpha: float  # the largest with the switch
    beta: float
    switch: ViscositySwitchSettings | None  # Morris & Monaghan (1997); None: constant

class PhysicalViscositySettings(TypedDict):
    mu: float  # dynamic viscosity
    # "paper" (eq. 7; the default when absent) or "morris" (Morris et al. 1997)
    form: str

class RepulsionSettings(TypedDict):
    zeta: float
    exponent: float  # f_ab = (W(r)/W(dr))**exponent; the paper's eq. 8 is exponent 1

class DensityDiffusionSettings(TypedDict):
    delta: float  # Molteni-Colagrossi coefficient, 0 to 1
    # "density" (the default when absent) or "pressure_isentropic"
    form: str

class HeatConductionSettings(TypedDict):
    conductivity: float  # K = k / c_v in D e/Dt = (1/rho) div(K grad e); gamma mu / Pr

class WallContactSettings(TypedDict):
    strength: float  # D in D ((r0/r)^12 - (r0/r)^4) dx / r^2, a velocity squared
    range: float  # r0 / the wall particle's spacing

class TimeStepSettings(TypedDict):
    # "two_evaluations" (rates re-evaluated at the corrected state; the default when absent)
    # or "one_evaluation" (half the cost; viscous <= 1/16, slight acoustic growth)
    scheme: str
    cfl: float  # dt <= cfl * h / (c + |u|)
    viscous: float  # dt <= viscous * h^2 / nu
    force: float  # dt <= force * sqrt(h / |a|)
    dt_max: float
    dt_min: float  # a step below this is a blow-up

class ParticleShiftingSettings(TypedDict):
    # each step fluid particles move by -coefficient h U dt grad C, capped at max_fraction
    # of their spacing (U: the largest fluid speed)
    coefficient: float
    max_fraction: float
    near_walls: bool  # false: fluid particles with a wall neighbour are not shifted
    # true: a shifted particle's v, rho and e follow it, f += dx . grad f
    taylor_correction: bool
    # "largest" (the largest fluid speed scales every shift; the default when absent) or
    # "own" (each particle's own speed, Skillen et al. 2013)
    speed: str

class DuctAreaSettings(TypedDict):
    # A(x) and dA/dx at increasing x (cubic Hermite in between, constant beyond the ends).
    # With a duct (1D only) `rho` is the linear density rho A, `p` is p A, masses are per
    # unit length, and arrays() adds `area`.
    x: list[float]
    area: list[float]
    slope: list[float]

class PhysicsSettings(TypedDict):
    gamma: float
    gas_constant: float  # R in p = rho R T, e = R T / (gamma - 1)
    kernel: str  # "cubic_spline" (absent) | "wendland_c2"
    kernel_correction: str  # "none" | "bonet_lok"
    # None (or absent): each particle keeps its h; a float k: h = k (m / rho)^(1/dim) each step
    adaptive_smoothing: float | None
    artificial_viscosity: ArtificialViscositySettings | None
    physical_viscosity: PhysicalViscositySettings | None
    repulsion: RepulsionSettings | None
    density_diffusion: DensityDiffusionSettings | None  # absent or None: off
    heat_conduction: HeatConductionSettings | None  # absent or None: off
    wall_contact: WallContactSettings | None  # absent or None: off
    # "kernel_sum" (absent) | "fluid_referenced" | "fluid_shepard" | "fluid_linear"
    # (boundary/wall.rs)
    wall_density: str
    wall_proximity: float  # absent or None: 0 (kappa, with "fluid_shepard" or "fluid_linear")
    wall_normal_velocity: str  # "reversed" (absent) | "kept" (boundary/wall.rs)
    particle_shifting: ParticleShiftingSettings | None  # absent or None: off
    time_step: TimeStepSettings
    duct_area: DuctAreaSettings | None  # absent or None: no duct

class DomainSettings(TypedDict):
    lo: list[float]  # length dim; used on periodic axes
    hi: list[float]
    periodic: list[bool]

# --- open-boundary zones (crates/python/src/zones.rs, crates/core/src/boundary) -------------
#
# A zone is a planar face (``face_point``, unit ``normal`` pointing into the domain) extruded
# outward by ``length`` (>= the largest kernel support 2h, else ValueError): the region
# -length <= (x - face_point) . normal < 0. Initial particles inside a zone become its
# particles. Inflow: a particle crossing the face becomes fluid and a copy is born one zone
# length upstream. Outflow: a fluid particle crossing the face becomes an outflow particle,
# still solved, and is removed past the far end. Vectors have ``dim`` components.

# A constant, or a table of (t, value) pairs with increasing t: linear in between, constant
# outside. Give the pairs as tuples; the glue rejects inner lists.
TimeSeries = float | list[tuple[float, float]]

class PrescribedInflowCondition(TypedDict):
    """Velocity and temperature set; pressure extrapolated from the interior (RKPM)."""

    type: Literal["prescribed_inflow"]
    velocity: list[float]
    temperature: TimeSeries

class PrescribedOutflowCondition(TypedDict, total=False):
    """Pressure set; density and velocity are the particle's own (the paper), or with
    ``extrapolate_others`` taken from the interior by RKPM (default False)."""

    type: Literal["prescribed_outflow"]
    pressure: TimeSeries
    extrapolate_others: bool

class TotalInflowCondition(TypedDict):
    """Subsonic inflow from total conditions; static pressure extrapolated."""

    type: Literal["total_inflow"]
    total_pressure: float
    total_temperature: float

class SupersonicInflowCondition(TypedDict):
    """Total conditions and static pressure all set."""

    type: Literal["supersonic_inflow"]
    total_pressure: float
    total_temperature: float
    pressure: float

class SupersonicOutflowCondition(TypedDict):
    """Nothing set."""

    type: Literal["supersonic_outflow"]

class GilesInflowCondition(TypedDict):
    """Giles non-reflecting inflow: J1 = J2 = 0, J3 from the interior; with sigma > 0 J2
    relaxes so that the zone's mean velocity tends to the reference
    (dJ2/dt = -sigma (1 - M^2) a / relaxation_length rho a (u_zone - u_ref))."""

    type: Literal["giles_inflow"]
    reference_density: TimeSeries
    reference_velocity: TimeSeries  # along the flow direction (the zone normal)
    reference_pressure: TimeSeries
    tangential_velocity: list[float]  # the components across the normal, set
    sigma: NotRequired[float]  # >= 0; absent or 0 is non-reflecting
    relaxation_length: NotRequired[float]  # > 0 when sigma > 0 (the domain length)

class GilesOutflowCondition(TypedDict):
    """Giles non-reflecting outflow (J3 = 0) or, with sigma > 0, partially reflecting
    (Poinsot & Lele: dJ3/dt = -sigma (1 - M^2) a / relaxation_length (p_zone - p_ref))."""

    type: Literal["giles_outflow"]
    reference_density: TimeSeries
    reference_velocity: TimeSeries  # along the flow direction (out of the domain)
    reference_pressure: TimeSeries
    sigma: float  # >= 0; 0 is non-reflecting
    relaxation_length: float  # > 0 when sigma > 0 (the domain length)
    # where J3 is set: at every particle (absent, the paper) or on the face's mean, each
    # particle's departure from it passed from the interior
    scope: NotRequired[Literal["each_particle", "face_mean"]]

ConditionSettings = (
    PrescribedInflowCondition
    | PrescribedOutflowCondition
    | TotalInflowCondition
    | SupersonicInflowCondition
    | SupersonicOutflowCondition
    | GilesInflowCondition
    | GilesOutflowCondition
)

class ZoneSettings(TypedDict):
    name: str
    kind: Literal["inflow", "outflow"]  # must match the condition's
    face_point: list[float]
    normal: list[float]  # unit, pointing into the domain
    length: float  # >= 2h
    condition: ConditionSettings

class ZoneDiagnostics(TypedDict):
    """One zone's entry in ``Simulation.diagnostics()["zones"]``."""

    name: str
    kind: Literal["inflow", "outflow"]
    mass_through_face: float  # since the start, net of reverse crossings
    particles_through_face: int  # the same in particles
    particles_born: int
    particles_removed: int
    face_fallbacks: int  # zone particles that took the state at the face (last evaluation)
    unsupported: int  # zone particles with no interior support at all (last evaluation)
    particles_in_zone: int

def version() -> str: ...
def kind_codes() -> dict[str, int]:
    """Map from particle-kind name ("fluid", "wall", "inflow", "outflow") to the uint8 code
    used in the ``kind`` array. Python code must use these names, never bare integers."""

class Simulation:
    """An SPH simulation in 1, 2 or 3 dimensions.

    ``particles`` holds float64 arrays ``x`` (N, dim), ``v`` (N, dim), ``rho`` (N,),
    ``e`` (N,) specific internal energy, ``m`` (N,), ``h`` (N,), and uint8 ``kind`` (N,).
    """

    def __init__(
        self,
        dim: int,
        settings: PhysicsSettings,
        particles: dict[str, npt.NDArray[np.generic]],
        domain: DomainSettings,
        threads: int | None = None,
        zones: list[ZoneSettings] | None = None,
    ) -> None: ...
    @property
    def dim(self) -> int: ...
    @property
    def time(self) -> float: ...
    @property
    def step_count(self) -> int: ...
    @property
    def dt(self) -> float:
        """The time step the next step will take (from the last rate evaluation)."""
    @property
    def n_particles(self) -> int: ...
    @property
    def threads(self) -> int: ...
    def advance(self, until: float, max_steps: int | None = None) -> int:
        """Step until ``time >= until`` (the last step is shortened to land on it) or until
        ``max_steps`` steps were taken. Returns the number of steps taken. Releases the GIL."""
    def set_wall_force_gauge(self, gauge: float) -> None:
        """Measure the pressure part of ``diagnostics()["wall_force"]`` from ``gauge`` (the
        free-stream pressure of a body in a stream): a uniform pressure then gives exactly
        no force whatever the particle layout. 0, the default, is the absolute pressure."""
    def set_wall_mirror_offsets(self, offsets: npt.NDArray[np.float64]) -> None:
        """(N, dim) offsets x_m - x_i from each particle to its mirror point in the body's
        surface (read for wall particles only, in the current particle order): the viscous
        terms then see the fluid velocity at x_m reflected about the surface."""
    def add_fluid_velocity(self, dv: npt.NDArray[np.float64]) -> None:
        """Add the (N, dim) array ``dv`` to the velocities, in the current particle order
        (that of ``arrays()``); its rows for particles other than fluid must be zero. A
        set-up's perturbation in the middle of a run goes through here."""
    def set_max_particles(self, max: int | None = None) -> None:
        """Stop the run with :class:`SimulationError` when inflow births take the particle
        count above ``max``; ``None`` lifts the limit. Raises at once if already above."""
    def state(self) -> dict[str, npt.NDArray[np.generic] | float | int | str]:
        """Everything the next step depends on (particles of every kind with their rates,
        zone membership and velocities, evolving condition values, budgets, wall
        book-keeping, the clock and the next time step), bit for bit; see
        :mod:`throughflow.io.checkpoint`."""
    @staticmethod
    def restore(
        dim: int,
        settings: PhysicsSettings,
        state: dict[str, Any],
        domain: DomainSettings,
        threads: int | None = None,
        zones: list[ZoneSettings] | None = None,
    ) -> Simulation:
        """A simulation rebuilt from :meth:`state` and the settings, domain and zones of the
        case it came from. No rates are re-evaluated, so it takes bitwise the same steps
        as the simulation the state was taken from would have."""
    def arrays(self) -> dict[str, npt.NDArray[np.generic]]:
        """Copies of the particle arrays: x, v, rho, e, p, c, m, h, kind, id, and ``zone``
        (int32: the index in ``zones`` of each zone particle, -1 outside zones)."""
    def wall_particle_forces(self) -> dict[str, npt.NDArray[np.generic]]:
        """The force on each wall particle at the end of the last step: ``id`` (n,) and
        ``pressure``, ``viscous``, ``artificial`` (n, dim), wall particles in index order."""
    def pass_seconds(self) -> dict[str, float]:
        """Wall-clock seconds spent in each pass of the step since construction or restore,
        in step order: reorder, integrate, neighbor_search, zone_conditions, wall_states,
        rates, wall_force, particle_shifting, life_cycle, checks_and_time_step."""
    def diagnostics(self) -> dict[str, float | list[float]]:
        """Global sums: n_particles, mass, momentum (list of dim), kinetic_energy,
        internal_energy, total_energy, over fluid particles; ``domain_mass`` (the mass of
        the fluid particles only), ``zones``, a list of :class:`ZoneDiagnostics` in the
        order of ``zones``, and ``wall_force``: the force the fluid exerted on all wall
        particles at the end of the last step, ``{"pressure", "viscous", "artificial"}``
        each a list of dim (zero without walls), and ``wall_impulse``, its time integral since
        the start in the same layout (differences over an interval give the mean force)."""
