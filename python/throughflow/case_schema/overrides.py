"""``--set key=value`` overrides: dotted keys, values read as TOML literals.

Overrides are applied to the raw TOML tables before validation, so they pass through exactly
the same schema checks as the file itself.
"""

import copy
import tomllib
from collections.abc import Sequence
from typing import Any

from throughflow.case_schema.errors import CaseError, Problem


def parse_value(text: str) -> Any:
    """A TOML literal (``0.1``, ``true``, ``"bonet_lok"``, ``[1, 2]``, ``inf``); anything that is
    not one is taken as a bare string, because shells eat the quotes of
    ``--set physics.kernel_correction="bonet_lok"``."""
    try:
        return tomllib.loads(f"value = {text}")["value"]
    except tomllib.TOMLDecodeError:
        return text


def parse_override(text: str) -> tuple[str, Any]:
    """``"time.end=0.1"`` -> ``("time.end", 0.1)``."""
    key, equals, raw_value = text.partition("=")
    key = key.strip()
    parts = key.split(".")
    if not equals or not all(part.strip() for part in parts):
        raise CaseError(
            [Problem(key or text, f"--set {text} is not a key=value pair: write it as "
                                  f"--set table.key=value, e.g. --set time.end=0.1")],
            source="--set",
        )
    key = ".".join(part.strip() for part in parts)
    try:
        return key, parse_value(raw_value.strip())
    except ValueError:  # an integer of over 4300 digits, which Python refuses to read
        raise CaseError(
            [Problem(key, f"--set {key}=... holds an integer too long to read: TOML integers "
                          f"are 64-bit (-2^63 to 2^63 - 1), give {key} a shorter one")],
            source="--set",
        ) from None


def apply_overrides(data: dict[str, Any], overrides: Sequence[str]) -> tuple[dict, list[str]]:
    """A copy of ``data`` with the overrides applied, and the dotted keys they set.

    Missing tables on the way are created (``--set physics.repulsion.zeta=0.1`` switches the
    term on); going through a key that holds a value is an error.
    """
    result = copy.deepcopy(data)
    keys = []
    for text in overrides:
        key, value = parse_override(text)
        table = result
        parts = key.split(".")
        for depth, part in enumerate(parts[:-1]):
            table = table.setdefault(part, {})
            if not isinstance(table, dict):
                above = ".".join(parts[: depth + 1])
                raise CaseError(
                    [Problem(key, f"--set {text}: {above} is a value, not a table, so it has no "
                                  f"key {parts[depth + 1]!r}; set {above} itself instead")],
                    source="--set",
                )
        table[parts[-1]] = value
        keys.append(key)
    return result, keys
