#!/usr/bin/env bash
# Contract test of `mla dyn`: bash dyn_cli_test.sh MLA_BINARY WORK_DIR
# rnea and split against closed forms of a one-link arm (gravity, inertia, a rotating and
# accelerating base), the equivalence principle, the split summing to rnea on the loading arms,
# every error path ({"error": ...}, status 1), and a short torque study's outputs.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
cli_test_begin dyn "$@"
py=/usr/bin/python3

# A one-link arm: joint axis z_0, link along x_1, m = 2 kg, COM at l = 0.5 m, inertia about the
# COM diag(0.01, 0.1, 0.1).
cat > link.yaml <<'EOF'
type: serial
name: link
description: one link about z_0
dh:
  - {alpha_deg: 0, d_m: 0.0, theta_offset_deg: 0, r_m: 0.0}
flange_m: 0.0
joints:
  - {name: q1, range_deg: [-180, 180], velocity_max_deg_s: 100, acceleration_max_deg_s2: 100, jerk_max_deg_s3: 100}
home_deg: [0]
links:
  - {mass_kg: 2.0, com_m: [0.5, 0, 0], inertia_kgm2: [0.01, 0.1, 0.1, 0, 0, 0]}
EOF

# 1. Gravity in the plane of motion (along -y_0) and an acceleration: tau = m g l cos q +
#    (Izz + m l^2) qdd. A base turning about z_0 adds (Izz + m l^2) omegadot_z and nothing for
#    omega_z (the centrifugal forces cross the axis); a base turning about y_0 at Omega adds
#    Omega^2 sin q cos q (m l^2 + Iyy - Ixx).
for case in "30 0 0 0 0 0" "-50 20 -200 0 0 0" "75 0 40 0 0 3" "120 10 0 0.7 0 0" "20 0 0 0 1.3 0" "-65 -30 90 0.4 -0.8 2"; do
  read -r q qd qdd wz wy dwz <<< "$case"
  "$mla" dyn rnea --arm-file link.yaml --q=$q --qd=$qd --qdd=$qdd --gravity=0,-9.81,0 \
    --base-omega=0,$wy,$wz --base-omegadot=0,0,$dwz > rnea.json || fail "rnea $case: $(cat rnea.json)"
  "$mla" dyn split --arm-file link.yaml --q=$q --qd=$qd --gravity=0,-9.81,0 \
    --base-omega=0,$wy,$wz --base-omegadot=0,0,$dwz > split.json || fail "split $case: $(cat split.json)"
  $py - rnea.json split.json $q $qd $qdd $wz $wy $dwz <<'PY' || fail "one-link closed form: $case"
import json, math, sys
r, s = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
q, qd, qdd = (float(v) * math.pi / 180 for v in sys.argv[3:6])
wz, wy, dwz = (float(v) for v in sys.argv[6:9])
m, l, g, ixx, iyy, izz = 2.0, 0.5, 9.81, 0.01, 0.1, 0.1
J = izz + m * l * l
G = m * g * l * math.cos(q)
B = J * dwz
V = wy * wy * math.sin(q) * math.cos(q) * (m * l * l + iyy - ixx)
tau = G + J * qdd + B + V
assert list(r) == ["arm", "coordinates", "tau"] and r["coordinates"] == ["q1"], r
assert abs(r["tau"][0] - tau) < 1e-12 * (1 + abs(tau)), (r["tau"], tau)
assert list(s) == ["arm", "coordinates", "M", "V", "G", "B"], list(s)
assert abs(s["M"][0][0] - J) < 1e-14 and abs(s["G"][0] - G) < 1e-12, s
assert abs(s["B"][0] - B) < 1e-12 and abs(s["V"][0] - V) < 1e-12, s
PY
done

# 2. The equivalence principle through the CLI: a base acceleration a acts as gravity g - a
#    (iiwa and DCMA, in a random state).
"$mla" dyn rnea --arm iiwa --q=10,-40,25,60,-15,30,70 --qd=5,-10,20,3,0,-8,12 --qdd=30,-20,10,5,40,0,-15 \
  --base-omega=0.05,-0.02,0.1 --base-omegadot=0.01,0.03,-0.02 --base-accel=0.8,-1.5,2.0 > a.json
