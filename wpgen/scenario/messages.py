"""Plain-language messages for pydantic's validation errors."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any


def describe(error: Mapping[str, Any]) -> str:
    """A plain-language rendering of one pydantic error."""
    kind, msg, ctx = error.get("type", ""), error.get("msg", ""), error.get("ctx") or {}
    got = error.get("input")
    shown = repr(got) if not isinstance(got, (dict, list)) else type(got).__name__
    if kind == "extra_forbidden":
        return "unknown key"
    if kind == "missing":
        return "required field is missing"
    if kind == "union_tag_invalid":
        return f"unknown reference kind {ctx.get('tag', shown)!r}; expected one of: joystick, waypoints, steps"
    if kind == "union_tag_not_found":
        return "missing 'kind'; expected one of: joystick, waypoints, steps"
    if kind in {"finite_number"}:
        return f"must be a finite number (got {shown})"
    if kind == "literal_error":
        return f"{msg.replace('Input should be', 'must be')} (got {shown})"
    if kind in {"float_type", "int_type", "float_parsing", "int_parsing", "int_from_float"}:
        want = "a number" if kind.startswith("float") else "a whole number"
        return f"must be {want} (got {shown})"
    if kind in {"string_type", "dict_type", "list_type", "tuple_type", "model_type", "model_attributes_type"}:
        want = {"string_type": "a string", "dict_type": "a mapping", "list_type": "a list", "tuple_type": "a list",
                "model_type": "a mapping", "model_attributes_type": "a mapping"}[kind]
        return f"must be {want} (got {shown})"
    if kind in {"greater_than", "greater_than_equal", "less_than", "less_than_equal"}:
        return f"{msg.replace('Input should be', 'must be')} (got {shown})"
    if kind == "string_pattern_mismatch":
        return f"must match {ctx.get('pattern', '')} (lower-case letters, digits, '_' or '-') (got {shown})"
    if kind in {"string_too_short", "string_too_long"}:
        return f"{msg.replace('String should', 'must')} (got {len(got) if isinstance(got, str) else shown} characters)"
    if kind in {"too_short", "too_long"}:
        return msg.replace("Input should", "must").replace("List should", "must").replace("Tuple should", "must")
    if kind == "value_error":
        return str(ctx.get("error", msg)).removeprefix("Value error, ")
    return f"{msg} (got {shown})"


__all__ = ["describe"]
