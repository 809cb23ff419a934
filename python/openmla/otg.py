"""Jerk-limited time-optimal trajectories (P. Besset, *Automatic control of a marine loading arm for offshore LNG offloading*, PhD thesis, Arts et Métiers ParisTech, 2017, Ch. 4).

Limits are (v_max, a_max, d_max, j_max), states (p, v, a), in the axis' units (m or rad, per s).
Example::

    from openmla import otg
    tr = otg.time_optimal(start=(0.0, 0.0, 0.0), target=1.0, limits=(1.0, 2.0, 2.0, 5.0))
    pvaj = tr.at(numpy.linspace(0.0, tr.duration, 100))   # shape (100, 4)
"""
from ._openmla import otg as _module
from ._export import export as _export

__all__ = _export(_module, globals())