"$mla" dyn rnea --arm iiwa --q=10,-40,25,60,-15,30,70 --qd=5,-10,20,3,0,-8,12 --qdd=30,-20,10,5,40,0,-15 \
  --base-omega=0.05,-0.02,0.1 --base-omegadot=0.01,0.03,-0.02 --gravity=-0.8,1.5,-11.81 > b.json
"$mla" dyn rnea --arm dcma --q=10,40,30,5,-20 --qd=1,-2,3,4,1 --qdd=0.5,0.3,-0.4,2,0.1 \
  --base-accel=0.3,-0.6,1.1 --base-omega=0.01,0.02,-0.01 > c.json
"$mla" dyn rnea --arm dcma --q=10,40,30,5,-20 --qd=1,-2,3,4,1 --qdd=0.5,0.3,-0.4,2,0.1 \
  --gravity=-0.3,0.6,-10.91 --base-omega=0.01,0.02,-0.01 > d.json
$py - a.json b.json c.json d.json <<'PY' || fail "equivalence principle"
import json, sys
for x, y in ((sys.argv[1], sys.argv[2]), (sys.argv[3], sys.argv[4])):
    a, b = json.load(open(x))["tau"], json.load(open(y))["tau"]
    scale = max(abs(v) for v in a)
    assert scale > 0 and all(abs(u - v) < 1e-9 * scale for u, v in zip(a, b)), (a, b)
PY

# 3. The split sums to rnea (loading arms with their parallelogram, the iiwa); M symmetric
#    positive definite; the loading arm's coordinates.
for spec in "dcma 5 10,40,30,-5,20" "olaf 5 -20,60,10,8,-30" "iiwa 7 10,20,30,-40,50,60,70"; do
  read -r arm n q <<< "$spec"
  qd=$($py -c "print(','.join(str(3.0 * (i + 1) * (-1) ** i) for i in range($n)))")
  qdd=$($py -c "print(','.join(str(7.0 - 2.5 * i) for i in range($n)))")
  base="--base-omega=0.02,-0.04,0.01 --base-omegadot=0.05,0.02,-0.03 --base-accel=0.4,-0.2,0.9 --gravity=0.3,-0.5,-9.79"
  # shellcheck disable=SC2086
  "$mla" dyn rnea --arm $arm --q=$q --qd=$qd --qdd=$qdd $base > r.json
  # shellcheck disable=SC2086
  "$mla" dyn split --arm $arm --q=$q --qd=$qd --qdd=$qdd $base > s.json
  $py - r.json s.json $arm $n "$qdd" <<'PY' || fail "split sums to rnea for $arm"
import json, math, sys
import numpy as np
r, s = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
arm, n = sys.argv[3], int(sys.argv[4])
qdd = np.array([float(v) for v in sys.argv[5].split(",")]) * math.pi / 180
M = np.array(s["M"])
tau = M @ qdd + np.array(s["V"]) + np.array(s["G"]) + np.array(s["B"])
scale = max(abs(t) for t in r["tau"])
assert M.shape == (n, n) and np.allclose(M, M.T, rtol=0, atol=1e-9 * abs(M).max())
assert np.linalg.eigvalsh(M).min() > 0
assert np.allclose(tau, r["tau"], rtol=0, atol=1e-9 * scale), (tau, r["tau"])
assert np.allclose(s["tau"], r["tau"], rtol=0, atol=1e-9 * scale)
if arm != "iiwa":
    assert r["coordinates"] == ["phi", "alpha", "beta", "theta_deck", "gamma"], r["coordinates"]
PY
done

# 4. The balanced loading arm: gravity (any tilt) puts no torque on alpha and beta.
"$mla" dyn split --arm dcma --q=15,50,20,0,0 --qd=0,0,0,0,0 --gravity=1.2,-0.8,-9.7 > bal.json
$py -c "
import json; g = json.load(open('bal.json'))['G']
assert abs(g[1]) < 1e-6 and abs(g[2]) < 1e-6 and abs(g[0]) > 100, g" || fail "balance: $(cat bal.json)"

