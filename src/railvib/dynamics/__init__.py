"""Vehicle/track interaction over local defects in the time domain (DESIGN.md section 3.4).

Modules:

``kernel``    the compiled Newmark loop with Newton iterations on the contact forces
``compliance`` the rows of the inverse track matrix at the rail, kept in windows
``static``    the static equilibrium the loop starts from
``timestep``  :func:`maximum_time_step` from the contact stiffness and the defects
``simulate``  :func:`simulate`: the passage, labelled as an xarray Dataset (``result``)
"""

from railvib.dynamics.simulate import simulate
from railvib.dynamics.timestep import maximum_time_step

__all__ = ["maximum_time_step", "simulate"]
