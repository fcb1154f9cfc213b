"""Dotted keys of the schema: listing them (for "did you mean") and finding a key's field."""

import difflib
import re
import types
import typing
from collections.abc import Iterable

from pydantic import BaseModel
from pydantic.fields import FieldInfo


def table_model(annotation: object) -> type[BaseModel] | None:
    """The model of a sub-table field (``Model`` or ``Model | None``), else None.

    A union of several models (the ``[setup]`` union) is not one table, so it gives None; its
    keys are added by the caller, who knows which member the case chose.
    """
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return annotation
    if typing.get_origin(annotation) in (typing.Union, types.UnionType):
        models = [table_model(arg) for arg in typing.get_args(annotation) if arg is not type(None)]
        if len(models) == 1:
            return models[0]
    return None


def model_keys(model: type[BaseModel], prefix: str = "") -> dict[str, FieldInfo]:
    """Every dotted key of ``model`` (tables and the keys inside them) -> its field."""
    keys: dict[str, FieldInfo] = {}
    for name, info in model.model_fields.items():
        key = f"{prefix}{name}"
        keys[key] = info
        nested = table_model(info.annotation)
        if nested is not None:
            keys.update(model_keys(nested, f"{key}."))
    return keys


def leaf(key: str) -> str:
    return key.rsplit(".", 1)[-1]


def parent(key: str) -> str:
    return key.rsplit(".", 1)[0] if "." in key else ""


def close_keys(key: str, known: Iterable[str], limit: int = 3) -> list[str]:
    """Known keys that look like a mistyped ``key``.

    Matches on the whole dotted path first ("time.ned" -> "time.end"), then on the last part
    alone, since a key is often right but in the wrong table ("physics.alfa" ->
    "physics.artificial_viscosity.alpha").
    """
    # The tables above ``key`` exist already, so they are never what was meant.
    above = {key[:i] for i, char in enumerate(key) if char == "."}
    known = sorted(set(known) - {key} - above)
    matches = difflib.get_close_matches(key, known, n=limit, cutoff=0.75)
    leaves = sorted({leaf(k) for k in known})
    for near_leaf in difflib.get_close_matches(leaf(key), leaves, n=limit, cutoff=0.6):
        same_leaf = [k for k in known if leaf(k) == near_leaf and k not in matches]
        # Among keys that share the leaf, the one whose path is nearest comes first.
        same_leaf.sort(key=lambda k: -difflib.SequenceMatcher(None, key, k).ratio())
        matches.extend(same_leaf)
    return matches[:limit]


# How a TOML basic string writes the characters it may not hold as they are.
_STRING_ESCAPES = {code: f"\\u{code:04x}"
                   for code in (*range(0x20), 0x7F, 0x85, 0x2028, 0x2029)} | {
    ord("\b"): "\\b", ord("\t"): "\\t", ord("\n"): "\\n", ord("\f"): "\\f", ord("\r"): "\\r",
    ord('"'): '\\"', ord("\\"): "\\\\",
}
_BARE_KEY = re.compile(r"[A-Za-z0-9_-]+")


def toml_literal(value: object) -> str:
    """How ``value`` reads in a TOML file, for messages (not a serializer: tables are elided).

    One line whatever the value holds: control characters are escaped as TOML escapes them."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return '"' + value.translate(_STRING_ESCAPES) + '"'
    if isinstance(value, int) and value.bit_length() > 64:
        # Beyond TOML's 64-bit integers: shortened (Python will not print over 4300 digits).
        if value.bit_length() > 14_000:
            return f"an integer of {value.bit_length()} bits"
        digits = str(value)
        return digits if len(digits) <= 30 else f"{digits[:6]}... ({len(digits)} digits)"
    if isinstance(value, float):
        if value != value:
            return "nan"
        if value in (float("inf"), float("-inf")):
            return "inf" if value > 0 else "-inf"
        return repr(value)
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(toml_literal(item) for item in value) + "]"
    if isinstance(value, dict):
        return "{" + ", ".join(f"{toml_key(k)} = {toml_literal(v)}" for k, v in value.items()) + "}"
    return str(value)


def toml_key(key: object) -> str:
    """A key as TOML writes it: bare if it can be, else quoted (and so on one line)."""
    key = str(key)
    return key if _BARE_KEY.fullmatch(key) else toml_literal(key)
