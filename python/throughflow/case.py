"""The typed case: TOML file -> overrides -> schema -> cross-table checks -> :class:`Case`.

Every way a case can be wrong ends in one :class:`CaseError` whose message names the dotted
key and says the fix; nothing invalid reaches the solver.
"""

import functools
import json
import math
import operator
import tomllib
from collections.abc import Iterator, Mapping, Sequence
from pathlib import Path
from typing import Annotated, Any

import numpy as np
from pydantic import BaseModel, Field, ValidationError
from pydantic.fields import FieldInfo

from throughflow.case_schema.base import CaseModel
from throughflow.case_schema.errors import (
    CaseError,
    Problem,
    fix_for,
    problems_from_validation_error,
)
from throughflow.case_schema.keys import close_keys, model_keys, toml_literal
from throughflow.case_schema.overrides import apply_overrides
from throughflow.case_schema.sections import (
    CaseInfo,
    GasSettings,
    OutputSettings,
    PhysicsSettings,
    RunSettings,
    TimeSettings,
    TimeStepSettings,
)
from throughflow.setups import SETUPS, Setup

__all__ = ["Case", "CaseError", "Problem", "case_from_dict", "case_keys", "load_case"]

# The most outputs a case may ask for: output_times lists them all, so a time.end of 1e9 at an
# output_interval of 1e-3 would hang ``validate`` before the run ever started.
MAX_OUTPUTS = 1_000_000
# TOML integers are 64-bit; tomllib reads longer ones, which the core cannot take.
_TOML_INT_RANGE = (-(2**63), 2**63 - 1)

# The [setup] table is one of the registered set-ups' params models, chosen by its `kind`.
SetupParams = Annotated[
    functools.reduce(operator.or_, (setup.params for setup in SETUPS.values())),
    Field(discriminator="kind"),
]


class Case(CaseModel):
    """A validated case file with every default filled in."""

    case: CaseInfo
    time: TimeSettings
    gas: GasSettings = Field(default_factory=GasSettings)
    physics: PhysicsSettings = Field(default_factory=PhysicsSettings)
    time_step: TimeStepSettings = Field(default_factory=TimeStepSettings)
    setup: SetupParams
    output: OutputSettings = Field(default_factory=OutputSettings)
    run: RunSettings = Field(default_factory=RunSettings)

    @property
    def setup_spec(self) -> Setup:
        """The registry entry (generator and analysis) of this case's set-up kind."""
        return SETUPS[self.setup.kind]

    def to_dict(self) -> dict[str, Any]:
        """The resolved case as plain tables (what ``case.json`` holds; loads back as is)."""
        return self.model_dump(mode="python")


def case_keys(setup_kind: str | None = None) -> dict[str, FieldInfo]:
    """Every dotted key a case may hold -> its field; ``setup.*`` keys for ``setup_kind``
    (all set-ups' keys when the kind is unknown, so "did you mean" still has candidates)."""
    keys = {key: info for key, info in model_keys(Case).items() if key != "setup"}
    keys["setup"] = Case.model_fields["setup"]
    kinds = [setup_kind] if setup_kind in SETUPS else list(SETUPS)
    for kind in kinds:
        keys.update(model_keys(SETUPS[kind].params, "setup."))
    return keys


