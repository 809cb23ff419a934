"""Type stubs of openmla.predict (see predict.py and docs/python.md)."""
from typing import Any, Dict, Optional, Sequence

import numpy as np
import numpy.typing as npt

THESIS_TN_S: float

class MotionSeries:
    def __init__(self, values: npt.ArrayLike, dt_s: float, t0_s: float = 0.0,
                 source: str = "python") -> None: ...
    values: np.ndarray
    dt_s: float
    t0_s: float
    source: str
    def __len__(self) -> int: ...
    def segment(self, start: int, count: int) -> MotionSeries: ...

def read_sea_csv(path: str, tn_s: float) -> MotionSeries: ...
def resample(t: Sequence[float], values: npt.ArrayLike, tn_s: float) -> MotionSeries: ...

class Predictor:
    kind: str
    tn_s: float
    input_samples: int
    horizon_steps: int
    training: Dict[str, Any]
    def predict(self, history: npt.ArrayLike) -> np.ndarray: ...
    def save(self, path: str) -> None: ...

def load_model(path: str) -> Predictor: ...
def train(kind: str, data: MotionSeries, tn_s: float = 0.8, input_samples: int = ...,
          horizon_steps: int = ..., ridge_lambda: float = ..., hidden: int = 0,
          trainer: str = "auto", restarts: int = ..., max_iterations: int = 0,
          seed: int = 1) -> Predictor: ...
def evaluate(predictor: Predictor, inputs: MotionSeries,
             truth: Optional[MotionSeries] = None) -> Dict[str, Any]: ...
