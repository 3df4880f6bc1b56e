"""Track/soil: the 2.5D model of the track on a layered halfspace (step 2 of the method).

Track cross-sections (:class:`BallastedTrack`, :class:`SlabTrack`), the soil–track interaction
by boundary elements on the footprint, the track receptance, transfer mobilities at receivers
and the line-source transfer mobility of the FTA detailed assessment (DESIGN.md section 3.2).

Data flow (one module each): sections → track_model (cross-section equations per (k_y, ω)) →
green_table (soil Green's functions, tabulated) → interface (boundary elements, footprint
stiffness) → coupled (the coupled system per (k_y, ω)) → radiation (field at receivers) →
quadrature (k_x and adaptive k_y integrals) → mobility (public functions, cache) →
line_source; wavenumber (the mobilities in the k_y domain, for the moving source). The figure
of the mobilities is :func:`railvib.report.transfer_mobility.plot_transfer_mobility`.
"""

from railvib.track_soil.line_source import line_source_mobility
from railvib.track_soil.mobility import track_receptance, transfer_mobility, transfer_mobility_dataset
from railvib.track_soil.sections import BallastedTrack, SlabTrack, track_from_values
from railvib.track_soil.wavenumber import transfer_mobility_wavenumber

__all__ = ["BallastedTrack", "SlabTrack", "line_source_mobility",
           "track_from_values", "track_receptance", "transfer_mobility",
           "transfer_mobility_dataset", "transfer_mobility_wavenumber"]
