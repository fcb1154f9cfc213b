"""``CaseError`` and the translation of pydantic's errors into messages that say the fix.

Every message names the dotted key, says what is wrong with the value given, and says what to
write instead, e.g. ``time.end = -1 must be > 0: set time.end to the simulated end time,
e.g. 0.2``.
"""

import typing
from collections.abc import Collection, Mapping
from dataclasses import dataclass

from pydantic import ValidationError
from pydantic.fields import FieldInfo

from throughflow.case_schema.keys import close_keys, leaf, parent, table_model, toml_literal


@dataclass(frozen=True)
class Problem:
    """One thing wrong with a case: the dotted key and a sentence that ends with the fix."""

    key: str
    message: str


class CaseError(ValueError):
    """A case file (or a ``--set`` override) that cannot be run, with the fix in the message.

    ``problems`` holds each problem separately (tests and tools look at the keys); the message
    is one paragraph holding them all.
    """

    def __init__(self, problems: list[Problem], source: str = "case"):
        self.problems = problems
        self.source = source
        if len(problems) == 1:
            text = f"{source}: {_sentence(problems[0].message)}"
        else:
            listed = " ".join(f"({i}) {_sentence(p.message)}" for i, p in enumerate(problems, 1))
            text = f"{source} has {len(problems)} problems: {listed}"
        # One paragraph even when a key the user wrote holds a line break (values are escaped
        # already, by toml_literal).
        super().__init__(text.translate(_LINE_BREAKS))

    @property
    def keys(self) -> list[str]:
        return [problem.key for problem in self.problems]


# The characters str.splitlines breaks at, written as TOML escapes them.
_LINE_BREAKS = {code: f"\\u{code:04x}" for code in (0x0A, 0x0B, 0x0C, 0x0D, 0x1C, 0x1D, 0x1E,
                                                     0x85, 0x2028, 0x2029)}


def _sentence(message: str) -> str:
    return message if message.endswith((".", "?")) else f"{message}."


_TYPE_WORDS = {
    "float_type": "a number",
    "float_parsing": "a number",
    "int_type": "a whole number (no decimal point)",
    "int_from_float": "a whole number (no decimal point)",
    "int_parsing": "a whole number (no decimal point)",
    "bool_type": "true or false",
    "bool_parsing": "true or false",
    "string_type": "a string in double quotes",
    "list_type": "an array, e.g. [0.0, 0.0]",
    "finite_number": "a finite number",
}

_BOUNDS = {
    "greater_than": ("gt", ">"),
    "greater_than_equal": ("ge", ">="),
    "less_than": ("lt", "<"),
    "less_than_equal": ("le", "<="),
}


def fix_for(key: str, info: FieldInfo | None) -> str:
    """The "set <key> to ..." half of a message, from the field's description and example."""
    if info is None or not info.description:
        return f"see docs/cases.md for what {key} may be"
    fix = f"set {key} to {info.description}"
    if info.examples:
        fix += f", e.g. {toml_literal(info.examples[0])}"
    return fix


def _choices(info: FieldInfo | None) -> list[object]:
    if info is None or typing.get_origin(info.annotation) is not typing.Literal:
        return []
    return list(typing.get_args(info.annotation))


def problems_from_validation_error(
    error: ValidationError,
    fields: Mapping[str, FieldInfo],
    setup_kinds: Collection[str],
    override_keys: Collection[str] = (),
) -> list[Problem]:
    """One :class:`Problem` per pydantic error, with dotted keys and fixes.

    ``fields`` maps every known dotted key (for the setup kind the case chose) to its field;
    ``setup_kinds`` are the tags of the ``[setup]`` union, which pydantic puts in the error
    location and the user never wrote.
    """
    problems = []
    for detail in error.errors():
        loc = list(detail["loc"])
        if len(loc) > 1 and loc[0] == "setup" and loc[1] in setup_kinds:
            del loc[1]
        key = ""
        for part in loc:
            key += f"[{part}]" if isinstance(part, int) else f".{part}"
        key = key.lstrip(".")
        if detail["type"] in ("union_tag_invalid", "union_tag_not_found"):
            key = "setup.kind"  # pydantic reports the union; the user wrote (or forgot) the tag
        origin = " (from --set)" if key in override_keys else ""
        message = _describe(detail, key, origin, fields, setup_kinds)
        problems.append(Problem(key or "<case>", message))
    return problems


