"""Loading-arm kinematics (the thesis, App. A): forward kinematics of the coupler pose X_0c (4x4,
metres, in the arm foot frame R_0) from the readings (phi, alpha, beta, theta, gamma) [rad], and
the closed-form inverse kinematics. IkError (a ValueError) says why a target has no solution."""
from ._openmla import kin as _module
from ._export import export as _export

__all__ = _export(_module, globals())
