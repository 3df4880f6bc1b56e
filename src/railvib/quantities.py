"""Physical quantities of the model objects: unit, description and bounds, declared once.

A frozen dataclass of a physics package declares each physical field with :func:`quantity` and
calls :func:`check_quantities` in its ``__post_init__``::

    @dataclass(frozen=True, kw_only=True)
    class Foundation:
        mass: float = quantity(unit="kg", description="foundation mass", gt=0)

        def __post_init__(self):
            check_quantities(self)

The declaration is the only place where the field's limits are written. The kernel checks
against it (:meth:`Quantity.check`, an :class:`~railvib.errors.InputError` naming the field, the
value with its unit and what is allowed), and the scenario schema builds its pydantic fields from
it (:func:`railvib.scenario.fields.declared`), so the JSON Schema, the documented template and the
scenario's messages carry the same bounds. Rules that tie several fields together (a sleeper
longer than the gauge) stay in the dataclass's ``__post_init__``, after the per-field check.

This module is part of the kernel layer: standard library only.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

from railvib.errors import InputError

__all__ = ["Quantity", "check_quantities", "declared_quantities", "quantity", "quantity_of"]

_KEY = "quantity"
"""Key of the :class:`Quantity` in a dataclass field's metadata."""


@dataclasses.dataclass(frozen=True, kw_only=True)
class Quantity:
    """A physical quantity: its unit, a description in words and the values it may take.

    Parameters
    ----------
    unit
        SI unit as written in brackets after a value (``"N/m"``); ``"-"`` for dimensionless.
    description
        What it is, in words (no unit: it is added where the description is shown).
    gt, ge, lt, le
        Bounds: greater than, greater or equal, less than, less or equal (None: no bound).
    finite
        Whether the value must be finite (False admits ``math.inf``, e.g. the thickness of the
        halfspace under a layered soil).
    integer
        Whether the value must be a whole number (a count, a seed, a wheel number).
    optional
        Whether None is allowed (meaning "absent": a default chosen elsewhere).

    Examples
    --------
    >>> damping = Quantity(unit="-", description="damping ratio", ge=0, lt=1)
    >>> damping.allowed
    'in [0, 1)'
    >>> damping.check("shear_damping_ratio", 1.0)
    Traceback (most recent call last):
    ...
    railvib.errors.InputError: shear_damping_ratio = 1: must be in [0, 1)
    """

    unit: str
    description: str
    gt: float | None = None
    ge: float | None = None
    lt: float | None = None
    le: float | None = None
    finite: bool = True
    integer: bool = False
    optional: bool = False

    def __post_init__(self) -> None:
        if (self.gt is not None and self.ge is not None) or (self.lt is not None and self.le is not None):
            raise ValueError("give at most one lower bound (gt, ge) and one upper bound (lt, le)")

    @property
    def bounds(self) -> dict[str, float]:
        """The bounds that are set, by their keyword (``{"gt": 0.5, "lt": 2.0}``)."""
        return {key: getattr(self, key) for key in ("gt", "ge", "lt", "le")
                if getattr(self, key) is not None}

    @property
    def lower(self) -> float | None:
        """The lower bound (strict or not), or None."""
        return self.gt if self.gt is not None else self.ge

    @property
    def upper(self) -> float | None:
        """The upper bound (strict or not), or None."""
        return self.lt if self.lt is not None else self.le

    @property
    def unit_label(self) -> str:
        """The unit as error messages print it: empty for a dimensionless quantity."""
        return "" if self.unit == "-" else self.unit

    @property
    def allowed(self) -> str:
        """What is allowed, in the words of an error message after "must be"."""
        lower, upper = self.lower, self.upper
        if lower is not None and upper is not None:
            text = (f"in {'(' if self.gt is not None else '['}{lower:g}, "
                    f"{upper:g}{')' if self.lt is not None else ']'}")
        elif lower is not None:
            text = f"{'>' if self.gt is not None else '>='} {lower:g}"
        elif upper is not None:
            text = f"{'<' if self.lt is not None else '<='} {upper:g}"
        else:
            text = ""
        if self.integer:
            return f"a whole number {text}".rstrip()
        if self.finite and (lower is None or upper is None):
            return f"{text} and finite" if text else "finite"
        return text or "a real number"

    def admits(self, value: float) -> bool:
        """Whether the number `value` is allowed (None and non-numbers are not checked here)."""
        if math.isnan(value) or (self.finite and math.isinf(value)):
            return False
        if self.integer and (math.isinf(value) or value != int(value)):
            return False
        return ((self.gt is None or value > self.gt) and (self.ge is None or value >= self.ge)
                and (self.lt is None or value < self.lt) and (self.le is None or value <= self.le))

    def check(self, name: str, value: Any) -> Any:
        """`value` as a float (an int for a whole number; None if optional and absent), or an
        :class:`~railvib.errors.InputError` naming `name`."""
        if value is None and self.optional:
            return None
        if isinstance(value, bool) or not _is_real(value):
            raise InputError(name, value, "a whole number" if self.integer else "a real number",
                             unit=self.unit_label)
        number = float(value)
        if not self.admits(number):
            raise InputError(name, value, self.allowed, unit=self.unit_label)
        return int(number) if self.integer else number


def _is_real(value: Any) -> bool:
    """int, float and numpy's real scalars (which convert by ``__float__`` and have ``real``),
    not complex numbers or strings."""
    if isinstance(value, int | float):
        return True
    return (hasattr(value, "__float__") and hasattr(value, "dtype")
            and getattr(value.dtype, "kind", "") in "iuf")


def quantity(default: Any = dataclasses.MISSING, *, unit: str, description: str,
             gt: float | None = None, ge: float | None = None, lt: float | None = None,
             le: float | None = None, finite: bool = True, integer: bool = False) -> Any:
    """A dataclass field that carries its :class:`Quantity` (None as `default` makes it
    optional)."""
    declaration = Quantity(unit=unit, description=description, gt=gt, ge=ge, lt=lt, le=le,
                           finite=finite, integer=integer, optional=default is None)
    return dataclasses.field(default=default, metadata={_KEY: declaration})


def declared_quantities(cls_or_obj: Any) -> dict[str, Quantity]:
    """The declared quantities of a dataclass (class or instance), by field name, in field
    order."""
    return {f.name: f.metadata[_KEY] for f in dataclasses.fields(cls_or_obj) if _KEY in f.metadata}


def quantity_of(cls_or_obj: Any, name: str) -> Quantity:
    """The :class:`Quantity` declared for field `name` of a dataclass."""
    try:
        return declared_quantities(cls_or_obj)[name]
    except KeyError:
        raise KeyError(f"{name!r} is not a declared quantity of "
                       f"{getattr(cls_or_obj, '__name__', type(cls_or_obj).__name__)}") from None


def check_quantities(obj: Any, *, where: str = "") -> None:
    """Check every declared quantity of the dataclass instance `obj` and store it converted
    (float, or int for whole numbers), in field order; the first bad value raises an
    :class:`~railvib.errors.InputError` named ``where.field`` (``field`` when `where` is empty).
    Works on frozen dataclasses (it sets the converted values with ``object.__setattr__``)."""
    for name, declaration in declared_quantities(obj).items():
        value = declaration.check(f"{where}.{name}" if where else name, getattr(obj, name))
        object.__setattr__(obj, name, value)