def _cross_checks(case: Case) -> list[Problem]:
    """Checks that involve more than one key, after each key passed on its own."""
    problems = []
    if case.time.output_interval > case.time.end:
        problems.append(Problem(
            "time.output_interval",
            f"time.output_interval = {case.time.output_interval:g} is longer than time.end = "
            f"{case.time.end:g}: set time.output_interval <= {case.time.end:g}, e.g. "
            f"{case.time.end / 10:g} for ten outputs"))
    elif case.time.end / case.time.output_interval > MAX_OUTPUTS:
        problems.append(Problem(
            "time.output_interval",
            f"time.output_interval = {case.time.output_interval:g} gives "
            f"{case.time.end / case.time.output_interval:.3g} outputs up to time.end = "
            f"{case.time.end:g}, more than the {MAX_OUTPUTS:,} a case may write: set "
            f"time.output_interval >= {case.time.end / MAX_OUTPUTS:.3g}, e.g. "
            f"{case.time.end / 100:g} for a hundred outputs"))
    if case.physics.heat_conduction and not case.physics.physical_viscosity:
        problems.append(Problem(
            "physics.heat_conduction",
            "physics.heat_conduction sets the conductivity from the viscosity (gamma mu / "
            "Pr), but there is no [physics.physical_viscosity]: add one with its mu, or "
            "remove [physics.heat_conduction]"))
    if (case.physics.wall_density in ("fluid_shepard", "fluid_linear")
            and not case.physics.wall_contact):
        problems.append(Problem(
            "physics.wall_density",
            f'physics.wall_density = "{case.physics.wall_density}" gives the wall the '
            "fluid's own density, which pushes back on no approaching particle, but there is no "
            "[physics.wall_contact] to keep the fluid out of the walls: add one (the cylinder "
            'cases use strength = 4.0, range = 0.9), or use "kernel_sum"'))
    if (case.physics.wall_proximity > 0.0
            and case.physics.wall_density not in ("fluid_shepard", "fluid_linear")):
        problems.append(Problem(
            "physics.wall_proximity",
            f"physics.wall_proximity = {case.physics.wall_proximity:g} adds to a wall density "
            f'taken from the fluid\'s, but physics.wall_density = "{case.physics.wall_density}": '
            'set physics.wall_density = "fluid_shepard" (or "fluid_linear"), or remove '
            "physics.wall_proximity"))
    if (case.physics.wall_normal_velocity == "kept"
            and getattr(case.setup, "wall_velocity", None) != "mirror"):
        problems.append(Problem(
            "physics.wall_normal_velocity",
            'physics.wall_normal_velocity = "kept" keeps the normal part of the fluid '
            "velocity at the wall particles' mirror points, which only the cylinder set-up "
            'gives, with setup.wall_velocity = "mirror": set that, or remove '
            "physics.wall_normal_velocity"))
    if case.time_step.dt_min >= case.time_step.dt_max:
        problems.append(Problem(
            "time_step.dt_min",
            f"time_step.dt_min = {case.time_step.dt_min:g} is not below time_step.dt_max = "
            f"{case.time_step.dt_max:g}: lower dt_min (e.g. 1e-12) or raise dt_max"))
    setup = case.setup_spec
    spacing = getattr(case.setup, "spacing_ratio", None)
    if isinstance(spacing, float) and not math.isfinite(1.0 / spacing):
        # Before the set-up's checks, which count the cells and would fail on inf.
        info = type(case.setup).model_fields["spacing_ratio"]
        problems.append(Problem(
            "setup.spacing_ratio",
            f"setup.spacing_ratio = {spacing:g} is so small that 1 / setup.spacing_ratio "
            f"overflows (no lattice has that many cells): {fix_for('setup.spacing_ratio', info)}"))
    elif case.case.dimension not in setup.dimensions:
        allowed = " or ".join(str(d) for d in setup.dimensions)
        problems.append(Problem(
            "case.dimension",
            f'case.dimension = {case.case.dimension} does not fit setup.kind = '
            f'"{case.setup.kind}", which is {"/".join(f"{d}D" for d in setup.dimensions)}: '
            f"set case.dimension = {allowed}"))
    else:
        problems.extend(_setup_problems(case))
    return problems


def _setup_problems(case: Case) -> list[Problem]:
    """The set-up's own checks. Values that are in range one by one can still break their
    arithmetic (a nozzle inlet of 1e30 rounds the throat area to zero): that failure is a
    problem with the key whose value, put back to its default, makes the case pass them."""
    try:
        with np.errstate(over="raise", divide="raise", invalid="raise"):
            return case.setup_spec.check(case)
    except ArithmeticError as error:  # FloatingPointError (numpy), ZeroDivisionError, ...
        failure = str(error) or type(error).__name__
    kind = case.setup.kind
    problems = []
    for path, value, info in _numeric_leaves(case):
        reset = None if info.is_required() else info.get_default(call_default_factory=True)
        if reset is None and info.examples:  # required, or absent by default
            reset = info.examples[0]
        if reset is None or reset == value:
            continue
        try:
            with np.errstate(over="raise", divide="raise", invalid="raise"):
                if case.setup_spec.check(_with_value(case, path, reset)):
                    continue  # still wrong (e.g. a required value taken away): not this key
        except ArithmeticError:
            continue
        key = ".".join(path)
        problems.append(Problem(key, f"{key} = {toml_literal(value)} is too extreme for the "
                                     f'arithmetic of setup.kind = "{kind}" ({failure}): '
                                     f"{fix_for(key, info)}"))
    return problems or [Problem("setup", f'the values of this case break the arithmetic of '
                                         f'setup.kind = "{kind}" ({failure}): bring the extreme '
                                         f"ones nearer those of the cases in cases/")]


def _numeric_leaves(model: BaseModel, prefix: tuple[str, ...] = ()) -> Iterator[tuple]:
    """(path, value, field) of every number in a validated case."""
    for name, info in type(model).model_fields.items():
        value = getattr(model, name)
        if isinstance(value, BaseModel):
            yield from _numeric_leaves(value, (*prefix, name))
        elif isinstance(value, int | float) and not isinstance(value, bool):
            yield (*prefix, name), value, info


