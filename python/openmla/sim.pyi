"""Type stubs of openmla.sim (see sim.py and docs/python.md)."""
from typing import Any, Dict, List, NamedTuple, Optional, Tuple, Union

import numpy as np
import numpy.typing as npt

from .kin import ArmModel

PHASES: List[str]
ALARM_CAUSES: List[str]
ACTUATED_JOINTS: Tuple[str, str, str, str]

class _Scenario:
    name: str
    arm: str
    seed: int
    duration_s: float
    controller_period_s: float
    joints: str
    joint_limits: List[Tuple[float, float, float, float]]
    horizon: int
    planning_period_s: float
    def arm_model(self) -> ArmModel: ...

class ConnectionScenario(_Scenario):
    planner: str
    reference: str
    def with_overrides(self, *, joints: Optional[str] = None, duration_s: Optional[float] = None,
                       horizon: Optional[int] = None,
                       steps: Optional[int] = None) -> ConnectionScenario: ...

class PursuitScenario(_Scenario):
    warmup_s: float
    def with_overrides(self, *, joints: Optional[str] = None, duration_s: Optional[float] = None,
                       horizon: Optional[int] = None,
                       steps: Optional[int] = None) -> PursuitScenario: ...

def builtin_connection_scenario_names() -> List[str]: ...
def builtin_pursuit_scenario_names() -> List[str]: ...
def load_connection_scenario(name_or_path: str, seed: Optional[int] = None,
                             data_dir: str = "") -> ConnectionScenario: ...
def parse_connection_scenario(text: str, source: str = "<text>", seed: Optional[int] = None,
                              data_dir: str = "") -> ConnectionScenario: ...
def load_pursuit_scenario(name_or_path: str, seed: Optional[int] = None,
                          data_dir: str = "") -> PursuitScenario: ...
def parse_pursuit_scenario(text: str, source: str = "<text>", seed: Optional[int] = None,
                           data_dir: str = "") -> PursuitScenario: ...
def target_demand(q_target: npt.ArrayLike, dt_s: float,
                  limits: List[Tuple[float, float, float, float]],
                  first: int = 0) -> Dict[str, Any]: ...

class Run(NamedTuple):
    metrics: Dict[str, Any]
    series: Dict[str, np.ndarray]
    events: List[Any]

def run_connection(scenario: Union[str, ConnectionScenario], seed: Optional[int] = None, *,
                   joints: Optional[str] = None, data_dir: str = "") -> Run: ...
def run_pursuit(scenario: Union[str, PursuitScenario], planner: str = "predictive",
                reference: str = "oracle", seed: Optional[int] = None, *,
                duration_s: Optional[float] = None, horizon: Optional[int] = None,
                steps: Optional[int] = None, joints: Optional[str] = None,
                predictor: str = "linear", model: str = "", data_dir: str = "") -> Run: ...
