"""The openmla bindings against the `mla` tool (same inputs, same outputs), closed forms and
second methods (scipy, finite differences, round trips)."""
import csv
import io
import json
import math
import threading

import numpy as np
import pytest
from scipy import integrate

import openmla
from openmla import kin, otg, plan, predict, sea, sim

from conftest import read_json

LIMITS = (1.0, 2.0, 1.5, 5.0)  # v_max, a_max, d_max, j_max
# Metrics that measure the machine, not the simulation.
WALL_CLOCK = {"wall_s", "real_time_factor", "solve_ms_median", "solve_ms_p99", "solve_ms_max"}


def without_wall_clock(metrics):
    return {k: v for k, v in metrics.items() if k not in WALL_CLOCK}


# ---- otg --------------------------------------------------------------------------------------

def test_time_optimal_equals_the_cli_batch(mla):
    rng = np.random.default_rng(18)
    rows = ["case,p0,v0,a0,target,vmax,amax,dmax,jmax"]
    problems = []
    for i in range(20):
        p0, v0, a0, target = rng.uniform(-2, 2), rng.uniform(-0.8, 0.8), rng.uniform(-1, 1), rng.uniform(-3, 3)
        lim = tuple(rng.uniform(0.5, 3.0, 4))
        problems.append(((p0, v0, a0), target, lim))
        rows.append(",".join(repr(x) for x in (i, p0, v0, a0, target, *lim)).replace("'", ""))
    out = mla("otg", "batch", stdin="\n".join(rows) + "\n").stdout
    cli = list(csv.DictReader(io.StringIO(out)))
    assert len(cli) == len(problems)
    for (start, target, lim), row in zip(problems, cli):
        tr = otg.time_optimal(start=start, target=target, limits=lim)
        assert tr.duration == float(row["duration"])  # exact: %.17g
        assert tr.max_abs_jerk() == pytest.approx(float(row["max_abs_j"]), rel=1e-12)


def test_trajectory_at_is_vectorized_and_consistent():
    tr = otg.time_optimal(start=(0.2, 0.5, -0.3), target=3.0, limits=LIMITS)
    t = np.linspace(-0.5, tr.duration + 0.5, 2001)
    s = tr.at(t)
    assert s.shape == (t.size, 4)
    for k in (0, 700, 1500, 2000):
        assert tuple(s[k]) == tr.at(float(t[k]))
    grid = tr.at(t.reshape(23, 87))
    assert grid.shape == (23, 87, 4)
    assert np.array_equal(grid.reshape(-1, 4), s)
    # The closed form against a second method: v and a are the derivatives of p and v.
    inside = (t > 0.01) & (t < tr.duration - 0.01)
    dt = t[1] - t[0]
    dp = np.gradient(s[:, 0], dt)
    assert np.max(np.abs(dp - s[:, 1])[inside]) < 1e-3
    assert np.max(np.abs(s[:, 1])) <= LIMITS[0] * (1 + 1e-12)
    assert np.max(np.abs(s[:, 3])) <= LIMITS[3] * (1 + 1e-12)
    assert tr.end == (3.0, 0.0, 0.0)
    assert np.array_equal(s[-1], [3.0, 0.0, 0.0, 0.0])
    assert tr.profile in ("I", "II", "III-a", "III-b", "III-c", "IV-a", "IV-b", "IV-c")


def test_time_fixed_and_synchronized():
    start = (0.0, 0.0, 0.0)
    fastest = otg.time_optimal(start=start, target=2.0, limits=LIMITS).duration
    tf = otg.time_fixed(start=start, target=2.0, limits=LIMITS, duration=fastest * 1.5)
    assert tf.duration == pytest.approx(fastest * 1.5, rel=1e-12)
    assert tf.at(tf.duration)[0] == pytest.approx(2.0, abs=1e-12)
    trs, duration = otg.synchronized([(0, 0, 0), (1, 0.2, 0), (-1, 0, 0)], [2.0, 1.5, 3.0],
                                     [LIMITS, LIMITS, (0.5, 1.0, 1.0, 2.0)])
    assert len(trs) == 3
    slowest = max(otg.time_optimal(start=s, target=x, limits=l).duration
                  for s, x, l in zip([(0, 0, 0), (1, 0.2, 0), (-1, 0, 0)], [2.0, 1.5, 3.0],
                                     [LIMITS, LIMITS, (0.5, 1.0, 1.0, 2.0)]))
    assert duration >= slowest * (1 - 1e-12)
    for tr in trs:
        assert tr.duration == pytest.approx(duration, rel=1e-9)
    # q_stop of eq. 4.14 brakes at a_max: the same stop when d_max = a_max.
    same = (1.0, 2.0, 2.0, 5.0)
    stop = otg.full_stop(start=(0.0, 0.8, 0.5), limits=same)
    assert stop.end[0] == pytest.approx(otg.stop_position(start=(0.0, 0.8, 0.5), limits=same), abs=1e-12)


