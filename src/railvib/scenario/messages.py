"""One-line messages for scenario errors: pydantic's errors in the words of the scenario file.

A message names the field by its dotted path (``soil.layers[1].density``), the value with its
unit and what is allowed, e.g. ``analysis.speed = 0 [m/s]: must be > 0``.
"""

from __future__ import annotations

import difflib
import typing
from types import UnionType

from pydantic import BaseModel, ValidationError

from railvib.errors import InputError, _format_value
from railvib.scenario.fields import unit_of

_BOUNDS = {"greater_than": ">", "greater_than_equal": ">=", "less_than": "<",
           "less_than_equal": "<="}
_BOUND_KEYS = {"greater_than": "gt", "greater_than_equal": "ge", "less_than": "lt",
               "less_than_equal": "le"}
_TYPE_WORDS = {"float": "a number (like 8.3, not in quotes; true/false is not a number)",
               "int": "a whole number (like 3, not in quotes; true/false is not a number)",
               "bool": "true or false (not in quotes, not a number)",
               "string": "a text in quotes", "list": "a list [...]", "dict": "a table",
               "model": "a table", "model_attributes": "a table"}


def input_error(error: ValidationError, root: type[BaseModel], *, prefix: str = "",
                renames: dict[str, str] | None = None) -> InputError:
    """The first error of `error` as an :class:`InputError`, its field path from `root`; an
    unknown key comes before the other errors.

    `renames` maps a leading path to the one the user wrote (``{"defect[0]": "defect"}`` when
    the scenario file gave a single ``[defect]`` table).
    """
    details = error.errors(include_url=False)
    # an unknown key first: a misspelt key (sped) also makes the key it stands for missing
    details.sort(key=lambda detail: detail["type"] != "extra_forbidden")
    result = _translate(details[0], root)
    for old, new in (renames or {}).items():
        if result.field == old or result.field.startswith((old + ".", old + "[")):
            result.field = new + result.field[len(old):]
    if prefix:
        result.field = f"{prefix}.{result.field}" if result.field else prefix
    if len(details) > 1:
        result.allowed += f" (and {len(details) - 1} more error{'s' if len(details) > 2 else ''})"
    return result


def _translate(detail: dict, root: type[BaseModel]) -> InputError:
    kind = detail["type"]
    loc, model, name, target = _walk(root, detail["loc"])
    path = _dotted(loc)
    ctx = detail.get("ctx", {})
    value = detail.get("input")
    unit = unit_of(model, name) if model is not None and name else ""
    original = ctx.get("error")
    if isinstance(original, InputError):
        # Raised by one of our validators at a path relative to the model being validated.
        field = f"{path}.{original.field}" if path else original.field
        if target is not None and "." not in original.field and "[" not in original.field:
            unit = unit_of(target, original.field) or original.unit
        else:
            unit = original.unit
        return InputError(field, original.value, original.allowed, unit=unit)
    if kind == "missing":
        return InputError(path, ..., "is required but missing", unit=unit)
    if kind == "extra_forbidden":
        parent = _walk(root, detail["loc"][:-1])[3]
        allowed = sorted(parent.model_fields) if parent is not None else []
        nearest = difflib.get_close_matches(str(detail["loc"][-1]), allowed, n=1)
        hint = f" (did you mean {nearest[0]}?)" if nearest else ""
        return InputError(path, value, f"is not a known key{hint}; allowed here: " + ", ".join(allowed))
    if kind in _BOUNDS:
        bound = ctx.get(_BOUND_KEYS[kind])
        return InputError(path, value, f"must be {_BOUNDS[kind]} {_format_value(bound)}", unit=unit)
    if kind == "literal_error":
        return InputError(path, value, f"must be one of: {ctx.get('expected', '')}", unit=unit)
    if kind == "union_tag_invalid":
        return InputError(f"{path}.type" if path else "type", ctx.get("tag"),
                          f"must be one of: {ctx.get('expected_tags', '')}")
    if kind == "union_tag_not_found":
        key = str(ctx.get("discriminator", "type")).strip("'\"")
        return InputError(f"{path}.{key}", ..., "is required but missing")
    if kind in ("too_short", "too_long"):
        size = ctx.get("min_length") if kind == "too_short" else ctx.get("max_length")
        what = "at least" if kind == "too_short" else "at most"
        return InputError(path, value, f"must have {what} {size} item(s)", unit=unit)
    if kind in ("string_too_short", "string_too_long"):
        size = ctx.get("min_length") if kind == "string_too_short" else ctx.get("max_length")
        what = "at least" if kind == "string_too_short" else "at most"
        length = len(value) if isinstance(value, str) else "?"
        return InputError(path, value, f"must be a text of {what} {size} character"
                                       f"{'' if size == 1 else 's'} (this one has {length})", unit=unit)
    if kind == "finite_number":
        return InputError(path, value, "must be a finite number", unit=unit)
    for word, text in _TYPE_WORDS.items():
        if kind.startswith(word) or kind.endswith(f"_{word}") or kind == f"{word}_type":
            return InputError(path, value, f"must be {text}", unit=unit)
    message = detail.get("msg", kind).removeprefix("Value error, ")
    return InputError(path, value, message, unit=unit)


def _walk(root: type[BaseModel], loc: tuple):
    """Follow `loc` through the model tree.

    Returns the displayed loc (the tags of tagged unions dropped), the model owning the last
    named field and its name, and the model the loc points into (None for a plain value).
    """
    shown: list = []
    owner: type[BaseModel] | None = None
    name = ""
    model: type[BaseModel] | None = root
    annotation = None
    for part in loc:
        if isinstance(part, int):
            shown.append(part)
            annotation = _item_type(annotation)
            model = _as_model(annotation)
            continue
        tagged = _tagged(annotation, part)
        if tagged is not None:
            model, annotation = tagged, None
            continue
        shown.append(part)
        if model is not None and part in model.model_fields:
            owner, name = model, part
            annotation = model.model_fields[part].annotation
            model = _as_model(annotation)
        else:
            owner, name, model, annotation = None, "", None, None
    return shown, owner, name, model


def _dotted(loc: list) -> str:
    text = ""
    for part in loc:
        text += f"[{part}]" if isinstance(part, int) else (f".{part}" if text else str(part))
    return text


def _members(annotation) -> list:
    if annotation is None:
        return []
    origin = typing.get_origin(annotation)
    if origin is typing.Annotated:
        return _members(typing.get_args(annotation)[0])
    if origin is typing.Union or origin is UnionType:
        return [m for a in typing.get_args(annotation) for m in _members(a)]
    return [annotation]


def _as_model(annotation) -> type[BaseModel] | None:
    models = [m for m in _members(annotation) if isinstance(m, type) and issubclass(m, BaseModel)]
    return models[0] if len(models) == 1 else None


def _item_type(annotation):
    for member in _members(annotation):
        if typing.get_origin(member) is list:
            return typing.get_args(member)[0]
    return None


def _tagged(annotation, tag: str) -> type[BaseModel] | None:
    for member in _members(annotation):
        if isinstance(member, type) and issubclass(member, BaseModel):
            field = member.model_fields.get("type")
            if field is not None and tag in typing.get_args(field.annotation):
                return member
    return None
