#!/usr/bin/env bash
# Contract test of `mla ident`: bash ident_cli_test.sh MLA_BINARY WORK_DIR. Each subcommand end
# to end on generated data (chirp -> a simulated lag -> frf; a closed-form step response ->
# step; sweep -> a simulated joint with a dead zone -> gain-curve; an analytic FRF -> modes),
# its outputs checked, and its errors (file, line, column and value; flags; output folders).
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
cli_test_begin ident "$@"
py=/usr/bin/python3
# expect_error "TEXT" CMD...: the command fails (status != 0) and says TEXT.
expect_error() {
  local text=$1
  shift
  local out
  out=$("$@" 2>&1) && fail "accepted: $*"
  [[ "$out" == *"$text"* ]] || fail "$*: expected '$text' in: $out"
}

# 1. chirp: the thesis' plan at 100 Hz: nfft 1600 (62.5 mHz), 5 averages at 75 %: 32 s.
"$mla" ident chirp --fs 100 --amplitude 0.5 --out chirp > chirp_summary.json
$py - <<'PY' || fail "chirp plan"
import json
j = json.load(open("chirp/chirp.json"))
assert (j["nfft"], j["overlap_samples"], j["samples"]) == (1600, 1200, 3200), j
assert j["duration_s"] == 32.0 and j["period_s"] == 16.0, j
rows = open("chirp/chirp.csv").read().split("\n")
assert rows[0] == "t,u" and len(rows) == 3202, (rows[0], len(rows))
assert max(abs(float(r.split(",")[1])) for r in rows[1:-1]) <= 0.5
PY
expect_error "below the Nyquist frequency" "$mla" ident chirp --fs 15 --out c2
expect_error "whole number of samples" "$mla" ident chirp --fs 100.01 --out c2

# 2. frf: the chirp through an exact first-order lag (tau 0.2 s), y[k+1] = a y[k] + (1-a) u[k].
$py - <<'PY'
import math
rows = open("chirp/chirp.csv").read().split("\n")[1:-1]
dt, tau = 0.01, 0.2
a = math.exp(-dt / tau)
y = 0.0
with open("lag.csv", "w") as f:
    f.write("t,cmd,speed\n")
    for r in rows:
        t, u = map(float, r.split(","))
        f.write(f"{t!r},{u!r},{y!r}\n")
        y = a * y + (1 - a) * u
PY
"$mla" ident frf --data lag.csv --input cmd --output speed --fs 100 --nfft 1600 --overlap 0.75 \
  --out frf > frf_summary.json
[[ -s frf/bode.svg ]] || fail "no Bode figure"
$py - <<'PY' || fail "frf of the lag"
import cmath, json, math
s = json.load(open("frf_summary.json"))
assert s["segments"] == 5 and s["resolution_hz"] == 0.0625, s
rows = open("frf/frf.csv").read().split("\n")
assert rows[0] == "f_hz,mag_db,phase_deg,coherence", rows[0]
dt, a = 0.01, math.exp(-0.01 / 0.2)
n = worst = 0
for r in rows[1:-1]:
    f, mag, ph, coh = map(float, r.split(","))
    if f < 0.2 or f > 10 or coh < 0.99:
        continue
    z = cmath.exp(1j * 2 * math.pi * f * dt)
    h = (1 - a) / (z - a)
    got = 10 ** (mag / 20) * cmath.exp(1j * math.radians(ph))
    worst = max(worst, abs(got - h) / abs(h))
    n += 1
assert n > 140 and worst < 0.02, (n, worst)
PY
# t non-uniform at 1/fs, bad samples, missing columns: named with file, line, column, value.
expect_error "lag.csv:3: t = 0.01 s is off the uniform grid" \
  "$mla" ident frf --data lag.csv --input cmd --output speed --fs 50 --nfft 64 --out e
expect_error "no column 'force' (columns: t, cmd, speed)" \
  "$mla" ident frf --data lag.csv --input force --output speed --nfft 64 --out e
sed '10s/.*/0.08,nan,0/' lag.csv > nan.csv
expect_error "nan.csv:10: column 2 (cmd): 'nan' is not a finite decimal number" \
  "$mla" ident frf --data nan.csv --input cmd --output speed --nfft 64 --out e
sed '12s/,[^,]*$/,/' lag.csv > gap.csv
expect_error "gap.csv:12: column 3 (speed): missing sample" \
  "$mla" ident frf --data gap.csv --input cmd --output speed --nfft 64 --out e
