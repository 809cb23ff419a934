"""Hardware-in-the-loop tests: `mla plant serve` (the PLC/arm simulator) and `mla control` (the
controller) as two processes on loopback, on one time scale K (MLA_HIL_TIME_SCALE, default 5).
Every process is started and stopped by its test and bounded in time.

usage: hil_test.py MLA OUT_DIR -k CASE   (pytest options after OUT_DIR)
"""
import csv
import json
import math
import os
import re
import signal
import subprocess
import sys
import threading
import time

import pytest

MLA = os.environ.get("MLA_BINARY", "")
OUT = os.environ.get("MLA_HIL_OUT", "")
HERE = os.path.dirname(os.path.abspath(__file__))
K = float(os.environ.get("MLA_HIL_TIME_SCALE", "5"))
OLAF = os.path.join(HERE, "olaf-sine-predicted.yaml")
DCMA = "dcma-sine-predicted"
CYCLE_S = 0.03
STATION_RATE_HZ = 10.0  # the DCMA scenarios' total station


class Process:
    """A child process whose output lines are collected by a thread (nothing blocks on a pipe)."""

    def __init__(self, args, name):
        self.name = name
        self.lines = []
        self.lock = threading.Lock()
        self.proc = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                     text=True, bufsize=1)
        threading.Thread(target=self._read, daemon=True).start()

    def _read(self):
        for line in self.proc.stdout:
            with self.lock:
                self.lines.append(line.rstrip("\n"))

    def wait_for(self, pattern, timeout_s):
        """The first output line matching `pattern` (a regex), waiting at most timeout_s."""
        deadline = time.monotonic() + timeout_s
        regex = re.compile(pattern)
        while time.monotonic() < deadline:
            with self.lock:
                for line in self.lines:
                    if regex.search(line):
                        return line
            if self.proc.poll() is not None:
                time.sleep(0.1)  # the reader's last lines
                with self.lock:
                    found = [l for l in self.lines if regex.search(l)]
                if found:
                    return found[0]
                raise AssertionError(f"{self.name} exited ({self.proc.returncode}) before "
                                     f"/{pattern}/:\n" + self.output())
            time.sleep(0.05)
        raise AssertionError(f"{self.name}: no /{pattern}/ within {timeout_s} s:\n" + self.output())

    def output(self):
        with self.lock:
            return "\n".join(self.lines[-40:])

    def stop(self, sig=signal.SIGTERM, timeout_s=30):
        if self.proc.poll() is None:
            self.proc.send_signal(sig)
        try:
            return self.proc.wait(timeout=timeout_s)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()
            raise AssertionError(f"{self.name} did not stop within {timeout_s} s")


@pytest.fixture
def procs():
    started = []
    yield started
    for p in started:
        if p.proc.poll() is None:
            p.proc.kill()
            p.proc.wait()


def folder(name):
    path = os.path.join(OUT, name)
    os.makedirs(path, exist_ok=True)
    return path


def metrics(path):
    with open(os.path.join(path, "metrics.json")) as f:
        return json.load(f)


def events(path):
    rows = []
    with open(os.path.join(path, "events.csv")) as f:
        next(f)
        for line in f:
            t, what = line.rstrip("\n").split(",", 1)
            rows.append((float(t), what.strip('"')))
    return rows


def start_plant(procs, scenario, out=None, extra=()):
    args = [MLA, "plant", "serve", "--scenario", scenario, "--modbus", "127.0.0.1:0",
            "--total-station", "127.0.0.1:0", "--imu", "127.0.0.1:0", "--time-scale", str(K)]
    if out:
        args += ["--out", out]
    p = Process(args + list(extra), "plant")
    procs.append(p)
    line = p.wait_for(r"^listening:", 180)
    ports = dict(zip(("modbus", "total_station", "imu"), re.findall(r"127\.0\.0\.1:\d+", line)))
    return p, ports


def start_controller(procs, scenario, ports, out, name="controller"):
    p = Process([MLA, "control", "--scenario", scenario, "--modbus", ports["modbus"],
                 "--total-station", ports["total_station"], "--imu", ports["imu"],
                 "--time-scale", str(K), "--no-real-time", "--out", out], name)
    procs.append(p)
    return p


def start_proxy(procs, target, mode):
    """A relay to `target` that corrupts the server's bytes (`mode`) once sent SIGUSR1."""
    p = Process([sys.executable, os.path.join(HERE, "corrupting_proxy.py"), "0", target, mode],
                "proxy")
    procs.append(p)
    port = p.wait_for(r"^listening \d+", 20).split()[1]
    return p, "127.0.0.1:" + port


def phase_time(rows, arrow):
    found = [t for t, what in rows if arrow in what]
    assert found, f"no '{arrow}' in the events: {rows}"
    return found[0]


