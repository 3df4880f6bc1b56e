"""Validation checks of railvib.soil (being written)."""

from __future__ import annotations
