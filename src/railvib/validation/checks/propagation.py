"""Validation checks of railvib.propagation (being written)."""

from __future__ import annotations
