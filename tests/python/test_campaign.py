"""The campaign driver: matrix errors before any case, a 2-worker LocalCluster gives the rows of
the serial run, resume skips the finished cases, a worker killed mid-case loses nothing, the
shipped smoke matrix through `mla campaign`, and the operability tables against the rows."""
import json
import os
import shutil
import signal
import threading
import time

import pytest

from openmla.campaign import (MatrixError, load_matrix, parse_matrix, read_results, run_campaign,
                              tables, write_operability)
from openmla.campaign.runner import MACHINE_FIELDS

# Four short OLAF runs (the sea the OLAF can follow and a rougher one, two seeds): 40 s of
# simulated time each, too short to connect, long enough to be real closed-loop runs.
SMALL = """\
name: small
arms:
  olaf:
    base: olaf-sine
    scale: 4
    overrides: {duration_s: 40, procedure: {clearance_stops: true}, planning: {horizon: 8}}
sea: {period_kind: t1, vessels: parametric}
axes:
  hs_m: [0.15, 1.0]
  period_s: [9]
  heading_deg: [90]
  arm: [olaf]
  planner: [predictive]
  reference: [oracle]
  joints: [ideal]
  seeds: [1, 2]
"""


def write(tmp_path, text, name="m.yaml"):
    path = tmp_path / name
    path.write_text(text)
    return str(path)


def comparable(rows):
    return {k: {f: v for f, v in r.items() if f not in MACHINE_FIELDS} for k, r in rows.items()}


@pytest.mark.parametrize("edit, message", [
    (("  seeds: [1, 2]\n", "  seeds: [1, 2]\n  colour: [red]\n"), r"m\.yaml:\d+: axes\.colour: unknown key"),
    (("  period_s: [9]\n", "  period_s: []\n"), r"m\.yaml:10: axes\.period_s: empty axis"),
    (("  hs_m: [0.15, 1.0]\n", "  hs_m: [0.15, -1]\n"), r"m\.yaml:9: axes\.hs_m\[1\]: = -1 is out of range"),
    (("  planner: [predictive]\n", "  planner: [fast]\n"), r"m\.yaml:13: axes\.planner\[0\]: expected one of"),
    (("  seeds: [1, 2]\n", "  seeds: [1, 0x10]\n"), r"axes\.seeds\[1\]: expected a non-negative integer, got '0x10'"),
    (("  arm: [olaf]\n", "  arm: [dcma]\n"), r"axes\.arm\[0\]: expected one of olaf, got 'dcma'"),
    (("    base: olaf-sine\n", "    bas: olaf-sine\n"), r"arms\.olaf\.bas: unknown key"),
    (("duration_s: 40", "duration_s: 40, warp: 3"), r"arms\.olaf \(base olaf-sine\): case olaf-hs0\.15.*warp"),
    (("base: olaf-sine", "base: olaf-nowhere"), r"olaf-nowhere"),
])
def test_matrix_errors_are_named_before_any_case(tmp_path, edit, message):
    path = write(tmp_path, SMALL.replace(*edit))
    assert SMALL.replace(*edit) != SMALL
    out = tmp_path / "out"
    with pytest.raises(MatrixError, match=message):
        run_campaign(path, str(out), serial=True)
    assert not (out / "results.jsonl").exists()


def test_cases_and_their_scenarios():
    m = parse_matrix(SMALL, "small.yaml")
    cases = list(m.cases())
    assert [c.id for c in cases] == [
        "olaf-hs0.15-t9-dir90-predictive-oracle-ideal-seed1",
        "olaf-hs0.15-t9-dir90-predictive-oracle-ideal-seed2",
        "olaf-hs1-t9-dir90-predictive-oracle-ideal-seed1",
        "olaf-hs1-t9-dir90-predictive-oracle-ideal-seed2"]
    text = m.scenario_text(cases[2])
    assert "base: olaf-sine\n" in text
    assert "motion: {type: sea, hs_m: 1.0, period_s: 9.0, period_kind: t1, direction_deg: 90.0, scale: 4.0, vessels: parametric}" in text
    assert "planning: {horizon: 8, planner: predictive, reference: oracle}" in text
    assert "procedure: {clearance_stops: true}" in text


