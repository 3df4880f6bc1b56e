"""Track/soil: the 2.5D model of the track on a layered halfspace (step 2 of the method).

Track cross-sections (:class:`BallastedTrack`, :class:`SlabTrack`, :class:`FloatingSlabTrack`),
the soil–track interaction by boundary elements on the footprint, the track receptance,
transfer mobilities at receivers and the line-source transfer mobility of the FTA detailed
assessment (DESIGN.md section 3.2).

Data flow (one module each): sections → track_model (cross-section equations per (k_y, ω)) →
green_table (soil Green's functions, tabulated) → interface (boundary elements, footprint
stiffness) → coupled (the coupled system per (k_y, ω)) → radiation (field at receivers) →
quadrature (k_x and adaptive k_y integrals) → mobility (public functions) →
line_source; wavenumber (the mobilities in the k_y domain, for the moving source). The figure
of the mobilities is :func:`railvib.report.transfer_mobility.plot_transfer_mobility`; the
pipeline caches the mobilities (:mod:`railvib.pipeline.mobilities`).
"""

from railvib._lazy import lazy_exports
from railvib.track_soil.sections import (
    TRACK_TYPES,
    BallastedTrack,
    FloatingSlabTrack,
    SlabTrack,
    track_from_values,
)

# the solvers import numba and scipy: on first use (railvib._lazy)
__getattr__, __dir__ = lazy_exports(__name__, {
    "line_source_mobility": "line_source",
    "track_receptance": "mobility", "transfer_mobility": "mobility",
    "transfer_mobility_dataset": "mobility", "transfer_mobility_wavenumber": "wavenumber"})

__all__ = ["TRACK_TYPES", "BallastedTrack", "FloatingSlabTrack", "SlabTrack", "line_source_mobility",
           "track_from_values", "track_receptance", "transfer_mobility",
           "transfer_mobility_dataset", "transfer_mobility_wavenumber"]
