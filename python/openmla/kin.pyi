"""Type stubs of openmla.kin (see kin.py and docs/python.md)."""
from typing import Any, Dict, List, Tuple

import numpy as np
import numpy.typing as npt

class IkError(ValueError): ...

class ArmModel:
    name: str
    description: str
    source: str
    scale: float
    position_tolerance_m: float
    parking_rad: np.ndarray
    joints: List[Dict[str, Any]]
    flanging_area: Tuple[np.ndarray, np.ndarray]

def load_arm(name_or_path: str) -> ArmModel: ...
def builtin_arm_names() -> List[str]: ...
def fk(arm: ArmModel, joints_rad: npt.ArrayLike,
       attitude: Tuple[float, float, float] = (0.0, 0.0, 0.0)) -> np.ndarray: ...
def ik(arm: ArmModel, pose: npt.ArrayLike,
       attitude: Tuple[float, float, float] = (0.0, 0.0, 0.0)) -> Dict[str, Any]: ...
def target_in_front_of_manifold(pose: npt.ArrayLike, d_p_m: float) -> np.ndarray: ...
