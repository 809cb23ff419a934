"""Prediction of the manifold motion 0_P_m (the thesis, Sec. 5.2): series (N, 6) of x, y, z [m],
roll, pitch, yaw [rad]; training, evaluation and the model files of `mla predict`."""
from ._openmla import predict as _module
from ._export import export as _export

__all__ = _export(_module, globals())