def test_case_metrics_against_the_run():
    import numpy as np
    from openmla import sim
    from openmla.campaign.runner import run_case, true_targets

    m = parse_matrix(SMALL.replace("duration_s: 40", "duration_s: 150").replace(
        "clearance_stops: true", "clearance_stops: false"), "small.yaml")
    case = next(m.cases())  # Hs 0.15: the sea the OLAF can follow
    row = run_case(case.params(), m.scenario_text(case))
    scenario = sim.parse_connection_scenario(m.scenario_text(case), "x", case.seed)
    run = sim.run_connection(scenario)
    metrics = row["metrics"]
    assert metrics["connected"] and metrics["pursuit_error_max_m"] == run.metrics["pursuit_error_max_m"]
    s = run.series
    window = np.flatnonzero(np.isin(s["phase"], [sim.PHASES.index("pursuit"), sim.PHASES.index("approach")]))
    err = s["coupler_error_m"][window]
    assert metrics["pursuit_error_p95_m"] == np.percentile(err, 95) <= err.max()
    clamp = np.flatnonzero(s["phase"] == sim.PHASES.index("clamped"))[0]
    assert metrics["time_to_connect_s"] == s["t"][clamp]
    assert any(abs(t - s["t"][clamp] + scenario.controller_period_s) < 1e-9 or abs(t - s["t"][clamp]) < 0.031
               for t, what in run.events if "-> clamped" in what)
    # The true targets: the controller's (measured poses) within their noise and latency, and
    # within every joint limit on this sea (scenarios/olaf-followable-sea.yaml).
    q = true_targets(scenario.arm_model(), s, window[0], window[-1])
    assert np.max(np.abs(q - s["q_target"][:, window[0]:window[-1] + 1])) < 0.01
    assert metrics["target_within_limits_fraction"] == 1.0


def test_two_workers_give_the_serial_rows_and_resume_skips_finished(tmp_path):
    path = write(tmp_path, SMALL)
    serial, parallel = tmp_path / "serial", tmp_path / "parallel"
    assert run_campaign(path, str(serial), serial=True)["done"] == 4
    counts = run_campaign(path, str(parallel), workers=2)
    assert counts == {"total": 4, "skipped": 0, "done": 4, "failed": 0}
    a, b = read_results(serial / "results.jsonl"), read_results(parallel / "results.jsonl")
    assert comparable(a) == comparable(b)
    assert len({r["worker"] for r in b.values()}) == 2
    for r in a.values():
        assert r["status"] == "ok" and r["metrics"]["limit_violations"] == 0
    # Resume: two rows kept, the third cut short by an interruption
    resumed = tmp_path / "resumed"
    resumed.mkdir()
    lines = (serial / "results.jsonl").read_text().splitlines(keepends=True)
    # (the third a whole row but for its newline: a write cut short all the same)
    (resumed / "results.jsonl").write_text(lines[0] + lines[1] + lines[2].rstrip("\n"))
    counts = run_campaign(path, str(resumed), serial=True)
    assert counts == {"total": 4, "skipped": 2, "done": 2, "failed": 0}
    rows = (resumed / "results.jsonl").read_text().splitlines()
    assert len(rows) == 4 and all(json.loads(r) for r in rows)
    assert comparable(read_results(resumed / "results.jsonl")) == comparable(a)
    assert run_campaign(path, str(resumed), serial=True)["done"] == 0
    # A damaged file is named, not overwritten.
    damaged = tmp_path / "damaged"
    damaged.mkdir()
    (damaged / "results.jsonl").write_text(lines[0] + "garbage\n" + lines[1])
    with pytest.raises(ValueError, match=r"results\.jsonl:2: not a result row: 'garbage'"):
        run_campaign(path, str(damaged), serial=True)
    assert (damaged / "results.jsonl").read_text() == lines[0] + "garbage\n" + lines[1]


def test_a_running_cluster_by_its_address(tmp_path):
    from distributed import LocalCluster

    path = write(tmp_path, SMALL.replace("hs_m: [0.15, 1.0]", "hs_m: [0.15]"))
    serial = tmp_path / "serial"
    run_campaign(path, str(serial), serial=True)
    with LocalCluster(n_workers=1, threads_per_worker=1, processes=True, host="127.0.0.1",
                      dashboard_address=None) as cluster:
        out = tmp_path / "remote"
        counts = run_campaign(path, str(out), scheduler=cluster.scheduler_address)
    assert counts["done"] == 2 and counts["failed"] == 0
    assert comparable(read_results(out / "results.jsonl")) == comparable(
        read_results(serial / "results.jsonl"))