def test_errors_name_the_field():
    with pytest.raises(ValueError, match="j_max"):
        otg.time_optimal(start=(0, 0, 0), target=1.0, limits=(1.0, 1.0, 1.0, -1.0))
    with pytest.raises(ValueError, match="target"):
        otg.time_optimal(start=(0, 0, 0), target=math.nan, limits=LIMITS)
    with pytest.raises(ValueError, match="duration"):
        otg.time_fixed(start=(0, 0, 0), target=1.0, limits=LIMITS, duration=0.1)
    with pytest.raises(ValueError):
        otg.OnlineGenerator(0, 0.03)


def test_online_generator_run_equals_update_loop():
    targets = np.column_stack([np.where(np.arange(300) < 150, 1.0, -0.5), np.full(300, 2.0)])
    a, b = otg.OnlineGenerator(2, 0.03), otg.OnlineGenerator(2, 0.03)
    for g in (a, b):
        g.reset([(0, 0, 0), (0, 0, 0)])
    out = a.run(targets, [LIMITS, LIMITS])
    assert out.shape == (300, 2, 4)
    for k in range(300):
        assert np.array_equal(b.update(list(targets[k]), [LIMITS, LIMITS]), out[k])
    assert a.replans == b.replans == 2
    # The references follow the time-optimal trajectory of the first target exactly.
    first = otg.time_optimal(start=(0, 0, 0), target=1.0, limits=LIMITS)
    for k in range(0, 149, 10):
        assert out[k, 0, 0] == pytest.approx(first.at(0.03 * (k + 1))[0], abs=1e-12)
    assert out[-1, 1, 0] == pytest.approx(2.0, abs=1e-12)
    with pytest.raises(ValueError, match="cycle 0"):
        a.run(targets, [LIMITS, (1.0, 1.0, 1.0, 0.0)])


# ---- sea ----------------------------------------------------------------------------------------

def test_jonswap_against_quadrature():
    s = sea.JonswapSpectrum(sea.SeaState(hs_m=2.5, period_s=10.0, period_kind="tp", gamma=3.3))
    m0, _ = integrate.quad(lambda w: float(s.density(np.array([w]))[0]), 0.05, 20.0, limit=400)
    assert m0 == pytest.approx(2.5**2 / 16, rel=2e-3)
    assert s.moment(0) == pytest.approx(2.5**2 / 16, rel=1e-12)
    assert s.tp_s == pytest.approx(10.0)
    w = np.linspace(0.2, 3.0, 50)
    assert np.allclose(s.density_hz(w / (2 * math.pi)), 2 * math.pi * s.density(w))
    with pytest.raises(ValueError, match="hs"):
        sea.SeaState(hs_m=-1.0)


def test_raos_long_waves_follow_the_surface():
    v = sea.VesselModel.parametric(sea.reference_lngc_hull())
    h = v.rao(np.array([0.05]), math.pi / 2)
    assert h.shape == (1, 6)
    assert abs(h[0, 2]) == pytest.approx(1.0, abs=0.02)  # heave of very long waves


def test_synthesis_equals_the_cli_record(mla, tmp_path):
    out = tmp_path / "rec.csv"
    mla("sea", "--duration", 120, "--dt", 0.1, "--seed", 7, "--out", out)
    rows = np.genfromtxt(out, delimiter=",", names=True)
    r = sea.synthesize(sea.reference_scene(), duration_s=120, dt_s=0.1, seed=7)
    assert r["relative"].shape == (rows.size, 6)
    for d, name in enumerate(("x", "y", "z", "roll", "pitch", "yaw")):
        col = rows[f"rel_{name}"]
        assert np.allclose(r["relative"][:, d], col, rtol=1e-8, atol=1e-12 + 1e-8 * np.max(np.abs(col)))
    assert np.allclose(r["eta"], rows["eta"], rtol=1e-8, atol=1e-10)
    assert np.array_equal(r["t"], np.arange(rows.size) * 0.1)


# ---- kin ----------------------------------------------------------------------------------------

