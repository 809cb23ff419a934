"""Running a campaign on Dask distributed (docs/campaign.md): one closed-loop connection per case,
one row per case in DIR/results.jsonl written as it completes, resume from that file, progress on
the console.

A case whose simulation raises is a row with status "failed" and the error. A worker that dies
mid-case (killed, out of memory) loses nothing: the scheduler runs the case again on another
worker (up to distributed.scheduler.allowed-failures times; beyond, the case is recorded as
failed with the KilledWorker error).
"""
import json
import math
import os
import socket
import sys
import time

import numpy as np

from .matrix import Case, check_scenarios, load_matrix

RESULTS = "results.jsonl"
# Excluded from a comparison of two runs of the same case (they measure the machine).
MACHINE_FIELDS = ("wall_s", "worker")


def _rotation(rpy):
    # R = Rz(yaw) Ry(pitch) Rx(roll), the series' convention (kin::rpy_from_rotation).
    r, p, y = rpy
    cr, sr, cp, sp, cy, sy = np.cos(r), np.sin(r), np.cos(p), np.sin(p), np.cos(y), np.sin(y)
    return np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                     [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                     [-sp, cp * sr, cp * cr]])


def true_targets(arm, series, first, last):
    """The joint targets of the true manifold poses (phi, alpha, beta, gamma; (4, N) [rad]) over
    the cycles first..last: the IK of X_t = X_m + d_p y_0 (eq. 1.1) at the FLNG's attitude. The
    controller's own targets come from the measured poses, whose noise dominates their third
    derivative. None when a target has no IK solution."""
    from .. import kin

    q = np.empty((4, last - first + 1))
    for k, i in enumerate(range(first, last + 1)):
        X_0m = np.eye(4)
        X_0m[:3, :3] = _rotation(series["manifold_rpy"][i])
        X_0m[:3, 3] = series["manifold_p0"][i]
        X_t = kin.target_in_front_of_manifold(X_0m, float(series["target_distance_m"][i]))
        try:
            r = kin.ik(arm, X_t, tuple(series["flng_rpy"][i]))
        except kin.IkError:
            return None
        q[:, k] = r["joints_rad"][[0, 1, 2, 4]]
    return q


def case_metrics(run, limits, period_s, arm):
    """The campaign's metrics of one connection run: those of metrics.json the operability
    tables need, the time to connect, the p95 of the pursuit error and the share of the pursuit
    during which every joint target (of the true manifold poses) is within its limits."""
    from .. import sim

    m = run.metrics
    s = run.series
    phase = s["phase"]
    pursuit, approach, clamped = (sim.PHASES.index(p) for p in ("pursuit", "approach", "clamped"))
    window = np.flatnonzero((phase == pursuit) | (phase == approach))
    out = {k: m.get(k) for k in ("connected", "coupler_error_at_clamp_m", "pursuit_error_max_m",
                                 "final_phase", "stops", "limit_violations", "generator_failures",
                                 "ik_failures", "fallbacks", "simulated_s", "tolerance_m",
                                 "clearance_min_m")}
    clamp = np.flatnonzero(phase == clamped)
    out["time_to_connect_s"] = float(s["t"][clamp[0]]) if clamp.size else None
    if window.size:
        err = s["coupler_error_m"][window]
        out["pursuit_error_p95_m"] = float(np.percentile(err, 95))
        first, last = int(window[0]), int(window[-1])
        q = true_targets(arm, s, first, last) if last - first >= 4 else None
        if q is not None:  # central differences up to the jerk need five samples
            demand = sim.target_demand(q, period_s, limits)
            out["target_within_limits_fraction"] = demand["within_limits_fraction"]
        else:
            out["target_within_limits_fraction"] = None
    else:
        out["pursuit_error_p95_m"] = None
        out["target_within_limits_fraction"] = None
    return out


def run_case(params, scenario_text, trace_dir=None):
    """Runs one case (on a worker): returns its result row. Never raises for a simulation
    error: the row then has status "failed" and the error's text."""
    from .. import sim

    case = Case(**params)
    worker = f"{socket.gethostname()}:{os.getpid()}"
    if trace_dir:
        # Lets the tests see which worker process runs which case.
        with open(os.path.join(trace_dir, f"{case.id}.{os.getpid()}.started"), "w"):
            pass
    start = time.perf_counter()
    row = {"case": case.id, "params": case.params(), "status": "ok", "error": None}
    try:
        scenario = sim.parse_connection_scenario(scenario_text, f"case {case.id}", case.seed)
        run = sim.run_connection(scenario)
        row["metrics"] = case_metrics(run, scenario.joint_limits, scenario.controller_period_s,
                                      scenario.arm_model())
    except Exception as e:  # recorded, not lost: the row says what went wrong
        row["status"] = "failed"
        row["error"] = f"{type(e).__name__}: {e}"
        row["metrics"] = None
    row["wall_s"] = time.perf_counter() - start
    row["worker"] = worker
    return row


def read_results(path):
    """The rows of a results file, by case id. A last line without its newline is a write that
    was interrupted (each row is written with its newline at once): it is not a row, and its
    case runs again. Any other line that is not a row is an error naming it."""
    rows = {}
    if not os.path.exists(path):
        return rows
    with open(path, encoding="utf-8") as f:
        lines = f.read().split("\n")
    for i, line in enumerate(lines[:-1]):  # lines[-1]: "" or the interrupted write
        try:
            row = json.loads(line)
            rows[row["case"]] = row
        except (ValueError, KeyError, TypeError):
            raise ValueError(f"{path}:{i + 1}: not a result row: {line[:80]!r}") from None
    return rows


