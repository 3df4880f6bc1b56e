"""Validation checks of railvib.indicators (being written)."""

from __future__ import annotations