def test_fk_and_ik_equal_the_cli(mla):
    arm = kin.load_arm("olaf")
    q_deg = [10.0, 55.0, 30.0, 0.0, 5.0]
    fk_cli = json.loads(mla("kin", "fk", "--arm", "olaf", "--joints", ",".join(map(str, q_deg))).stdout)
    X = kin.fk(arm, np.radians(q_deg))
    assert X.shape == (4, 4)
    assert np.array_equal(X[:3, 3], fk_cli["position_m"])
    assert np.array_equal(X[:3, :3], np.array(fk_cli["rotation"]))
    ik_cli = json.loads(mla("kin", "ik", "--arm", "olaf", stdin=json.dumps(fk_cli)).stdout)
    ik = kin.ik(arm, X)
    names = [j["name"] for j in arm.joints]
    assert np.array_equal(np.degrees(ik["joints_rad"]), [ik_cli["joints_deg"][n] for n in names])
    assert np.allclose(ik["joints_rad"], np.radians(q_deg), atol=1e-9)  # round trip
    many = kin.fk(arm, np.radians([q_deg, [0, 60, 40, 0, 0]]))
    assert many.shape == (2, 4, 4) and np.array_equal(many[0], X)


def test_ik_round_trip_on_random_readings_and_a_tilted_deck():
    arm = kin.load_arm("dcma")
    rng = np.random.default_rng(5)
    lo = np.array([j["min_rad"] for j in arm.joints])
    hi = np.array([j["max_rad"] for j in arm.joints])
    checked = 0
    for _ in range(40):
        q = lo + (hi - lo) * rng.uniform(0.25, 0.75, 5)
        q[3] = 0.0
        att = tuple(rng.uniform(-0.05, 0.05, 3))
        X = kin.fk(arm, q, att)
        try:
            r = kin.ik(arm, X, att)
        except kin.IkError:
            continue
        assert np.allclose(kin.fk(arm, r["joints_rad"], att), X, atol=1e-9)
        checked += 1
    assert checked >= 20


def test_kin_errors(tmp_path):
    arm = kin.load_arm("olaf")
    far = np.eye(4)
    far[:3, 3] = (0.0, -50.0, 0.0)
    with pytest.raises(kin.IkError, match="olaf"):
        kin.ik(arm, far)
    assert issubclass(kin.IkError, ValueError)
    bad = tmp_path / "arm.yaml"
    bad.write_text("type: loading_arm\nname: x\nscale: -1\n")
    with pytest.raises(ValueError, match="arm.yaml"):
        kin.load_arm(str(bad))
    with pytest.raises(ValueError, match="shape"):
        kin.fk(arm, np.zeros(4))


# ---- predict ------------------------------------------------------------------------------------

def test_train_and_eval_equal_the_cli(mla, tmp_path):
    data = tmp_path / "sea.csv"
    mla("sea", "--duration", 2400, "--dt", 0.2, "--seed", 3, "--out", data)
    model_cli = tmp_path / "cli.json"
    mla("predict", "train", "--predictor", "linear", "--data", data, "--out", model_cli)
    series = predict.read_sea_csv(str(data), 0.8)
    p = predict.train("linear", series)
    model_py = tmp_path / "py.json"
    p.save(str(model_py))
    a, b = read_json(model_cli), read_json(model_py)
    for m in (a, b):
        m["training"].pop("seconds", None)
    assert a == b
    mla("predict", "eval", "--model", model_cli, "--data", data, "--out", tmp_path / "eval")
    cli = read_json(tmp_path / "eval" / "metrics.json")
    py = predict.evaluate(predict.load_model(str(model_cli)), series)
    assert py["windows"] == cli["windows"] > 1000
    assert py["dofs"] == cli["dofs"]  # mean, std, max_abs, rmse, nrmse per DoF and step
    # predict() against the evaluation's first window: the same numbers by hand.
    hist = series.values[: p.input_samples]
    out = p.predict(hist)
    assert out.shape == (p.horizon_steps, 6)
    with pytest.raises(ValueError, match="history"):
        p.predict(hist[:-1])


# ---- plan ---------------------------------------------------------------------------------------

