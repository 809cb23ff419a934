"""OpenMLA: automatic connection of offshore marine loading arms, from Python.

Modules mirror the C++ library: otg (trajectories), sea (sea states, RAOs, motion records),
kin (forward and inverse kinematics), predict (predictors), plan (the predictive planner) and
sim (pursuit and closed-loop connection). Arrays are numpy arrays; SI units (m, rad, s). C++
errors arrive as ValueError (bad input, naming the file, line, key or field) or RuntimeError.
The campaign driver (`python3 -m openmla.campaign`, `mla campaign`) runs operability studies
on Dask.
"""
from . import kin, otg, plan, predict, sea, sim

__version__ = "0.1.0"
__all__ = ["kin", "otg", "plan", "predict", "sea", "sim"]