def manifold_travel_before_clamp(path, span_s):
    """How far the manifold moved [m] over the span_s before the clamp closed, from a run's
    timeseries.csv (the simulator's record: the true manifold)."""
    with open(os.path.join(path, "timeseries.csv")) as f:
        rows = list(csv.DictReader(f))
    last = next(i for i, r in enumerate(rows) if r["phase"] == "clamped") - 1
    t_clamp = float(rows[last]["t"])
    first = min(range(last + 1), key=lambda i: abs(float(rows[i]["t"]) - (t_clamp - span_s)))
    at = lambda r: [float(r["manifold_" + a + "_m"]) for a in "xyz"]
    return math.dist(at(rows[last]), at(rows[first]))


def test_dcma_connection_matches_the_in_process_run(procs):
    """The DCMA sine connection over Modbus TCP and the sensor links: connected; the error at the
    clamp within 2x the in-process run's (mla run) on the same scenario, plus, for the simulator's
    true error, the manifold's travel over the delay the links add to the loop: the encoders
    read and the command written once a cycle each (two PLC cycles), and a station measurement
    waiting for its request (a third of its period: the controller asks three times per
    measurement)."""
    scenario = "dcma-sine-predicted"
    inproc = folder("dcma_inprocess")
    subprocess.run([MLA, "run", scenario, "--quiet", "--out", inproc], check=True, timeout=600,
                   stdout=subprocess.DEVNULL)
    reference = metrics(inproc)
    plant_out, ctrl_out = folder("dcma_plant"), folder("dcma_controller")
    plant, ports = start_plant(procs, scenario, plant_out)
    ctrl = start_controller(procs, scenario, ports, ctrl_out)
    assert ctrl.proc.wait(timeout=300 + 600 / K) == 0, ctrl.output()
    assert plant.proc.wait(timeout=60) == 0, plant.output()
    c, p = metrics(ctrl_out), metrics(plant_out)
    print("in-process", reference["coupler_error_at_clamp_m"], "HIL true",
          p["coupler_error_at_clamp_m"], "HIL estimated", c["coupler_error_at_clamp_m"],
          "deadline misses", c["deadline_misses"], "compute p99", c["cycle_compute_p99_s"])
    assert reference["connected"] and c["connected"] and p["connected"]
    assert c["end_of_scenario"] and c["final_phase"] == "parked"
    assert c["link_losses"] == 0
    link_delay_s = 2 * CYCLE_S + 1.0 / (3 * STATION_RATE_HZ)
    travel = manifold_travel_before_clamp(plant_out, link_delay_s)
    print("manifold travel over the links' delay", travel)
    assert p["coupler_error_at_clamp_m"] <= 2 * reference["coupler_error_at_clamp_m"] + travel
    assert c["coupler_error_at_clamp_m"] <= 2 * reference["coupler_error_at_clamp_m"]


def test_killing_the_plant_stops_the_controller_within_three_cycles(procs):
    plant, ports = start_plant(procs, DCMA)
    ctrl_out = folder("plant_killed_controller")
    ctrl = start_controller(procs, DCMA, ports, ctrl_out)
    ctrl.wait_for(r"-> pursuit", 60 + 300 / K)
    plant.stop(signal.SIGKILL)
    ctrl.wait_for(r"PLC link lost", 10)
    time.sleep(1.0)
    assert ctrl.stop() == 0, ctrl.output()
    c, rows = metrics(ctrl_out), events(ctrl_out)
    assert c["link_losses"] >= 1
    lost = float(re.search(r"PLC link lost at t = ([0-9.]+)", ctrl.output()).group(1))
    stop = phase_time(rows, "-> stopping")
    # The loss is declared 3 cycles after the last new heartbeat; the stop begins that cycle.
    assert abs(stop - lost) <= 1e-9 + CYCLE_S, (lost, stop)
    assert any("alarm stop encoders" in what for _, what in rows), rows


def test_killing_the_controller_closes_the_valves_within_100_ms(procs):
    plant_out = folder("controller_killed_plant")
    plant, ports = start_plant(procs, OLAF, plant_out)
    ctrl = start_controller(procs, OLAF, ports, folder("controller_killed_controller"))
    ctrl.wait_for(r"-> deploying", 240)
    time.sleep(10.0 / K)  # 10 s of plant time: the arm on its way, the valves open
    ctrl.stop(signal.SIGKILL)
    time.sleep(1.0)
    assert plant.stop() == 0, plant.output()
    p = metrics(plant_out)
    assert p["watchdog_trips"] >= 2, p  # before the controller came up, and after it died
    # The last command's age when the valves closed: the 100 ms timeout plus at most a tick.
    assert 0.1 <= p["watchdog_reaction_max_s"] <= 0.1 + CYCLE_S + 0.01, p


