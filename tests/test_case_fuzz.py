"""Fuzzing the case validation (issue 7): malformed cases made from the valid ``cases/*.toml``.

Each generated case is written as a TOML file and must be rejected by ``load_case`` (and by
``case_from_dict`` on the same tables) with one :class:`CaseError` whose message is a single
readable paragraph naming the offending dotted key, and by ``throughflow validate`` with exit
code 2, the same message on stderr and no traceback. What may happen to be valid (extreme
values within the bounds, garbage values, garbled file text, ``--set`` overrides) must either
load (``validate`` exits 0) or be rejected that way.

The runs are derandomized (the same examples every time, no example database), sized to run
in well under a minute on one core. ``pytest -s`` prints how many cases each strategy tried.
"""

import collections
import copy
import re
import tomllib
from pathlib import Path
from typing import Any

import pytest
from case_mutations import (  # the helpers, in tests/case_mutations.py
    _BY_TYPE,
    _TAKES,
    BASES,
    CASE_FILES,
    NAMES,
    ROOT,
    _any_value,
    _names,
    _scalars,
    _text,
    _times,
    _value,
    delete,
    entries,
    fields_for,
    in_range,
    kind_of,
    misspell,
    out_of_range,
    put,
    reachable,
    to_toml,
)
from click.testing import CliRunner
from hypothesis import HealthCheck, assume, example, given, settings
from hypothesis import strategies as st
from throughflow.case import Case, case_from_dict, load_case
from throughflow.case_schema.errors import CaseError
from throughflow.cli import cli
from throughflow.setups import SETUPS

# Cases tried per strategy (a generated case counts once, whichever checks it went through).
COUNTS: collections.Counter[str] = collections.Counter()

FUZZ = settings(max_examples=400, deadline=None, derandomize=True, database=None,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])

# Keys that are optional in the schema but that the case's own checks require where they are
# present in a valid case (the cylinder and the shear wave need viscosity; the nozzle's
# subsonic outlet its pressure ratio, its supersonic inlet its Mach number).
REQUIRED_BY_CHECKS = ("physics.physical_viscosity", "setup.outlet.exit_pressure_ratio",
                      "setup.inlet.mach")


# --- the checks ---------------------------------------------------------------------------

def _one_paragraph(message: str) -> None:
    assert len(message.splitlines()) == 1, f"not one paragraph: {message!r}"
    assert message.endswith((".", "?")), message
    for leak in ("Traceback", 'File "', "errors.pydantic.dev", "validation error for"):
        assert leak not in message, f"{leak!r} in {message!r}"


def _shown(key: str) -> str:
    """A key as the message shows it (line breaks in key names are escaped)."""
    return "".join(f"\\u{ord(c):04x}" if len(f"a{c}b".splitlines()) > 1 else c for c in key)


def _validate_cli(path: Path):
    result = CliRunner().invoke(cli, ["validate", str(path)])
    assert result.exception is None or isinstance(result.exception, SystemExit), (
        f"validate raised {result.exception!r}")
    assert "Traceback (most recent call last)" not in result.output
    assert 'File "' not in result.output
    return result


def rejected(tmp: Path, strategy: str, data: dict[str, Any], keys: tuple[str, ...]) -> None:
    """``data`` is rejected in-process and by the CLI, naming one of ``keys``."""
    COUNTS[strategy] += 1
    path = tmp / "case.toml"
    path.write_text(to_toml(data), encoding="utf-8")
    for load in (lambda: load_case(path), lambda: case_from_dict(data)):
        with pytest.raises(CaseError) as info:  # any other exception fails the test as it is
            load()
        message = str(info.value)
        _one_paragraph(message)
        assert any(_shown(key) in message for key in keys), f"{keys} not named in {message!r}"
    result = _validate_cli(path)
    assert result.exit_code == 2, result.output
    assert result.stderr.startswith("error: ") and result.stdout == ""
    assert any(_shown(key) in result.stderr for key in keys), result.stderr


