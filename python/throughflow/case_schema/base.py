"""The base model every case-file table derives from.

Strict so that TOML types are taken as written: ``end = "0.2"`` is a string and an error,
not a silently converted float. Extra keys are forbidden so a typo is an error, not a default.
"""

from typing import Any

from pydantic import BaseModel, ConfigDict
from pydantic_core import PydanticKnownError


class CaseModel(BaseModel):
    """A table of the case file: strict types, no unknown keys, no NaN/inf unless a field
    opts in (``dt_max = inf`` does)."""

    model_config = ConfigDict(
        extra="forbid",
        strict=True,
        allow_inf_nan=False,
        frozen=True,
        validate_default=True,
    )


def whole_number(value: Any) -> Any:
    """Before-validator of an integer ``Literal`` (``dimension: Literal[1, 2, 3]``), which
    pydantic matches by equality even when strict: ``true`` and ``1.0`` would pass as 1."""
    if isinstance(value, bool | float):
        raise PydanticKnownError("int_type")
    return value
