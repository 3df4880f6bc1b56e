"""Reports: figures and the self-contained HTML report of a results file.

Every matplotlib figure of railvib is drawn here, so that the kernel packages stay free of it:
``figures`` (each variable of a results dataset), ``paper_figures``, ``defect_figure`` (the
scenario's defects) over ``defect_drawing`` (one defect), ``vehicle_drawing`` (side view of a
vehicle layout), ``point_mobility`` (the soil's point mobilities), ``transfer_mobility`` (the
track/soil mobilities and the track receptance); ``layout`` gives them fixed margins and
``html`` assembles the report, opening with
``summary_html`` (the case, the headline indicators, the verdicts, the warnings).
"""

from railvib.report.html import build_report

__all__ = ["build_report"]
