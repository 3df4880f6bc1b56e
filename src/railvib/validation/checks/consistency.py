"""Validation checks of railvib: consistency of the two steps (being written)."""

from __future__ import annotations
