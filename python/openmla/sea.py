"""Sea states, JONSWAP spectra, vessel RAOs and the synthesis of the two-vessel scene's motion
records into numpy arrays (the thesis, Sec. 3.3.2). SI units; angles in rad."""
from ._openmla import sea as _module
from ._export import export as _export

__all__ = _export(_module, globals())
