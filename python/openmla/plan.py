"""The predictive planner (the thesis, Sec. 5.1): set-points of the trajectory generator
optimized over a horizon (eqs. 5.4-5.7)."""
from ._openmla import plan as _module
from ._export import export as _export

__all__ = _export(_module, globals())