def _with_value(model: BaseModel, path: Sequence[str], value: Any) -> Any:
    """A copy of the frozen ``model`` with the key at ``path`` set (no validation)."""
    head, *rest = path
    new = _with_value(getattr(model, head), rest, value) if rest else value
    return model.model_copy(update={head: new})


def _integer_problems(
    value: Any, key: str, fields: Mapping[str, FieldInfo], override_keys: Sequence[str]
) -> list[Problem]:
    """Integers outside TOML's 64-bit range, which tomllib and ``--set`` let through."""
    if isinstance(value, Mapping):
        return [problem for name, item in value.items() for problem in
                _integer_problems(item, f"{key}.{name}".lstrip("."), fields, override_keys)]
    if isinstance(value, list):
        return [problem for i, item in enumerate(value)
                for problem in _integer_problems(item, f"{key}[{i}]", fields, override_keys)]
    low, high = _TOML_INT_RANGE
    if isinstance(value, int) and not isinstance(value, bool) and not low <= value <= high:
        name = key.split("[")[0]
        origin = " (from --set)" if name in override_keys else ""
        fix = fix_for(name, fields.get(name))
        return [Problem(key, f"{key} = {toml_literal(value)}{origin} is outside the range of a "
                             f"TOML integer (-2^63 to 2^63 - 1): {fix}")]
    return []


def _check_override_keys(data: Mapping[str, Any], override_keys: Sequence[str]) -> None:
    """An override must name a key the schema knows; found before validation so the message
    names the key typed, not the first unknown table on its path."""
    setup = data.get("setup")
    kind = setup.get("kind") if isinstance(setup, Mapping) else None
    known = case_keys(kind if isinstance(kind, str) else None)
    problems = []
    for key in override_keys:
        if key in known:
            continue
        near = close_keys(key, known, limit=1)
        hint = f"did you mean '{near[0]}'?" if near else "see docs/cases.md for the keys"
        problems.append(Problem(key, f"unknown key '{key}': {hint}"))
    if problems:
        raise CaseError(problems, source="--set")


def case_from_dict(
    data: Mapping[str, Any], overrides: Sequence[str] = (), source: str = "case"
) -> Case:
    """Validate raw tables (as read from TOML) after applying ``--set`` overrides."""
    data, override_keys = apply_overrides(dict(data), overrides)
    _check_override_keys(data, override_keys)
    setup = data.get("setup")
    kind = setup.get("kind") if isinstance(setup, Mapping) else None
    fields = case_keys(kind if isinstance(kind, str) else None)
    problems = _integer_problems(data, "", fields, override_keys)
    if problems:
        raise CaseError(problems, source)
    try:
        case = Case.model_validate(data)
    except ValidationError as error:
        raise CaseError(
            problems_from_validation_error(error, fields, SETUPS, override_keys), source
        ) from None
    problems = _cross_checks(case)
    if problems:
        raise CaseError(problems, source)
    return case


def load_case(path: str | Path, overrides: Sequence[str] = ()) -> Case:
    """Read and validate a case file; raises :class:`CaseError` with the fix. A ``.json``
    file is a run folder's resolved case (``case.json``, overrides included), which
    ``throughflow run DIR/case.json --restart DIR`` continues without repeating them."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as error:
        raise CaseError([Problem("<file>", f"cannot read the case file ({error.strerror}): "
                                           f"check the path {str(path)!r}")], str(path)) from None
    except UnicodeDecodeError as error:
        byte = error.object[error.start]
        raise CaseError([Problem("<file>", f"is not UTF-8 text (byte {byte:#04x} at offset "
                                           f"{error.start}): save the file as UTF-8, as TOML "
                                           f"requires")], str(path)) from None
    if path.suffix == ".json":
        try:
            data = json.loads(text)
        except ValueError as error:
            raise CaseError([Problem("<file>", f"is not valid JSON ({error}): a .json case is "
                                               f"the case.json a run writes; give the TOML "
                                               f"case file instead")], str(path)) from None
        if not isinstance(data, dict):
            raise CaseError([Problem("<file>", "holds no tables: a .json case is the "
                                               "case.json a run writes")], str(path))
        return case_from_dict(data, overrides, source=str(path))
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as error:
        raise CaseError([Problem("<file>", f"is not valid TOML ({error}): fix the syntax there, "
                                           f"e.g. strings need double quotes")],
                        str(path)) from None
    except ValueError:  # an integer of over 4300 digits, which Python refuses to read
        raise CaseError([Problem("<file>", "holds an integer too long to read: TOML integers "
                                           "are 64-bit (-2^63 to 2^63 - 1), write a shorter one")],
                        str(path)) from None
    return case_from_dict(data, overrides, source=str(path))