sed '1s/.*/t,cmd,cmd/' lag.csv > dup.csv
expect_error "dup.csv:1: column 3: duplicate column name 'cmd'" \
  "$mla" ident frf --data dup.csv --input cmd --output cmd --nfft 64 --out e
sed '20s/^[^,]*,/0.1,/' lag.csv > back.csv
expect_error "back.csv:20: column 1 (t): 0.1 does not increase" \
  "$mla" ident frf --data back.csv --input cmd --output speed --nfft 64 --out e
expect_error "1 segment(s)" \
  "$mla" ident frf --data lag.csv --input cmd --output speed --nfft 3200 --out e
expect_error "--overlap '1': out of range" \
  "$mla" ident frf --data lag.csv --input cmd --output speed --nfft 64 --overlap 1 --out e
expect_error "--nfft '8': out of range" \
  "$mla" ident frf --data lag.csv --input cmd --output speed --nfft 8 --out e
expect_error "--fs '0': out of range" \
  "$mla" ident frf --data lag.csv --input cmd --output speed --fs 0 --nfft 64 --out e
expect_error "missing.csv" \
  "$mla" ident frf --data missing.csv --input cmd --output speed --nfft 64 --out e

# 3. step: (8s^2+18s+32)/(s^3+6s^2+14s+24) in closed form (partial fractions), 1 ms samples.
$py - <<'PY'
import cmath, math
s5 = math.sqrt(5)
poles = [0, -4, complex(-1, s5), complex(-1, -s5)]
res = [(8*p*p + 18*p + 32) / (4*p**3 + 18*p*p + 28*p + 24) for p in poles]
with open("step.csv", "w") as f:
    f.write("t,valve,position\n")
    for k in range(-500, 20001):
        t = k * 1e-3
        y = sum(r * cmath.exp(p * t) for r, p in zip(res, poles)).real if k >= 0 else 0.0
        f.write(f"{t!r},{1.0 if k >= 0 else 0.0},{y!r}\n")
PY
"$mla" ident step --data step.csv --input valve --output position --out step > /dev/null
"$mla" ident step --data step.csv --input valve --output position --settling-band 0.005 \
  --out step05 > /dev/null
$py - <<'PY' || fail "step metrics"
import json
m = json.load(open("step/metrics.json"))
m05 = json.load(open("step05/metrics.json"))
for key in ["rise_time_s", "settling_time_s", "overshoot_pct", "peak", "peak_time_s",
            "steady_state_gain", "delay_s"]:
    assert key in m, key
assert abs(m["rise_time_s"] - 0.2087) < 5e-5, m
assert abs(m["settling_time_s"] - 3.4972) < 1e-4, m
assert abs(m["peak"] - 1.68725) < 1e-5 and abs(m["peak_time_s"] - 0.60794) < 1e-4, m
assert abs(m["overshoot_pct"] - 26.5435) < 1e-3, m
assert abs(m["steady_state_gain"] - 4 / 3) < 1e-6, m
assert abs(m05["settling_time_s"] - 4.88977) < 1e-4, m05
PY
[[ -s step/step.svg ]] || fail "no step figure"
awk -F, 'NR==1 || NR>520' step.csv > nostep.csv
expect_error "the input does not step (it ends at its initial value 1)" \
  "$mla" ident step --data nostep.csv --input valve --output position --out e
expect_error "--settling-band '0.9': out of range" \
  "$mla" ident step --data step.csv --input valve --output position --settling-band 0.9 --out e

# 4. sweep and gain-curve: a joint with the dead zone [-1.2 %, +2 %] (offset +0.4 %), gains
#    2 and 1.6 rad/s per unit, a 0.1 s delay and a 0.15 s lag.
"$mla" ident sweep --hold 3 --fs 50 --out sweep > /dev/null
$py - <<'PY' || fail "sweep"
import json, math
j = json.load(open("sweep/sweep.json"))
assert j["levels"] == 84 and abs(j["duration_s"] - (252 - 0.02)) < 1e-9, j
PY
cat > plant.py <<'PY'
import math, sys
sag = len(sys.argv) > 1
rows = open("sweep/sweep.csv").read().split("\n")[1:-1]
dt = 0.02
a = math.exp(-dt / 0.15)
def k(u):
    w = 2.0 * (u - 0.02) if u > 0.02 else (1.6 * (u + 0.012) if u < -0.012 else 0.0)
    return 0.5 * w if sag and 0.06 < u < 0.09 else w