def loads_or_rejected(tmp: Path, strategy: str, path_or_data: Path | dict[str, Any]) -> bool:
    """Garbage either loads or is rejected cleanly (every problem key named); True if rejected."""
    COUNTS[strategy] += 1
    if isinstance(path_or_data, Path):
        path = path_or_data
    else:
        path = tmp / "case.toml"
        path.write_text(to_toml(path_or_data), encoding="utf-8")
    try:
        case = load_case(path)
    except CaseError as error:
        message = str(error)
        _one_paragraph(message)
        for key in error.keys:
            assert key.startswith("<") or _shown(key) in message, (key, message)
        result = _validate_cli(path)
        assert result.exit_code == 2 and result.stderr.startswith("error: "), result.output
        return True
    assert isinstance(case, Case)
    result = _validate_cli(path)
    assert result.exit_code == 0, result.output
    return False


@pytest.fixture(scope="module")
def tmp(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return tmp_path_factory.mktemp("case_fuzz")


def test_the_writer_round_trips_every_case_file(tmp: Path) -> None:
    for name, data in BASES.items():
        assert tomllib.loads(to_toml(data)) == data, name
        path = tmp / f"{name}.toml"
        path.write_text(to_toml(data), encoding="utf-8")
        load_case(path)


# --- strategies ---------------------------------------------------------------------------

@st.composite
def wrong_types(draw: st.DrawFn) -> tuple[dict, tuple[str, ...]]:
    """A key (present or not) given a value of a type it does not take."""
    name = draw(st.sampled_from(NAMES))
    fields = fields_for(name)
    key = draw(st.sampled_from(sorted(k for k in fields if reachable(name, k))))
    kind = kind_of(fields[key])
    wrong = sorted(set(_BY_TYPE) - _TAKES[kind])
    value = draw(st.sampled_from(wrong).flatmap(_BY_TYPE.__getitem__))
    if kind == "list" and draw(st.booleans()):  # or an array of the wrong things
        value = draw(st.lists(st.one_of(_text, st.booleans(), _times), min_size=1, max_size=3))
    data = copy.deepcopy(BASES[name])
    put(data, key, value)
    return data, (key,)


@st.composite
def missing_keys(draw: st.DrawFn) -> tuple[dict, tuple[str, ...]]:
    """A required key or table (or one the case's checks need) deleted, and maybe one more."""
    name = draw(st.sampled_from(NAMES))
    fields = fields_for(name)
    present = [key for key, _ in entries(BASES[name])]
    required = sorted(k for k in present if (k in fields and fields[k].is_required())
                      or k in REQUIRED_BY_CHECKS)
    key = draw(st.sampled_from(required))
    data = copy.deepcopy(BASES[name])
    delete(data, key)
    others = [k for k, _ in entries(data) if (k not in fields or not fields[k].is_required())
              and not key.startswith(f"{k}.")]
    # (Not with a key only the checks need: deleting setup.inlet.kind can make mach optional.)
    if others and key not in REQUIRED_BY_CHECKS and draw(st.booleans()):
        delete(data, draw(st.sampled_from(others)))
    return data, (key,)


@st.composite
def unknown_keys(draw: st.DrawFn) -> tuple[dict, tuple[str, ...]]:
    """A near miss of a key (or a new name) at the top level or in any table, added beside
    the key or in its place."""
    name = draw(st.sampled_from(NAMES))
    data = copy.deepcopy(BASES[name])
    known = set(fields_for(name))
    tables = [""] + [key for key, value in entries(data) if isinstance(value, dict)]
    table = draw(st.sampled_from(tables))
    here: dict[str, Any] = data
    for part in table.split(".") if table else []:
        here = here[part]
    prefix = f"{table}." if table else ""
    siblings = sorted(k[len(prefix):] for k in known if k.startswith(prefix)
                      and "." not in k[len(prefix):])
    present = [k for k in here if k in siblings]
    if present and draw(st.integers(0, 3)):
        original = draw(st.sampled_from(present))
        new = draw(misspell(original))
        value = copy.deepcopy(here[original])
        if draw(st.booleans()):
            del here[original]  # renamed: a misspelt key is also a missing one
    else:
        new, value = draw(_names), draw(_scalars)
    assume(new not in siblings and new not in here)
    here[new] = value
    return data, (f"{prefix}{new}",)


@st.composite
def out_of_range_values(draw: st.DrawFn) -> tuple[dict, tuple[str, ...]]:
    """A value of the right type outside the key's bounds or choices: negative or zero
    spacings, smoothing ratios and times, absurd Mach numbers (<= 0, huge, nan, inf), integers
    beyond 64 bits, misspelt choices..."""
    name = draw(st.sampled_from(NAMES))
    fields = fields_for(name)
    keys = sorted(k for k in fields if reachable(name, k) and out_of_range(fields[k]) is not None)
    # The keys the issue names come up more often.
    focus = [k for k in keys if k.rsplit(".", 1)[-1] in ("spacing_ratio", "mach", "end",
                                                         "output_interval", "smoothing_ratio")]
    key = draw(st.sampled_from(focus) if focus and draw(st.booleans()) else st.sampled_from(keys))
    data = copy.deepcopy(BASES[name])
    put(data, key, draw(out_of_range(fields[key])))
    return data, (key,)


def _with(name: str, changes: dict[str, Any]) -> dict[str, Any]:
    data = copy.deepcopy(BASES[name])
    for key, value in changes.items():
        put(data, key, value)
    return data


def _case_named(kind: str) -> st.SearchStrategy[str]:
    return st.sampled_from([n for n in NAMES if BASES[n]["setup"]["kind"] == kind])


_positive = st.floats(min_value=1e-6, max_value=1e6)


@st.composite
def cross_table_mistakes(draw: st.DrawFn) -> tuple[dict, tuple[str, ...]]:
    """Mistakes only a check across keys catches: zones and geometry, times, the set-ups'
    own rules."""
    which = draw(st.integers(0, 13))
    name = draw(st.sampled_from(NAMES))
    if which == 0:  # an output interval longer than the run
        end = draw(_positive)
        factor = draw(st.floats(min_value=1.0, max_value=1e6, exclude_min=True))
        return _with(name, {"time.end": end, "time.output_interval": end * factor}), (
            "time.output_interval",)
    if which == 1:  # so many outputs that listing them would not end
        end = draw(st.floats(min_value=1.0, max_value=1e308))
        interval = end / draw(st.floats(min_value=2e6, max_value=1e300))
        assume(interval > 0)
        return _with(name, {"time.end": end, "time.output_interval": interval}), (
            "time.output_interval",)
    if which == 2:  # the smallest step not below the largest
        dt_max = draw(_positive)
        dt_min = dt_max * draw(st.floats(min_value=1.0, max_value=1e6))
        return _with(name, {"time_step.dt_min": dt_min, "time_step.dt_max": dt_max}), (
            "time_step.dt_min",)
    if which == 3:  # a dimension the set-up does not have
        dims = SETUPS[BASES[name]["setup"]["kind"]].dimensions
        assume(len(dims) < 3)
        dim = draw(st.sampled_from([d for d in (1, 2, 3) if d not in dims]))
        return _with(name, {"case.dimension": dim}), ("case.dimension",)
    if which in (4, 5):
        name = draw(_case_named("cylinder"))
        setup = BASES[name]["setup"]
        dx, ratio = setup.get("spacing_ratio", 0.11), setup.get("smoothing_ratio", 2.0)
        ring = 0.5 + 10 * dx  # the rings round the body and their blend band, in D
        if which == 4:  # a boundary inside the ring region and the kernel support
            key, scale = draw(st.sampled_from(
                [("setup.inflow_x", -1.0), ("setup.outflow_x", 1.0), ("setup.width", 2.0)]))
            fraction = draw(st.floats(min_value=1e-300, max_value=1.0, exclude_max=True))
            return _with(name, {key: scale * (ring + 2 * ratio * dx) * fraction}), (key,)
        # a smoothing ratio whose kernel support reaches the nearest boundary
        nearest = min(-setup.get("inflow_x", -5.0), setup.get("outflow_x", 10.0),
                      0.5 * setup.get("width", 8.0))
        least = (nearest - ring) / (2 * dx)
        ratio = draw(st.floats(min_value=1.01 * least, max_value=1e300))
        return _with(name, {"setup.smoothing_ratio": ratio}), (
            "setup.inflow_x", "setup.outflow_x", "setup.width")
    if which == 6:  # a cylinder boundary on the wrong side
        name = draw(_case_named("cylinder"))
        key, sign = draw(st.sampled_from([("setup.inflow_x", 1.0), ("setup.outflow_x", -1.0)]))
        return _with(name, {key: sign * draw(st.floats(min_value=0.0, max_value=1e300))}), (key,)
    if which == 7:  # a spacing that does not divide the pipe into whole cells
        name = draw(st.sampled_from([n for n in NAMES
                                     if BASES[n]["setup"]["kind"] in ("pulse_1d", "nozzle")]))
        cells = draw(st.integers(10, 1000)) + draw(st.floats(min_value=0.05, max_value=0.95))
        return _with(name, {"setup.spacing_ratio": 1.0 / cells}), ("setup.spacing_ratio",)
    if which == 8:  # a spacing so small that the number of cells overflows
        name = draw(st.sampled_from([n for n in NAMES if "spacing_ratio" in BASES[n]["setup"]]))
        spacing = draw(st.floats(min_value=5e-324, max_value=5e-309))
        return _with(name, {"setup.spacing_ratio": spacing}), ("setup.spacing_ratio",)
    if which == 9:  # a pulse that does not fit in the pipe [0, 1] (half-width 0.1)
        name = draw(st.sampled_from([n for n in NAMES if BASES[n]["setup"]["kind"] == "pulse_1d"]))
        centre = draw(st.one_of(st.floats(min_value=-1e6, max_value=0.09),
                                st.floats(min_value=0.91, max_value=1e6)))
        return _with(name, {"setup.length": 1.0, "setup.pulse.depth": 0.2,
                            "setup.pulse.width": 0.1, "setup.pulse.centre": centre}), (
            "setup.pulse.centre",)
    if which == 10:  # the left region of the shock tube not inside the domain
        edges = sorted(draw(st.lists(st.floats(-1e6, 1e6), min_size=4, max_size=4)))
        order = draw(st.permutations(range(4)))
        keys = ("setup.x_lo", "setup.left_lo", "setup.left_hi", "setup.x_hi")
        values = {k: edges[i] for k, i in zip(keys, order, strict=True)}
        assume(not all(a < b for a, b in zip([values[k] for k in keys],
                                             [values[k] for k in keys[1:]], strict=False)))
        return _with(draw(_case_named("shock_tube")), values), ("setup.left_lo",)
    if which == 11:  # a nozzle whose throat is not the smallest area
        name = draw(_case_named("nozzle"))
        inlet, outlet = draw(_positive), draw(_positive)
        throat = min(inlet, outlet) * draw(st.floats(min_value=1.0, max_value=1e3,
                                                     exclude_min=True))
        return _with(name, {"setup.area.inlet": inlet, "setup.area.outlet": outlet,
                            "setup.area.throat": throat}), ("setup.area.throat",)
    if which == 12:  # a nozzle initial guess at exactly sonic, or on the wrong branch
        name = draw(_case_named("nozzle"))
        supersonic = BASES[name]["setup"]["inlet"]["kind"] == "supersonic"
        mach = draw(st.one_of(st.just(1.0), st.floats(min_value=1e-3, max_value=0.999)
                              if supersonic else st.floats(min_value=1.001, max_value=1e3)))
        return _with(name, {"setup.initial.throat_mach": mach}), ("setup.initial.throat_mach",)
    # a periodic box velocity with the wrong number of components
    name = draw(_case_named("periodic_box"))
    dim = BASES[name]["case"]["dimension"]
    velocity = draw(st.lists(st.floats(-1.0, 1.0), max_size=4).filter(lambda v: len(v) != dim))
    return _with(name, {"setup.velocity": velocity}), ("setup.velocity",)


@st.composite
def extreme_values(draw: st.DrawFn) -> dict:
    """Numbers each within its key's bounds, but extreme, in one to three keys at once."""
    name = draw(st.sampled_from(NAMES))
    fields = fields_for(name)
    keys = sorted(k for k in fields if reachable(name, k) and in_range(fields[k]) is not None)
    data = copy.deepcopy(BASES[name])
    for key in draw(st.lists(st.sampled_from(keys), min_size=1, max_size=3, unique=True)):
        put(data, key, draw(in_range(fields[key])))
    return data


@st.composite
def garbage(draw: st.DrawFn) -> dict:
    """Any TOML value at any key, present or new, in one to three places."""
    name = draw(st.sampled_from(NAMES))
    data = copy.deepcopy(BASES[name])
    for _ in range(draw(st.integers(1, 3))):
        keys = [key for key, _ in entries(data)]
        key = draw(st.sampled_from(keys))
        if draw(st.integers(0, 3)) == 0 and isinstance(_lookup(data, key), dict):
            key = f"{key}.{draw(_names)}"
        put(data, key, draw(_any_value))
    return data


def _lookup(data: dict[str, Any], dotted: str) -> Any:
    for part in dotted.split("."):
        data = data[part]
    return data


_tokens = st.sampled_from(['"', "'", "[", "]", "{", "}", "=", ",", ".", "e", "+", "-", "_", "0x",
                           "1", "9" * 25, "inf", "nan", "true", "1979-05-27", "T07:32:00", "\\",
                           "\n", " ", "#", "é", "\U0001f600"])


@st.composite
def garbled_text(draw: st.DrawFn) -> bytes:
    """A case file with a value's text replaced by junk, or bytes (maybe not UTF-8) spliced in."""
    text = CASE_FILES[draw(st.integers(0, len(CASE_FILES) - 1))].read_text()
    lines = text.splitlines()
    assignments = [i for i, line in enumerate(lines) if re.match(r"\s*[\w.]+\s*=", line)]
    if draw(st.booleans()):
        i = draw(st.sampled_from(assignments))
        junk = "".join(draw(st.lists(st.one_of(_tokens, _text), min_size=1, max_size=6)))
        lines[i] = lines[i].split("=", 1)[0] + "= " + junk
        return ("\n".join(lines) + "\n").encode()
    raw = text.encode()
    at = draw(st.integers(0, len(raw)))
    return raw[:at] + draw(st.binary(min_size=1, max_size=8)) + raw[at:]


@st.composite
def overrides(draw: st.DrawFn) -> tuple[str, str]:
    """A case file and one ``--set key=value``: a real, misspelt or made-up key, and a TOML
    literal or junk."""
    name = draw(st.sampled_from(NAMES))
    real = draw(st.sampled_from(sorted(fields_for(name))))
    key = draw(st.one_of(st.just(real), misspell(real), _names,
                         st.lists(_names, min_size=2, max_size=3).map(".".join)))
    value = draw(st.one_of(_any_value.map(_value),
                           st.lists(st.one_of(_tokens, _text), max_size=4).map("".join)))
    return name, f"{key}={value}"


# --- the properties -----------------------------------------------------------------------

@FUZZ
@given(generated=wrong_types())
@example(generated=(_with("sod", {"case.dimension": True}), ("case.dimension",)))
@example(generated=(_with("sod", {"case.dimension": 1.0}), ("case.dimension",)))
@example(generated=(_with("sod", {"setup.kind": [1, 2]}), ("setup.kind",)))
def test_wrong_types_are_rejected(tmp: Path, generated: tuple[dict, tuple[str, ...]]) -> None:
    rejected(tmp, "wrong type", *generated)


@FUZZ
@given(generated=missing_keys())
def test_missing_keys_and_tables_are_rejected(tmp: Path, generated: tuple) -> None:
    rejected(tmp, "missing key", *generated)


@FUZZ
@given(generated=unknown_keys())
@example(generated=(_with("sod", {"time.a": {"b": 1.0}}), ("time.a",)))
@example(generated=(_with("sod", {"time.a\nb": 1.0}), ("time.a\nb",)))
def test_unknown_and_misspelt_keys_are_rejected(tmp: Path, generated: tuple) -> None:
    rejected(tmp, "unknown key", *generated)


@FUZZ
@given(generated=out_of_range_values())
@example(generated=(_with("sod", {"run.threads": 2**64}), ("run.threads",)))
@example(generated=(_with("sod", {"time.end": -(10**30)}), ("time.end",)))
def test_out_of_range_values_are_rejected(tmp: Path, generated: tuple) -> None:
    rejected(tmp, "out of range", *generated)


@FUZZ
@given(generated=cross_table_mistakes())
@example(generated=(_with("pulse_prescribed", {"setup.spacing_ratio": 5e-324}),
                    ("setup.spacing_ratio",)))
@example(generated=(_with("nozzle_subsonic", {"setup.spacing_ratio": 5e-324}),
                    ("setup.spacing_ratio",)))
@example(generated=(_with("sod", {"time.end": 1e308, "time.output_interval": 1e-300}),
                    ("time.output_interval",)))
@example(generated=(_with("sod", {"time.end": 1e9, "time.output_interval": 1e-3}),
                    ("time.output_interval",)))
@example(generated=(_with("nozzle_subsonic", {"setup.area.inlet": 1e30}), ("setup.area.inlet",)))
@example(generated=(_with("nozzle_supersonic", {"gas.gamma": 1.7e308}), ("gas.gamma",)))
def test_cross_table_mistakes_are_rejected(tmp: Path, generated: tuple) -> None:
    rejected(tmp, "cross-table", *generated)


@FUZZ
@given(data=extreme_values())
def test_extreme_values_in_range_load_or_are_rejected_cleanly(tmp: Path, data: dict) -> None:
    if loads_or_rejected(tmp, "extreme in range", data):
        COUNTS["extreme in range (rejected)"] += 1


@FUZZ
@given(data=garbage())
@example(data=_with("sod", {"setup.kind": "x\ny", "case.name": "a\u2028b"}))
def test_garbage_values_load_or_are_rejected_cleanly(tmp: Path, data: dict) -> None:
    if loads_or_rejected(tmp, "garbage", data):
        COUNTS["garbage (rejected)"] += 1


@FUZZ
@given(raw=garbled_text())
@example(raw=b"[case]\nname = \"x\"\n\xff\xfe = 1\n")
@example(raw=b"[run]\nthreads = " + b"1" * 5000 + b"\n")
def test_garbled_files_load_or_are_rejected_cleanly(tmp: Path, raw: bytes) -> None:
    path = tmp / "garbled.toml"
    path.write_bytes(raw)
    if loads_or_rejected(tmp, "garbled text", path):
        COUNTS["garbled text (rejected)"] += 1


@FUZZ
@given(generated=overrides())
@example(generated=("sod", "run.threads=" + "1" * 5000))
@example(generated=("sod", "run.threads=-99999999999999999999"))
def test_overrides_load_or_are_rejected_cleanly(generated: tuple[str, str]) -> None:
    name, override = generated
    COUNTS["--set override"] += 1
    try:
        case_from_dict(BASES[name], [override])
    except CaseError as error:
        _one_paragraph(str(error))
        valid = False
    else:
        valid = True
    result = CliRunner().invoke(cli, ["validate", str(ROOT / "cases" / f"{name}.toml"),
                                      "--set", override])
    assert result.exception is None or isinstance(result.exception, SystemExit), (
        f"validate raised {result.exception!r}")
    assert "Traceback (most recent call last)" not in result.output
    assert result.exit_code == (0 if valid else 2), result.output
    if not valid:
        COUNTS["--set override (rejected)"] += 1
        assert result.stderr.startswith("error: ")
        assert len(result.stderr.splitlines()) == 1, result.stderr


def test_zz_report_the_number_of_cases_tried() -> None:
    """Runs last (file order): the counts of the strategies above (shown with ``pytest -s``)."""
    tried = sum(v for k, v in COUNTS.items() if "(rejected)" not in k)
    print(f"\ncase fuzz: {tried} generated cases tried: "
          + ", ".join(f"{k} {v}" for k, v in sorted(COUNTS.items())))
