"""The pursuit and the closed-loop connection simulations (the thesis, Sec. 5.1 and 5.3).

`run_connection(scenario, seed)` is `mla run`: it returns the metrics (the dict of metrics.json),
the time series (numpy arrays; joint arrays have shape (4, N), rows phi, alpha, beta, gamma) and
the events. `run_pursuit(...)` is `mla pursuit`. A scenario is a built-in name, a scenario file
(docs/sim.md) or a scenario object from load_*/parse_*; a scenario error is a ValueError naming
the file, the line and the key. The simulations release the GIL.
"""
import json
from typing import NamedTuple

from ._openmla import sim as _module
from ._export import export as _export

__all__ = _export(_module, globals()) + ["Run", "run_connection", "run_pursuit"]
_run_connection = _module._run_connection
_run_pursuit = _module._run_pursuit
load_connection_scenario = _module.load_connection_scenario
load_pursuit_scenario = _module.load_pursuit_scenario


class Run(NamedTuple):
    """A simulation's outputs: metrics (dict), series (dict of numpy arrays), events."""

    metrics: dict
    series: dict
    events: list


def _scenario(kind, scenario, seed, data_dir):
    if isinstance(scenario, str):
        loader = load_connection_scenario if kind == "connection" else load_pursuit_scenario
        return loader(scenario, seed, data_dir)
    if seed is not None and seed != scenario.seed:
        raise ValueError(
            f"seed = {seed}: the scenario object was built with seed {scenario.seed}; give the "
            "seed when loading or parsing it (the sea is built with it)")
    return scenario


def run_connection(scenario, seed=None, *, joints=None, data_dir=""):
    """Runs the closed-loop connection of `scenario` (name, file or ConnectionScenario) with
    `seed` (None: the scenario's); `joints` ('hydraulic' or 'ideal') as `mla run --joints`.
    Returns Run(metrics, series, events): metrics as in metrics.json; series t [s], phase and
    alarm codes (PHASES), target_distance_m, coupler_error_m, manifold_distance_m, clearance_m
    (true), the controller's clearance_estimate_m, clearance_stop_distance_m and
    clearance_closing_m [m], q_target, q_ref, q [rad] (4, N), coupler_p0, manifold_p0 [m] and manifold_rpy, flng_rpy
    [rad] (N, 3); events [(t_s, text)]."""
    s = _scenario("connection", scenario, seed, data_dir)
    if joints is not None:
        s = s.with_overrides(joints=joints)
    text, series, events = _run_connection(s)
    return Run(json.loads(text), series, events)


def run_pursuit(scenario, planner="predictive", reference="oracle", seed=None, *,
                duration_s=None, horizon=None, steps=None, joints=None, predictor="linear",
                model="", data_dir=""):
    """Runs the pursuit as `mla pursuit --scenario ... --planner ... --reference ...` with the
    same optional flags (duration_s, horizon, steps, joints; predictor or model with
    reference='predicted'). Returns Run(metrics, series, events): metrics as in metrics.json;
    series t, x_err_m, q_target, q_ref, q, qd_ref, qdd_ref, setpoint (4, N), manifold_y_m,
    manifold_z_m."""
    if reference != "predicted" and (predictor != "linear" or model):
        raise ValueError("predictor and model apply only with reference='predicted'")
    s = _scenario("pursuit", scenario, seed, data_dir)
    if any(v is not None for v in (duration_s, horizon, steps, joints)):
        s = s.with_overrides(joints=joints, duration_s=duration_s, horizon=horizon, steps=steps)
    text, series, events = _run_pursuit(s, planner, reference, predictor, model)
    return Run(json.loads(text), series, events)
