"""Validation checks of railvib.track_soil (being written)."""

from __future__ import annotations