def _drop_interrupted_write(path):
    # So that the next row starts on a line of its own.
    with open(path, "rb") as f:
        data = f.read()
    if data and not data.endswith(b"\n"):
        with open(path, "r+b") as f:
            f.truncate(data.rfind(b"\n") + 1)


def _format_s(s):
    if s is None or not math.isfinite(s):
        return "?"
    s = int(round(s))
    return f"{s // 3600}h{(s % 3600) // 60:02d}m{s % 60:02d}s" if s >= 3600 else f"{s // 60}m{s % 60:02d}s"


class Progress:
    """Done, failed, remaining, rate and ETA on one line per completed case."""

    def __init__(self, total, already, stream):
        self.total, self.already, self.stream = total, already, stream
        self.done = self.failed = 0
        self.start = time.monotonic()

    def update(self, row):
        self.done += 1
        if row["status"] != "ok":
            self.failed += 1
        elapsed = time.monotonic() - self.start
        rate = self.done / elapsed if elapsed > 0 else float("nan")
        remaining = self.total - self.already - self.done
        eta = remaining / rate if rate > 0 else None
        print(f"[{self.already + self.done}/{self.total}] {row['case']}: {row['status']} | done "
              f"{self.done}, failed {self.failed}, remaining {remaining}, rate "
              f"{60 * rate:.1f} cases/min, ETA {_format_s(eta)}", file=self.stream, flush=True)


def run_campaign(matrix_path, out_dir, workers=2, scheduler=None, serial=False,
                 retry_failed=False, stream=sys.stdout, cluster_timeout_s=60):
    """Runs every case of the matrix that DIR/results.jsonl does not hold yet. Returns the
    counts (total, skipped, done, failed). Errors in the matrix or the output folder are raised
    before any case runs."""
    matrix = load_matrix(matrix_path)
    check_scenarios(matrix)
    os.makedirs(out_dir, exist_ok=True)
    probe = os.path.join(out_dir, ".write-test")
    try:
        with open(probe, "w") as f:
            f.write("ok")
        os.remove(probe)
    except OSError as e:
        raise ValueError(f"--out {out_dir}: cannot write there: {e}") from None
    results = os.path.join(out_dir, RESULTS)
    rows = read_results(results)
    if os.path.exists(results):
        _drop_interrupted_write(results)
    with open(matrix_path, encoding="utf-8") as f:
        matrix_text = f.read()
    with open(os.path.join(out_dir, "matrix.yaml"), "w", encoding="utf-8") as f:
        f.write(matrix_text)
    cases = list(matrix.cases())
    finished = {cid for cid, r in rows.items() if r["status"] == "ok" or not retry_failed}
    pending = [c for c in cases if c.id not in finished]
    skipped = len(cases) - len(pending)
    print(f"campaign {matrix.name}: {len(cases)} cases, {skipped} already in {results}, "
          f"{len(pending)} to run", file=stream, flush=True)
    progress = Progress(len(cases), skipped, stream)
    trace = os.environ.get("MLA_CAMPAIGN_TRACE")
    with open(results, "a", encoding="utf-8") as out:
        def record(row):
            out.write(json.dumps(row, sort_keys=True) + "\n")
            out.flush()
            os.fsync(out.fileno())
            progress.update(row)

        if not pending:
            pass
        elif serial:
            for c in pending:
                record(run_case(c.params(), matrix.scenario_text(c), trace))
        else:
            _run_on_dask(matrix, pending, workers, scheduler, record, stream, trace,
                         cluster_timeout_s)
    print(f"campaign {matrix.name}: {progress.done} run ({progress.failed} failed), {skipped} "
          f"skipped, in {_format_s(time.monotonic() - progress.start)}", file=stream, flush=True)
    return {"total": len(cases), "skipped": skipped, "done": progress.done,
            "failed": progress.failed}


def _run_on_dask(matrix, pending, workers, scheduler, record, stream, trace, timeout_s):
    import dask
    from distributed import Client, LocalCluster, as_completed

    cluster = None
    with dask.config.set({"distributed.worker.daemon": False,
                          "distributed.scheduler.allowed-failures": 3}):
        if scheduler:
            client = Client(scheduler, timeout=timeout_s)
        else:
            # Embedded cluster on the loopback only: one single-threaded process per worker
            # (the simulations are single-threaded and release the GIL).
            cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                                   host="127.0.0.1", dashboard_address="127.0.0.1:0",
                                   silence_logs=40)
            client = Client(cluster, timeout=timeout_s)
        try:
            print(f"dask: scheduler {client.scheduler.address}, {len(client.nthreads())} "
                  f"worker(s), dashboard {client.dashboard_link}", file=stream, flush=True)
            futures = [client.submit(run_case, c.params(), matrix.scenario_text(c), trace,
                                     key=f"case-{c.id}", pure=False) for c in pending]
            by_key = {f.key: c for f, c in zip(futures, pending)}
            for future in as_completed(futures):
                case = by_key[future.key]
                try:
                    row = future.result()
                except Exception as e:  # the scheduler gave up on the case (KilledWorker)
                    row = {"case": case.id, "params": case.params(), "status": "failed",
                           "error": f"{type(e).__name__}: {e}", "metrics": None,
                           "wall_s": None, "worker": None}
                record(row)
                future.release()
        finally:
            client.close()
            if cluster is not None:
                cluster.close()