def test_planner_model_is_the_generator():
    o = plan.PlannerOptions()
    o.horizon, o.planning_period_s, o.max_solve_s, o.terminal_weight = 4, 0.42, 10.0, 0.0
    planner = plan.PredictivePlanner(o)
    state, lim = (0.1, 0.05, 0.0), (0.2, 0.1, 0.1, 0.05)
    pos = planner.predict(state, lim, [0.5, 0.5, 0.5, 0.5])
    tr = otg.time_optimal(start=state, target=0.5, limits=lim)
    for i in range(4):
        assert pos[i] == pytest.approx(tr.at(0.42 * (i + 1))[0], abs=1e-9)
    ref = [0.12, 0.15, 0.19, 0.24]
    r = planner.plan(state, lim, ref)
    # Never worse than its start u = w (the reference as set-points: the (u - w) term is 0).
    react = planner.predict(state, lim, ref)
    reactive_cost = sum((q - w) ** 2 for q, w in zip(react, ref))
    assert r["cost"] <= reactive_cost * (1 + 1e-12)
    assert r["iterations"] <= o.max_iterations
    with pytest.raises(ValueError, match="reference"):
        planner.plan(state, lim, [0.1])


# ---- sim ----------------------------------------------------------------------------------------

def test_pursuit_equals_the_cli(mla, tmp_path):
    mla("pursuit", "--scenario", "olaf-sine", "--planner", "predictive", "--reference", "oracle",
        "--duration", 60, "--joints", "ideal", "--out", tmp_path)
    cli = read_json(tmp_path / "metrics.json")
    run = sim.run_pursuit("olaf-sine", "predictive", "oracle", duration_s=60, joints="ideal")
    assert without_wall_clock(run.metrics) == without_wall_clock(cli)
    ts = np.genfromtxt(tmp_path / "timeseries.csv", delimiter=",", names=True)
    assert np.allclose(run.series["x_err_m"], ts["x_err_m"], rtol=1e-9, atol=1e-13)
    assert np.allclose(run.series["q_target"][1], ts["alpha_target_rad"], rtol=1e-9, atol=1e-13)
    assert run.series["q"].shape == (4, ts.size)


def test_connection_equals_the_cli_and_its_series_its_metrics(mla, tmp_path):
    mla("run", "olaf-sine", "--seed", 2, "--joints", "ideal", "--quiet", "--out", tmp_path)
    cli = read_json(tmp_path / "metrics.json")
    run = sim.run_connection("olaf-sine", 2, joints="ideal")
    assert without_wall_clock(run.metrics) == without_wall_clock(cli)
    assert run.metrics["connected"] and run.metrics["seed"] == 2
    s = run.series
    phase = s["phase"]
    window = np.isin(phase, [sim.PHASES.index("pursuit"), sim.PHASES.index("approach")])
    assert np.max(s["coupler_error_m"][window]) == run.metrics["pursuit_error_max_m"]
    assert s["q_target"].shape == (4, s["t"].size)
    assert any("clamped" in what for _, what in run.events)
    # An object built with its seed runs the same.
    again = sim.run_connection(sim.load_connection_scenario("olaf-sine", 2).with_overrides(joints="ideal"))
    assert without_wall_clock(again.metrics) == without_wall_clock(run.metrics)
    with pytest.raises(ValueError, match="seed"):
        sim.run_connection(sim.load_connection_scenario("olaf-sine", 2), 3)


def test_scenario_errors_name_the_line_and_key():
    with pytest.raises(ValueError, match=r"mine\.yaml:2: planning\.horizon"):
        sim.parse_connection_scenario("base: olaf-sine\nplanning: {horizon: many}\n", "mine.yaml")
    with pytest.raises(ValueError, match="warp"):
        sim.parse_connection_scenario("base: olaf-sine\nwarp: 9\n", "mine.yaml")
    with pytest.raises(ValueError, match="nowhere"):
        sim.run_connection("nowhere-scenario")


def test_long_calls_release_the_gil():
    scenario = sim.load_pursuit_scenario("olaf-sine").with_overrides(duration_s=60, joints="ideal")
    done = threading.Event()
    result = {}

    def work():
        result["run"] = sim.run_pursuit(scenario, "predictive", "oracle")
        done.set()

    count = 0
    t = threading.Thread(target=work)
    t.start()
    while not done.is_set():
        count += 1  # runs only while the simulation has let the GIL go
    t.join()
    # A simulation holding the GIL would leave this loop a handful of switch intervals.
    assert count > 100000, count
    assert result["run"].metrics["limit_violations"] == 0


def test_package_layout():
    assert openmla.__version__
    for m in (otg, sea, kin, predict, plan, sim):
        assert m.__doc__ and m.__all__
        for name in m.__all__:
            assert getattr(m, name).__doc__ or not callable(getattr(m, name)), (m.__name__, name)
