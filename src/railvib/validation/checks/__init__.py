"""The validation checks, one module per physics module; importing this registers them all."""

from railvib.validation.checks import (  # noqa: F401
    soil,
    track_soil,
    vehicle,
    dynamics,
    indicators,
    propagation,
    consistency,
)
