"""Validation checks of railvib.dynamics (being written)."""

from __future__ import annotations