def test_a_restarted_controller_reconnects_and_waits_for_the_operator(procs):
    plant, ports = start_plant(procs, OLAF)
    first = start_controller(procs, OLAF, ports, folder("restart_first"))
    first.wait_for(r"-> deploying", 240)
    time.sleep(20.0 / K)  # 20 s of plant time: the arm away from its parking pose
    first.stop(signal.SIGKILL)
    second_out = folder("restart_second")
    second = start_controller(procs, OLAF, ports, second_out, "restarted controller")
    second.wait_for(r"PLC link up", 20)
    time.sleep(20.0 / K + 2.0)  # 20 s of plant time
    assert second.stop() == 0, second.output()
    c, rows = metrics(second_out), events(second_out)
    assert c["link_losses"] == 0 and c["final_phase"] == "parked", c
    assert not any(what.startswith("command") for _, what in rows), rows
    assert not any("phase" in what for _, what in rows), rows
    # It held the arm where it found it: the references did not move.
    with open(os.path.join(second_out, "timeseries.csv")) as f:
        header = f.readline().strip().split(",")
        cols = [i for i, h in enumerate(header) if h.endswith("_ref_rad")]
        rows = [line.split(",") for line in f]
    assert cols and rows
    for i in cols:
        values = [float(r[i]) for r in rows]
        assert max(values) - min(values) < 1e-9, header[i]


@pytest.mark.parametrize("link,mode,alarm", [("total_station", "garbage", "alarm stop total_station"),
                                             ("modbus", "truncate", "alarm stop encoders")])
def test_a_link_that_talks_garbage_gives_an_alarm_and_a_controlled_stop(procs, link, mode, alarm):
    plant, ports = start_plant(procs, OLAF)
    ports = dict(ports)
    proxy, ports[link] = start_proxy(procs, ports[link], mode)
    ctrl_out = folder(f"garbage_{link}")
    ctrl = start_controller(procs, OLAF, ports, ctrl_out)
    # The fault begins 2 s of plant time after the arm leaves its parking pose.
    ctrl.wait_for(r"-> deploying", 240)
    time.sleep(2.0 / K)
    proxy.proc.send_signal(signal.SIGUSR1)
    ctrl.wait_for(r"-> stopping", 60)
    time.sleep(1.0)
    assert ctrl.proc.poll() is None, "the controller died:\n" + ctrl.output()
    assert ctrl.stop() == 0, ctrl.output()
    rows = events(ctrl_out)
    assert any(alarm in what for _, what in rows), rows
    assert phase_time(rows, "-> stopping") > phase_time(rows, "parked -> deploying")


def test_pymodbus_reads_the_plant_and_presses_a_button(procs):
    """An independent Modbus peer (pymodbus) on the simulator's register map (docs/plc.md):
    without a controller the heartbeat moves and the plant time holds at 0 (the scenario's
    clock starts with the controller's first command), the encoders read the OLAF's parking
    pose (phi 0, alpha 90, beta 80 deg), the watchdog's bit is up, and a button's coil written
    by the peer is mirrored in the buttons register."""
    import math
    import struct
    sys.path.insert(0, os.path.join(HERE, "..", "plc"))
    from pymodbus_peer_test import import_pymodbus
    client_class = import_pymodbus()
    plant, ports = start_plant(procs, OLAF)
    host, port = ports["modbus"].rsplit(":", 1)
    client = client_class(host, port=int(port))
    assert client.connect()
    time.sleep(0.5)

    def block():
        rr = client.read_input_registers(0, 15, slave=1)
        assert not rr.isError(), rr
        return rr.registers

    def f32(regs):
        return struct.unpack(">f", struct.pack(">HH", regs[0], regs[1]))[0]

    a = block()
    time.sleep(0.3)
    b = block()
    for regs in (a, b):
        assert (regs[3] << 16) | regs[4] == 0, regs[3:5]  # the plant time [ms]
    assert b[0] > a[0] + 5, (a[0], b[0])  # the heartbeat, at one count per 30 ms / K
    assert b[1] & 1 and b[1] & 2, b[1]  # running; valves closed by the watchdog
    encoders = [math.degrees(f32(b[5 + 2 * j:7 + 2 * j])) for j in range(4)]
    for got, want in zip(encoders[:3], (0.0, 90.0, 80.0)):
        assert abs(got - want) < 0.5, encoders
    # The Style 80 hangs straight on the nominal chain on a level deck (eq. A.3).
    assert abs(f32(b[13:15])) < 1e-3, f32(b[13:15])
    assert not client.write_coil(0, True, slave=1).isError()  # the deploy button
    time.sleep(0.2)
    assert block()[2] & 1
    client.close()
    assert plant.stop() == 0


if __name__ == "__main__":
    MLA, OUT = sys.argv[1], sys.argv[2]
    os.environ["MLA_BINARY"], os.environ["MLA_HIL_OUT"] = MLA, OUT
    sys.exit(pytest.main([__file__, "-q", "-s", "-p", "no:cacheprovider", *sys.argv[3:]]))
