"""Helpers of the case-file fuzzing (``test_case_fuzz.py``): a TOML writer (tomli_w is not a
dependency), dotted-key access to case tables, the schema's fields per set-up, and value
strategies per field type (wrong types, out of range, in-range extremes)."""

import datetime
import json
import math
import re
import tomllib
import types
import typing
from collections.abc import Iterator
from pathlib import Path
from typing import Any

from hypothesis import strategies as st
from pydantic import BaseModel
from pydantic.fields import FieldInfo
from throughflow.case import case_keys

ROOT = Path(__file__).resolve().parents[1]
CASE_FILES = sorted((ROOT / "cases").glob("*.toml"))
BASES: dict[str, dict[str, Any]] = {p.stem: tomllib.loads(p.read_text()) for p in CASE_FILES}
NAMES = sorted(BASES)
# --- writing TOML (tomli_w is not a dependency) -------------------------------------------

_BARE = re.compile(r"[A-Za-z0-9_-]+")


def _string(text: str) -> str:
    # JSON escapes are TOML escapes, except that TOML needs DEL escaped too.
    return json.dumps(text, ensure_ascii=False).replace("\x7f", "\\u007f")


def _key(key: str) -> str:
    return key if _BARE.fullmatch(key) else _string(key)


def _value(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if math.isnan(value):
            return "nan"
        if math.isinf(value):
            return "inf" if value > 0 else "-inf"
        return repr(value)
    if isinstance(value, str):
        return _string(value)
    if isinstance(value, datetime.datetime | datetime.date | datetime.time):
        return value.isoformat()
    if isinstance(value, list):
        return "[" + ", ".join(_value(item) for item in value) + "]"
    if isinstance(value, dict):
        return "{" + ", ".join(f"{_key(k)} = {_value(v)}" for k, v in value.items()) + "}"
    raise TypeError(f"no TOML for {value!r}")


def to_toml(data: dict[str, Any]) -> str:
    """Tables as [sections] (values first, so none lands in the next table); lists inline."""
    lines: list[str] = []

    def table(tab: dict[str, Any], path: list[str]) -> None:
        if path:
            lines.append("[" + ".".join(_key(part) for part in path) + "]")
        lines.extend(f"{_key(k)} = {_value(v)}" for k, v in tab.items() if not isinstance(v, dict))
        for k, v in tab.items():
            if isinstance(v, dict):
                table(v, [*path, k])

    table(data, [])
    return "\n".join(lines) + "\n"


# --- dotted keys of raw tables ------------------------------------------------------------

def entries(data: dict[str, Any], prefix: str = "") -> Iterator[tuple[str, Any]]:
    """Every dotted key of the raw tables (tables and values) with what it holds."""
    for key, value in data.items():
        dotted = f"{prefix}{key}"
        yield dotted, value
        if isinstance(value, dict):
            yield from entries(value, f"{dotted}.")


def put(data: dict[str, Any], dotted: str, value: Any) -> None:
    *tables, last = dotted.split(".")
    for part in tables:
        data = data.setdefault(part, {})
    data[last] = value


def delete(data: dict[str, Any], dotted: str) -> None:
    *tables, last = dotted.split(".")
    for part in tables:
        data = data[part]
    del data[last]


def fields_for(name: str) -> dict[str, FieldInfo]:
    return case_keys(BASES[name]["setup"]["kind"])


def reachable(name: str, key: str) -> bool:
    """Whether ``key`` can be set in the case: every table above it is a table there or
    absent (then created)."""
    table: Any = BASES[name]
    for part in key.split(".")[:-1]:
        table = table.get(part, {})
        if not isinstance(table, dict):
            return False
    return True


def _members(annotation: Any) -> list[Any]:
    if typing.get_origin(annotation) in (typing.Union, types.UnionType):
        return [a for a in typing.get_args(annotation) if a is not type(None)]
    return [annotation]


def kind_of(info: FieldInfo) -> str:
    """float, int, bool, str, choice, list or table: what the schema wants at a key."""
    members = _members(info.annotation)
    first = members[0]
    if all(isinstance(m, type) and issubclass(m, BaseModel) for m in members):
        return "table"
    if typing.get_origin(first) is typing.Literal:
        return "choice"
    if typing.get_origin(first) is list:
        return "list"
    return {float: "float", int: "int", bool: "bool", str: "str"}[first]


# --- values -------------------------------------------------------------------------------

_text = st.text(st.characters(exclude_categories=("Cs", "Cc", "Zl", "Zp")), max_size=12)
_names = st.text(st.characters(exclude_categories=("Cs", "Cc", "Zl", "Zp"), exclude_characters="."),
                 min_size=1, max_size=12)
_floats = st.floats(allow_nan=True, allow_infinity=True)
_ints = st.integers(-(2**63), 2**63 - 1)
_times = st.one_of(st.datetimes(), st.dates(), st.times())
_scalars = st.one_of(_floats, _ints, st.booleans(), _text, _times)
_any_value = st.recursive(_scalars, lambda inner: st.one_of(
    st.lists(inner, max_size=3), st.dictionaries(_names, inner, max_size=3)), max_leaves=6)

# A TOML value of each type; a wrong type for a key is any type the key does not take (a
# float key takes integers too: strict pydantic reads 1 as 1.0).
_BY_TYPE = {
    "float": _floats, "int": _ints, "bool": st.booleans(), "str": _text, "time": _times,
    "list": st.lists(_scalars, max_size=3), "table": st.dictionaries(_names, _scalars, max_size=2),
}
_TAKES = {"float": {"float", "int"}, "int": {"int"}, "bool": {"bool"}, "str": {"str"},
          "choice": set(), "list": {"list"}, "table": {"table"}}


def misspell(word: str) -> st.SearchStrategy[str]:
    """Near misses of ``word``: a letter dropped, added, changed or swapped, a case change, a
    plural, a dash for the underscore."""
    letters = "abcdefghijklmnopqrstuvwxyz_"

    @st.composite
    def one(draw: st.DrawFn) -> str:
        i = draw(st.integers(0, max(len(word) - 1, 0)))
        letter = draw(st.sampled_from(letters))
        edits = [word[:i] + word[i + 1:], word[:i] + letter + word[i:],
                 word[:i] + letter + word[i + 1:], word.upper(), word.capitalize(), word + "s",
                 word.replace("_", "-"), word.replace("_", "")]
        if len(word) > 1:
            j = min(i, len(word) - 2)
            edits.append(word[:j] + word[j + 1] + word[j] + word[j + 2:])
        return draw(st.sampled_from(edits))

    return one().filter(lambda w: w and w != word)


def bounds(info: FieldInfo) -> dict[str, Any]:
    found: dict[str, Any] = {"inf_ok": False}
    for item in info.metadata:
        for name in ("gt", "ge", "lt", "le", "min_length"):
            if getattr(item, name, None) is not None:
                found[name] = getattr(item, name)
        if getattr(item, "allow_inf_nan", None):
            found["inf_ok"] = True
    return found


def out_of_range(info: FieldInfo) -> st.SearchStrategy[Any] | None:
    """Values of the right type that the key's bounds or choices exclude (None: none)."""
    kind, b = kind_of(info), bounds(info)
    options: list[st.SearchStrategy[Any]] = []
    if kind == "float":
        options.append(st.just(math.nan))
        if not b["inf_ok"]:
            options.append(st.sampled_from([math.inf, -math.inf]))
        if "gt" in b:
            options += [st.floats(max_value=b["gt"]), st.integers(max_value=math.floor(b["gt"]))]
        if "ge" in b:
            options.append(st.floats(max_value=b["ge"], exclude_max=True))
        if "lt" in b:
            options += [st.floats(min_value=b["lt"]), st.integers(min_value=math.ceil(b["lt"]))]
        if "le" in b:
            options.append(st.floats(min_value=b["le"], exclude_min=True))
    elif kind == "int":
        too_big = st.integers(min_value=2**63, max_value=2**200)  # outside TOML's 64 bits
        options += [too_big, too_big.map(lambda n: -n)]
        if "ge" in b:
            options.append(st.integers(-(2**63), b["ge"] - 1))
        if "gt" in b:
            options.append(st.integers(-(2**63), b["gt"]))
    elif kind == "choice":
        choices = typing.get_args(_members(info.annotation)[0])
        if all(isinstance(c, str) for c in choices):
            options.append(st.sampled_from(choices).flatmap(misspell)
                           .filter(lambda t: t not in choices))
            options.append(_text.filter(lambda t: t not in choices))
        else:
            options.append(_ints.filter(lambda n: n not in choices))
    elif kind == "str" and b.get("min_length"):
        options.append(st.just(""))
    return st.one_of(options) if options else None


_EXTREMES = (5e-324, 1e-310, 1e-300, 1e-30, 1e-9, 1.0 - 1e-12, 1.0 + 1e-12, 1e9, 1e30, 1e300,
             1.7e308)


def in_range(info: FieldInfo) -> st.SearchStrategy[Any] | None:
    """Numbers the key's bounds allow, often extreme ones (tiny, huge, next to a bound)."""
    kind, b = kind_of(info), bounds(info)
    if kind == "float":
        low, high = b.get("gt", b.get("ge")), b.get("lt", b.get("le"))
        inside = st.floats(min_value=low, max_value=high, exclude_min="gt" in b,
                           exclude_max="lt" in b, allow_nan=False, allow_infinity=b["inf_ok"])
        signed = [x for v in _EXTREMES for x in (v, -v)]
        edges = [x for x in signed if (low is None or x > low or (x == low and "ge" in b))
                 and (high is None or x < high or (x == high and "le" in b))]
        return st.one_of(inside, st.sampled_from(edges)) if edges else inside
    if kind == "int":
        low = b["gt"] + 1 if "gt" in b else b.get("ge", -(2**63))
        return st.one_of(st.integers(low, low + 10), st.integers(low, 2**63 - 1))
    return None