# 5. Errors: {"error": ...} naming the flag and the value, status 1, nothing else on stdout.
expect_error() {  # expect_error FRAGMENT command...
  local fragment=$1
  shift
  set +e
  "$@" > err.json 2> err.txt
  local rc=$?
  set -e
  [[ $rc -eq 1 ]] || fail "$*: status $rc (expected 1): $(cat err.json err.txt)"
  $py -c "import json,sys; d=json.load(open('err.json')); assert list(d)==['error'] and sys.argv[1] in d['error'], d" "$fragment" \
    || fail "$*: expected an error with '$fragment': $(cat err.json)"
}
state=(--q=0,30,60,0,0 --qd=0,0,0,0,0 --qdd=0,0,0,0,0)
expect_error "--q: expected 5 values (phi, alpha, beta, theta_deck, gamma) in degrees, got 3" \
  "$mla" dyn rnea --arm dcma --q=0,30,60 --qd=0,0,0,0,0 --qdd=0,0,0,0,0
expect_error "--qd: expected 5 values" "$mla" dyn rnea --arm dcma --q=0,30,60,0,0 --qd=0 --qdd=0,0,0,0,0
expect_error "--qdd: expected 7 values (a1, a2" "$mla" dyn rnea --arm iiwa --q=0,0,0,0,0,0,0 --qd=0,0,0,0,0,0,0 --qdd=0
expect_error "--q: expected 1 values (q1)" "$mla" dyn split --arm-file link.yaml --q=0,0 --qd=0
expect_error "--base-omega: expected 3 values" "$mla" dyn rnea --arm dcma "${state[@]}" --base-omega=0,0
expect_error "--base-omegadot: expected 3 values" "$mla" dyn rnea --arm dcma "${state[@]}" --base-omegadot=1,2,3,4
expect_error "--base-accel: expected 3 values" "$mla" dyn rnea --arm dcma "${state[@]}" --base-accel=1
expect_error "--gravity: expected 3 values" "$mla" dyn split --arm dcma --q=0,30,60,0,0 --qd=0,0,0,0,0 --gravity=0,-9.81
expect_error "--q 'nan'" "$mla" dyn rnea --arm dcma --q=0,nan,60,0,0 --qd=0,0,0,0,0 --qdd=0,0,0,0,0
expect_error "--qd 'inf'" "$mla" dyn rnea --arm dcma --q=0,30,60,0,0 --qd=inf,0,0,0,0 --qdd=0,0,0,0,0
expect_error "--qdd '1e300': out of range" "$mla" dyn rnea --arm dcma --q=0,30,60,0,0 --qd=0,0,0,0,0 --qdd=0,1e300,0,0,0
expect_error "--q '400': out of range [-360, 360]" "$mla" dyn rnea --arm dcma --q=400,30,60,0,0 --qd=0,0,0,0,0 --qdd=0,0,0,0,0
expect_error "--gravity '-1e5': out of range" "$mla" dyn rnea --arm dcma "${state[@]}" --gravity=0,0,-1e5
expect_error "--base-accel 'x'" "$mla" dyn rnea --arm dcma "${state[@]}" --base-accel=1,2,x
expect_error "--q is required" "$mla" dyn rnea --arm dcma --qd=0,0,0,0,0 --qdd=0,0,0,0,0
expect_error "--qdd is required" "$mla" dyn rnea --arm dcma --q=0,30,60,0,0 --qd=0,0,0,0,0
expect_error "give either --arm or --arm-file" "$mla" dyn rnea --arm dcma --arm-file link.yaml "${state[@]}"
expect_error "give --arm NAME" "$mla" dyn rnea "${state[@]}"
expect_error "unknown" "$mla" dyn rnea --arm nosuch "${state[@]}"
# Arms without inertial data: the file is named.
sed '/^links:/,$d' link.yaml > bare_serial.yaml
expect_error "bare_serial.yaml: arm 'link' has no inertial data" \
  "$mla" dyn rnea --arm-file bare_serial.yaml --q=0 --qd=0 --qdd=0
