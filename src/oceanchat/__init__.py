"""OceanChat: pilot autonomous underwater vehicles in natural language.

Layers (each a sub-package): ``core`` (types, frames, errors), ``world`` (ground truth), ``vehicle``
(6-DOF dynamics), ``sensors``, ``sim`` (the simulator), ``language`` (high-level planner), and the
planning layers that only ever see observations.
"""

__version__ = "0.1.0"