us = [float(r.split(",")[1]) for r in rows]
w = 0.0
with open("joint_sag.csv" if sag else "joint.csv", "w") as f:
    f.write("t,u,omega\n")
    for i, r in enumerate(rows):
        f.write(f"{i * dt!r},{us[i]!r},{w!r}\n")
        target = k(us[i - 5] if i >= 5 else 0.0)
        w = target + (w - target) * a
PY
$py plant.py
$py plant.py sag
"$mla" ident gain-curve --data joint.csv --input u --output omega --out gain > /dev/null
$py - <<'PY' || fail "gain curve"
import json
j = json.load(open("gain/gain_curve.json"))
assert abs(j["dead_zone_low"] + 0.012) < 2e-4 and abs(j["dead_zone_high"] - 0.02) < 2e-4, j
assert abs(j["offset"] - 0.004) < 2e-4, j
assert abs(j["gain_positive"] / 2 - 1) < 0.01 and abs(j["gain_negative"] / 1.6 - 1) < 0.01, j
assert j["compensation"]["degree"] == 3 and len(j["compensation"]["positive"]) == 4, j
rows = open("gain/gain_curve.csv").read().split("\n")
assert rows[0] == "u,velocity,steps" and len(rows) == 86, (rows[0], len(rows))
PY
[[ -s gain/gain_curve.svg ]] || fail "no gain-curve figure"
expect_error "non-monotonic gain curve" \
  "$mla" ident gain-curve --data joint_sag.csv --input u --output omega --out e
expect_error "--degree '7': out of range" \
  "$mla" ident gain-curve --data joint.csv --input u --output omega --degree 7 --out e
sed '40s/,[^,]*,/,1.5,/' joint.csv > over.csv
expect_error "outside the valve's range [-1, 1]" \
  "$mla" ident gain-curve --data over.csv --input u --output omega --out e

# 5. modes: the analytic FRF of two modes (0.56 Hz, zeta 0.02; 3.69 Hz, zeta 0.03), 2 mHz bins.
$py - <<'PY'
import cmath, math
with open("two_modes.csv", "w") as f:
    f.write("f_hz,mag_db,phase_deg,coherence\n")
    for k in range(1, 5001):
        fr = k * 0.002
        w = 2 * math.pi * fr
        h = 0
        for fn, z, g in [(0.56, 0.02, 1.0), (3.69, 0.03, 0.5)]:
            wn = 2 * math.pi * fn
            h += g * wn * wn / complex(wn * wn - w * w, 2 * z * wn * w)
        f.write(f"{fr!r},{20 * math.log10(abs(h))!r},{math.degrees(cmath.phase(h))!r},1\n")
PY
"$mla" ident modes --frf two_modes.csv --out modes > /dev/null
$py - <<'PY' || fail "modes"
import json
j = json.load(open("modes/modes.json"))
m = j["modes"]
assert len(m) == 2, m
for got, (fn, z) in zip(m, [(0.56, 0.02), (3.69, 0.03)]):
    assert abs(got["frequency_hz"] / fn - 1) < 0.01, got
    assert abs(got["damping_ratio"] / z - 1) < 0.05, got
PY
[[ -s modes/modes.svg ]] || fail "no modes figure"
"$mla" ident modes --frf frf/frf.csv --out modes_lag > /dev/null  # a lag has no mode
$py -c "import json; assert json.load(open('modes_lag/modes.json'))['modes'] == []" ||
  fail "modes of a first-order lag"
sed '5s/,1$/,1.5/' two_modes.csv > badcoh.csv
expect_error "badcoh.csv:5: coherence 1.5 outside [0, 1]" \
  "$mla" ident modes --frf badcoh.csv --out e
expect_error "lag.csv: no column 'f_hz' (columns: t, cmd, speed)" "$mla" ident modes --frf lag.csv --out e
awk -F, '{print $1 "," $2 "," $4}' two_modes.csv > nophase.csv
expect_error "no column 'phase_deg'" "$mla" ident modes --frf nophase.csv --out e

# 6. Output folders are checked before any work.
for cmd in "frf --data lag.csv --input cmd --output speed --nfft 64" \
           "step --data step.csv --input valve --output position" \
           "gain-curve --data joint.csv --input u --output omega" \
           "sweep" "chirp" "modes --frf two_modes.csv"; do
  # shellcheck disable=SC2086
  out=$("$mla" ident $cmd --out /proc/mla/out 2>&1) && fail "ident $cmd to /proc accepted"
  [[ "$out" == *"/proc/mla"* ]] || fail "ident $cmd: output folder not named: $out"
done
echo "ident_cli_test: passed"