arms_dir=${MLA_SOURCE_DIR:?}/config/arms
sed '/^# Inertial data/,$d' "$arms_dir/dcma.yaml" > bare_dcma.yaml
expect_error "bare_dcma.yaml: arm 'dcma' has no inertial data" "$mla" dyn rnea --arm-file bare_dcma.yaml "${state[@]}"
# Bad inertial data: the file, the line and the key.
sed 's/mass_kg: 2.0/mass_kg: -2.0/' link.yaml > negative.yaml
expect_error "negative.yaml:" "$mla" dyn rnea --arm-file negative.yaml --q=0 --qd=0 --qdd=0
grep -q "mass_kg" err.json || fail "negative mass: key not named: $(cat err.json)"
sed 's/inertia_kgm2: \[0.01, 0.1, 0.1/inertia_kgm2: [0.01, 0.01, 0.1/' link.yaml > triangle.yaml
expect_error "inertia_kgm2" "$mla" dyn rnea --arm-file triangle.yaml --q=0 --qd=0 --qdd=0

# 6. The study on short runs: the outputs exist, are finite, the CSV columns, the split sums to
#    tau, tau_inertial = tau - tau_gravity, the summary's keys; a pursuit scenario file too.
cat > short.yaml <<'EOF'
name: short-olaf-sea
base: olaf-reference-sea
duration_s: 16
warmup_s: 8
EOF
"$mla" dyn study --scenario short.yaml --out study_file > study_file.json || fail "study of a file: $(cat study_file.json)"
"$mla" dyn study --arm dcma --scenario dcma-reference-sea --duration 48 --planner reactive --out study_dcma > study_dcma.json \
  || fail "dcma study: $(cat study_dcma.json)"
"$mla" dyn study --scenario olaf-sine --duration 26 --hold-joints --step 0.01 --out study_hold > study_hold.json \
  || fail "held study: $(cat study_hold.json)"
for d in study_file study_dcma study_hold; do
  $py - $d <<'PY' || fail "study outputs of $d"
import csv, json, math, os, sys
d = sys.argv[1]
out = json.load(open(d + ".json"))
names = ["torques.csv", "spectra.csv", "summary.json", "torques.svg", "joint_motion_torques.svg",
         "spectra.svg", "style80.svg"]
assert [os.path.basename(f) for f in out["files"]] == names, out["files"]
for f in out["files"]:
    assert os.path.getsize(f) > 100, f
    if f.endswith(".svg"):
        assert open(f).read().rstrip().endswith("</svg>"), f
rows = list(csv.reader(open(os.path.join(d, "torques.csv"))))
head, body = rows[0], [[float(v) for v in r] for r in rows[1:]]
joints = ["phi", "alpha", "beta", "gamma"]
terms = ["tau_M", "tau_V", "tau_G", "tau_B", "tau", "tau_gravity", "tau_inertial", "tau_joints"]
assert head == ["t_s"] + [f"{j}_{t}_Nm" for j in joints for t in terms] + ["theta_deck_deg", "theta_deg"], head
assert len(body) > 200 and all(math.isfinite(v) for r in body for v in r)
col = {h: i for i, h in enumerate(head)}
worst = 0.0
for r in body:
    for j in joints:
        tau = r[col[j + "_tau_Nm"]]
        s = sum(r[col[f"{j}_{t}_Nm"]] for t in ["tau_M", "tau_V", "tau_G", "tau_B"])
        scale = 1.0 + sum(abs(r[col[f"{j}_{t}_Nm"]]) for t in ["tau_M", "tau_V", "tau_G", "tau_B"])
        worst = max(worst, abs(tau - s) / scale)
        assert abs(r[col[j + "_tau_inertial_Nm"]] - (tau - r[col[j + "_tau_gravity_Nm"]])) <= 1e-9 * scale