def _describe(
    detail: Mapping[str, typing.Any],
    key: str,
    origin: str,
    fields: Mapping[str, FieldInfo],
    setup_kinds: Collection[str],
) -> str:
    kind = detail["type"]
    value = detail.get("input")
    ctx = detail.get("ctx") or {}
    info = fields.get(key.split("[")[0])
    shown = f"{key} = {toml_literal(value)}{origin}"

    if kind == "missing":
        nested = table_model(info.annotation) if info is not None else None
        if nested is not None:
            required = [n for n, f in nested.model_fields.items() if f.is_required()]
            return (f"missing table [{key}]: add a [{key}] table with "
                    f"{', '.join(required) or 'its keys'} (see docs/cases.md)")
        return f"missing key '{key}': {fix_for(key, info)}"
    if kind == "extra_forbidden":
        suggestions = close_keys(key, fields)
        if suggestions:
            return f"unknown key '{key}': did you mean '{suggestions[0]}'? Rename or remove it"
        siblings = sorted(leaf(k) for k in fields if parent(k) == parent(key))
        where = f"[{parent(key)}]" if parent(key) else "the top level"
        return (f"unknown key '{key}': remove it; the keys allowed in {where} are "
                f"{', '.join(siblings)}")
    if kind in ("union_tag_invalid", "union_tag_not_found"):
        kinds = ", ".join(toml_literal(k) for k in sorted(setup_kinds))
        if kind == "union_tag_not_found":
            # pydantic stops at the missing tag, so a misspelt "kind" is not reported as unknown.
            written = list(value) if isinstance(value, Mapping) else []
            unknown = [f"'setup.{k}'" for k in written if f"setup.{k}" not in fields]
            hint = (f" ({', '.join(unknown[:3])} {'is' if len(unknown) == 1 else 'are'} not a "
                    f"key: a misspelling of it?)" if unknown else "")
            return (f"missing key 'setup.kind'{hint}: set setup.kind to the particle set-up, "
                    f"one of {kinds}")
        # The value as written (pydantic's tag is its str(), which shows [1] as "[1]").
        tag = value.get("kind", ctx.get("tag", "")) if isinstance(value, Mapping) else ""
        near = close_keys(tag, setup_kinds, limit=1) if isinstance(tag, str) else []
        hint = f" (did you mean {toml_literal(near[0])}?)" if near else ""
        return (f"setup.kind = {toml_literal(tag)}{origin} is not a known set-up{hint}: "
                f"set setup.kind to one of {kinds}")
    if kind in _BOUNDS:
        bound_name, symbol = _BOUNDS[kind]
        return f"{shown} must be {symbol} {ctx.get(bound_name):g}: {fix_for(key, info)}"
    if kind == "literal_error":
        choices = _choices(info)
        allowed = " or ".join(toml_literal(c) for c in choices) or str(ctx.get("expected"))
        near = close_keys(value, [str(c) for c in choices], 1) if isinstance(value, str) else []
        hint = f" (did you mean {toml_literal(near[0])}?)" if near else ""
        return f"{shown} must be {allowed}{hint}: {fix_for(key, info)}"
    if kind in ("model_type", "dict_type", "model_attributes_type"):
        return f"{shown} must be a table: write it as a [{key}] section with its keys"
    if kind == "string_too_short":
        return f"{shown} must not be empty: {fix_for(key, info)}"
    if kind in _TYPE_WORDS:
        return f"{shown} must be {_TYPE_WORDS[kind]}: {fix_for(key, info)}"
    return f"{shown} is not valid ({detail['msg']}): {fix_for(key, info)}"