def test_a_worker_killed_mid_case_loses_nothing(tmp_path, monkeypatch):
    path = write(tmp_path, SMALL.replace("duration_s: 40", "duration_s: 120"))
    trace = tmp_path / "trace"
    trace.mkdir()
    monkeypatch.setenv("MLA_CAMPAIGN_TRACE", str(trace))
    out = tmp_path / "out"
    result = {}
    t = threading.Thread(target=lambda: result.update(run_campaign(path, str(out), workers=2)))
    t.start()
    deadline = time.monotonic() + 120
    victim = None
    while victim is None and time.monotonic() < deadline:
        started = sorted(trace.iterdir())
        if started:
            case, pid = started[0].name.rsplit(".", 2)[:2]
            victim = (case, int(pid))
        time.sleep(0.05)
    assert victim, "no case started"
    os.kill(victim[1], signal.SIGKILL)
    t.join(timeout=300)
    assert not t.is_alive()
    assert result == {"total": 4, "skipped": 0, "done": 4, "failed": 0}
    rows = read_results(out / "results.jsonl")
    assert len(rows) == 4 and all(r["status"] == "ok" for r in rows.values())
    row = rows[victim[0]]
    assert not row["worker"].endswith(f":{victim[1]}")  # ran again in another process
    runs = [p.name for p in trace.iterdir() if p.name.startswith(victim[0] + ".")]
    assert len(runs) >= 2


def test_operability_tables_from_rows(tmp_path):
    def row(hs, t, seed, connected, ttc, p95, within):
        return {"case": f"c{hs}-{t}-{seed}", "status": "ok", "params": {
            "arm": "olaf", "hs_m": hs, "period_s": t, "heading_deg": 90.0, "planner": "predictive",
            "reference": "oracle", "joints": "ideal", "seed": seed},
            "metrics": {"connected": connected, "time_to_connect_s": ttc if connected else None,
                        "pursuit_error_p95_m": p95, "target_within_limits_fraction": within}}

    rows = [row(0.5, 8, s, True, 60 + s, 0.002 * s, 1.0) for s in range(1, 6)]
    rows += [row(1.0, 8, s, s <= 4, 70 + s, 0.01, 0.9) for s in range(1, 6)]  # 80 %
    rows += [row(1.5, 8, s, s <= 2, 90, 0.05, 0.5) for s in range(1, 6)]  # 40 %
    rows += [row(0.5, 10, s, s == 1, 80, 0.02, 0.7) for s in range(1, 6)]  # 20 %
    rows += [row(1.0, 10, s, True, 80, 0.02, 0.7) for s in range(1, 6)]  # above a failed cell
    rows.append({"case": "failed", "status": "failed", "error": "RuntimeError: x", "metrics": None,
                 "params": dict(rows[0]["params"], seed=9)})
    (t,) = tables(rows, threshold=0.8)
    assert t["hs_m"] == [0.5, 1.0, 1.5] and t["period_s"] == [8, 10]
    c = t["cells"][(0.5, 8)]
    assert c["success_rate"] == 1.0 and c["failed_runs"] == 1 and c["seeds"] == 6
    assert c["time_to_connect_median_s"] == 63
    assert c["pursuit_error_p95_median_m"] == pytest.approx(0.006)
    assert t["cells"][(1.0, 8)]["success_rate"] == pytest.approx(0.8)
    assert t["limiting_hs_m"] == {8: 1.0, 10: None}
    campaign = tmp_path / "c"
    campaign.mkdir()
    (campaign / "results.jsonl").write_text("".join(json.dumps(r) + "\n" for r in rows))
    written = write_operability(str(campaign), 0.8)
    names = {os.path.basename(p) for p in written}
    assert {"operability.json", "operability.md", "report.html"} <= names
    assert sum(n.endswith(".svg") for n in names) == 4
    page = (campaign / "operability" / "report.html").read_text()
    assert page.count("<svg") == 4 and "Limiting Hs per period: 8 s: 1 m, 10 s: none" in page


def test_smoke_campaign_through_the_cli(mla, source_dir, tmp_path):
    matrix = os.path.join(source_dir, "campaigns", "smoke.yaml")
    out = tmp_path / "smoke"
    r = mla("campaign", "run", "--matrix", matrix, "--out", out, "--workers", 2)
    assert "dashboard" in r.stdout and "ETA" in r.stdout
    rows = read_results(out / "results.jsonl")
    assert len(rows) == len(list(load_matrix(matrix).cases()))
    assert all(r["status"] == "ok" for r in rows.values())
    followable = [r for r in rows.values() if r["params"]["hs_m"] == 0.15]
    assert followable and all(r["metrics"]["connected"] for r in followable)
    rough = [r for r in rows.values() if r["params"]["hs_m"] == 1.0]
    assert rough and not any(r["metrics"]["connected"] for r in rough)
    again = mla("campaign", "run", "--matrix", matrix, "--out", out, "--serial")
    assert f"{len(rows)} already in" in again.stdout and "0 to run" in again.stdout
    op = mla("campaign", "operability", out)
    assert "limiting Hs per period" in op.stdout
    assert (out / "operability" / "report.html").exists()
    bad = mla("campaign", "run", "--matrix", tmp_path / "missing.yaml", "--out", out, check=False)
    assert bad.returncode == 2 and "missing.yaml" in bad.stderr