assert worst < 1e-9, worst
ts = [r[0] for r in body]
assert all(b > a for a, b in zip(ts, ts[1:]))
spec = list(csv.reader(open(os.path.join(d, "spectra.csv"))))
assert spec[0] == ["frequency_hz"] + [f"{j}_{k}" for j in joints for k in ["psd_Nm2_Hz", "amplitude_Nm"]], spec[0]
vals = [[float(v) for v in r] for r in spec[1:]]
assert len(vals) > 8 and vals[0][0] == 0 and all(math.isfinite(v) and v >= 0 for r in vals for v in r)
s = json.load(open(os.path.join(d, "summary.json")))
assert s == out["summary"]
for k in ["scenario", "arm", "seed", "motion", "planner", "duration_s", "warmup_s", "integration_step_s",
          "inertial_share", "joints", "style80", "first_structural_mode_hz", "checks", "thesis"]:
    assert k in s, k
for j in joints:
    m = s["joints"][j]
    for k in ["tau_peak_nm", "tau_rms_nm", "gravity_peak_nm", "inertial_peak_nm", "inertial_rms_nm",
              "joint_motion_peak_nm", "inertial_share_rms", "inertial_share_peak", "inertial_f95_hz",
              "inertial_above_mode_fraction"]:
        assert math.isfinite(m[k]) and m[k] >= 0, (j, k, m)
    assert m["inertial_above_mode_fraction"] <= 1
    # The peaks over the statistics window, from the CSV.
    first = [i for i, t in enumerate(ts) if t >= s["warmup_s"]][0]
    peak = max(abs(r[col[j + "_tau_Nm"]]) for r in body[first:])
    assert abs(peak - m["tau_peak_nm"]) <= 1e-9 * (1 + peak), (j, peak, m["tau_peak_nm"])
assert s["checks"]["split_residual_max_nm"] < 1e-6
assert math.isfinite(s["style80"]["swing_amplitude_deg"])
if s["arm"] == "dcma":
    assert s["first_structural_mode_hz"] == 0.37 and s["thesis"]["peak_inboard_torque_nm"] == 8e4
    # Balanced: no gravity torque on alpha and beta.
    assert s["joints"]["alpha"]["gravity_peak_nm"] < 1e-6 and s["joints"]["beta"]["gravity_peak_nm"] < 1e-6
else:
    assert s["first_structural_mode_hz"] == 2.0
if d == "study_hold":
    assert s["motion"] == "held at the first target" and s["integration_step_s"] == 0.01
    # A level, fixed deck and a held arm: the Style 80 stays in its equilibrium.
    assert s["style80"]["swing_amplitude_deg"] < 1e-6
PY
done

# 7. The study's errors, before any work (each under a few seconds).
for args in "--scenario dcma-reference-sea --arm olaf" "--scenario dcma-reference-sea --arm-file link.yaml" \
            "--scenario nosuch" "--scenario olaf-sine --duration 21" "--scenario olaf-sine --step 0.05" \
            "--scenario olaf-sine --out /proc/mla/out"; do
  start=$SECONDS
  # shellcheck disable=SC2086
  expect_error "" "$mla" dyn study $args
  (( SECONDS - start <= 5 )) || fail "dyn study $args failed only after $((SECONDS - start)) s"
done
expect_error "--arm olaf: the scenario 'dcma-reference-sea' is for the dcma" \
  "$mla" dyn study --scenario dcma-reference-sea --arm olaf --out x
expect_error "leaves 33 controller periods; the spectra need at least 64" \
  "$mla" dyn study --scenario olaf-sine --duration 21 --out x
expect_error "step 0.05 s: must be in" "$mla" dyn study --scenario olaf-sine --step 0.05 --out x
expect_error "--out" "$mla" dyn study --scenario olaf-sine --out /proc/mla/out
expect_error "--duration '0.5': out of range" "$mla" dyn study --scenario olaf-sine --duration 0.5
expect_error "--scenario is required" "$mla" dyn study --out x
expect_error "--planner" "$mla" dyn study --scenario olaf-sine --planner fast
"$mla" dyn --help > help.txt && grep -q "rnea" help.txt && grep -q "study" help.txt || fail "help"
"$mla" dyn rnea --help > help.txt && grep -q "theta_deck" help.txt || fail "rnea help: coordinates"
echo "dyn_cli_test: passed"
