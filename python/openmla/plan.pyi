"""Type stubs of openmla.plan (see plan.py and docs/python.md)."""
from typing import Any, Dict, Sequence, Tuple

import numpy as np

class PlannerOptions:
    def __init__(self) -> None: ...
    horizon: int
    planning_period_s: float
    lambda_: float
    max_iterations: int
    max_solve_s: float
    terminal_weight: float
    setpoint_min: float
    setpoint_max: float
    def validate(self) -> None: ...

class PredictivePlanner:
    def __init__(self, options: PlannerOptions) -> None: ...
    def plan(self, state: Tuple[float, float, float], limits: Tuple[float, float, float, float],
             reference: Sequence[float]) -> Dict[str, Any]: ...
    def predict(self, state: Tuple[float, float, float],
                limits: Tuple[float, float, float, float],
                setpoints: Sequence[float]) -> np.ndarray: ...
    def reset(self) -> None: ...
    last_plan: np.ndarray
    fallbacks: int
