"""Validation checks of railvib.vehicle (being written)."""

from __future__ import annotations
