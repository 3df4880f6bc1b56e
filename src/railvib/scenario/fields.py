"""Field helpers of the scenario schema: every physical field carries its unit.

The unit is written twice on purpose: in brackets at the end of the description (for editors that
show JSON Schema descriptions) and as ``json_schema_extra["unit"]`` (so that error messages and
the documented template can print it without parsing text).

A field that describes a model object of a physics package (a track, a soil layer, a defect) is
built with :func:`declared` from the object's own declaration (:mod:`railvib.quantities`): the
unit, the description and the limits are written once, in the kernel dataclass, and the JSON
Schema, the template and the messages of the scenario follow them. :func:`quantity` is for the
fields that only the scenario has (the speed, the frequency range, the receivers).
"""

from __future__ import annotations

import dataclasses
from typing import Any

from pydantic import BaseModel, ConfigDict, Field

from railvib.quantities import Quantity, quantity_of


class Section(BaseModel):
    """Base of every scenario section: unknown keys are errors, values are validated on
    assignment, and types are strict (pydantic strict mode): a number field takes a number only
    (an integer where a float is asked), never a bool (``speed = true`` is not 1 m/s) or a text
    (``"8.3"``); a true/false field takes true or false only, never ``"yes"`` or 1."""

    model_config = ConfigDict(extra="forbid", validate_assignment=True, allow_inf_nan=False,
                              strict=True, use_attribute_docstrings=False)


def quantity(default: Any = ..., *, unit: str, description: str, **constraints: Any) -> Any:
    """A pydantic ``Field`` for a physical quantity in `unit` (SI; ``"-"`` for dimensionless)."""
    return Field(default, description=f"{description} [{unit}]",
                 json_schema_extra={"unit": unit}, **constraints)


def text(default: Any = ..., *, max_length: int, description: str, min_length: int | None = None
         ) -> Any:
    """A pydantic ``Field`` for a text of at most `max_length` characters; the limit is stated in
    the description (and the schema), and a longer text is refused with the limit."""
    return Field(default, description=f"{description} (at most {max_length} characters)",
                 max_length=max_length, min_length=min_length)


TITLE_LENGTH = 200
"""The longest title, in characters (it heads the report)."""
DESCRIPTION_LENGTH = 4000
"""The longest free-text description, in characters."""
NAME_LENGTH = 64
"""The longest preset name, in characters."""
PATH_LENGTH = 1000
"""The longest file path, in characters."""


def declared(owner: type | Quantity, name: str | None = None, *, default: Any = dataclasses.MISSING,
             note: str = "") -> Any:
    """The pydantic ``Field`` of a quantity declared in a physics package: field `name` of the
    dataclass `owner`, or the :class:`~railvib.quantities.Quantity` `owner` itself.

    The unit, the description and the bounds are the declaration's; the default too, unless
    `default` is given (the scenario may require a value that the kernel defaults, or default
    one that it requires). `note` adds how the scenario file gives the value
    (``"give it or poisson_ratio, not both"``) to the description.
    """
    if isinstance(owner, Quantity):
        declaration, declared_default = owner, dataclasses.MISSING
    else:
        declaration = quantity_of(owner, name)
        declared_default = {f.name: f.default for f in dataclasses.fields(owner)}[name]
    if default is dataclasses.MISSING:
        default = declared_default
    description = f"{declaration.description}; {note}" if note else declaration.description
    return quantity(... if default is dataclasses.MISSING else default, unit=declaration.unit,
                    description=description, **declaration.bounds)


def unit_of(model: type[BaseModel], name: str) -> str:
    """The unit of field `name` of `model` ("" if it has none or is not a quantity)."""
    field = model.model_fields.get(name)
    if field is None or not isinstance(field.json_schema_extra, dict):
        return ""
    unit = field.json_schema_extra.get("unit", "")
    return "" if unit == "-" else str(unit)
