"""Type stubs of openmla.sea (see sea.py and docs/python.md)."""
from typing import Dict, Optional, Tuple

import numpy as np
import numpy.typing as npt

HS_RANGE_M: Tuple[float, float]
PERIOD_RANGE_S: Tuple[float, float]
GAMMA_RANGE: Tuple[float, float]
DIRECTION_RANGE_DEG: Tuple[float, float]
FROUDE_SCALE_RANGE: Tuple[float, float]
SPREADING_S_RANGE: Tuple[float, float]
DIRECTIONS_RANGE: Tuple[int, int]

class SeaState:
    def __init__(self, hs_m: float = 2.0, period_s: float = 9.0, period_kind: str = "t1",
                 gamma: Optional[float] = None, direction_rad: float = ...) -> None: ...
    hs_m: float
    period_s: float
    period_kind: str
    gamma: Optional[float]
    direction_rad: float
    @staticmethod
    def reference() -> SeaState: ...

class JonswapSpectrum:
    def __init__(self, sea: SeaState) -> None: ...
    def density(self, omega_rad_s: npt.ArrayLike) -> np.ndarray: ...
    def density_hz(self, frequency_hz: npt.ArrayLike) -> np.ndarray: ...
    def moment(self, n: int) -> float: ...
    hs_m: float
    gamma: float
    tp_s: float
    tz_s: float
    t1_s: float
    omega_peak: float

def dnv_gamma(tp_s: float, hs_m: float) -> float: ...

class ParametricHull:
    def __init__(self) -> None: ...
    name: str
    length_m: float
    beam_m: float
    draft_m: float
    block_coefficient: float
    roll_period_s: float
    roll_damping_ratio: float

def reference_lngc_hull() -> ParametricHull: ...
def reference_flng_hull() -> ParametricHull: ...

class VesselModel:
    @staticmethod
    def parametric(hull: ParametricHull) -> VesselModel: ...
    def rao(self, omega_rad_s: npt.ArrayLike, beta_rad: float) -> np.ndarray: ...
    def froude_scaled(self, length_factor: float) -> VesselModel: ...
    name: str
    length_m: float
    beam_m: float
    draft_m: float
    roll_period_s: float

class Scene:
    sea: SeaState
    flng: VesselModel
    lngc: VesselModel
    length_scale: float
    def froude_scaled(self, length_factor: float) -> Scene: ...

def reference_scene() -> Scene: ...
def synthesize(scene: Scene, duration_s: float, dt_s: float, seed: int,
               amplitudes: str = "rayleigh") -> Dict[str, np.ndarray]: ...
def scene_transfer(scene: Scene, omega_rad_s: npt.ArrayLike) -> Dict[str, np.ndarray]: ...
