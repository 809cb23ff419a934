#!/usr/bin/env bash
# Contract test of `mla predict` (docs/predict.md): bash predict_cli_test.sh MLA WORK_DIR
# Data: a CSV in the format of `mla sea` (extra columns, then rel_x .. rel_yaw) made here from
# sums of sinusoids, so the checks have closed forms: a direct linear predictor with enough
# inputs predicts a sum of 3 sinusoids exactly; persistence has MSE sum_i A_i^2 (1 - cos w_i h).
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
cli_test_begin predict "$@"

awk 'BEGIN {
  print "# synthetic record for the predict CLI test";
  print "t,eta,flng_surge,rel_x,rel_y,rel_z,rel_roll,rel_pitch,rel_yaw";
  for (i = 0; i <= 30000; i++) {
    t = 0.1 * i; line = sprintf("%.1f,0,0", t);
    for (d = 0; d < 6; d++) {
      s = (d < 3 ? 1.0 : 0.01);
      v = s * (0.8 * sin(0.41 * t + d) + 0.5 * sin(0.67 * t + 2 * d) + 0.3 * sin(1.07 * t - d)) + d;
      line = line sprintf(",%.10f", v);
    }
    print line;
  }
}' > data.csv

small="--inputs 12 --hidden 3 --restarts 1 --iterations 10"
for p in persistence linear linear-dof ann1 ann6; do
  flags="--inputs 12"  # the ANN flags apply to the ANNs only
  [[ $p == ann* ]] && flags=$small
  "$mla" predict train --predictor $p --data data.csv --out $p.json --train-fraction 0.7 $flags \
    > train_$p.log || fail "train $p: $(cat train_$p.log)"
done
if "$mla" predict train --predictor linear --data data.csv --out x.json --hidden 3 2> err.txt; then
  fail "--hidden accepted for a linear predictor"
fi
grep -q -- "--hidden applies only to --predictor ann1 or ann6" err.txt || fail "--hidden: $(cat err.txt)"
"$mla" predict train --predictor optimal --data data.csv --out optimal.json --inputs 12 > /dev/null \
  || fail "train optimal"

# 1. eval: metrics.json shape, closed forms, comparison and figures.
"$mla" predict eval --model linear.json --data data.csv --out ev --skip-fraction 0.7 \
  --compare persistence.json ann6.json ann1.json linear-dof.json > /dev/null || fail "eval"
python3 - ev/metrics.json ev/comparison.json <<'PY' || fail "metrics.json contract / closed forms"
import json, math, sys
m = json.load(open(sys.argv[1]))
assert m["predictor"] == "linear", m["predictor"]
assert m["tn_s"] == 0.8
assert m["horizon_steps"] == [1, 2, 3, 4, 5]
names = ["rel_x", "rel_y", "rel_z", "rel_roll", "rel_pitch", "rel_yaw"]
assert sorted(m["dofs"]) == sorted(names)
for n in names:
    for k in ["mean", "std", "max_abs", "rmse", "nrmse"]:
        v = m["dofs"][n][k]
        assert len(v) == 5 and all(isinstance(x, float) for x in v), (n, k, v)
    assert max(m["dofs"][n]["nrmse"]) < 1e-3, (n, m["dofs"][n]["nrmse"])  # exact predictor
c = json.load(open(sys.argv[2]))
assert [x["predictor"] for x in c] == ["linear", "persistence", "ann6", "ann1", "linear-dof"]
pers = c[1]
for d, n in enumerate(names):
    s = 1.0 if d < 3 else 0.01
    for j in range(1, 6):
        h = 0.8 * j
        expect = s * math.sqrt(sum(a * a * (1 - math.cos(w * h)) for a, w in
                                   [(0.8, 0.41), (0.5, 0.67), (0.3, 1.07)]))
        got = pers["dofs"][n]["rmse"][j - 1]
        assert abs(got / expect - 1) < 0.05, (n, j, got, expect)
        assert got <= pers["dofs"][n]["max_abs"][j - 1] + 1e-15
PY
for f in ev/errors.svg ev/comparison_rmse.svg ev/comparison_nrmse.svg; do
  [ -s "$f" ] && grep -q "<svg" "$f" || fail "figure $f"
done

# 2. --tn overrides the thesis T_n and travels with the model.
"$mla" predict train --predictor linear --data data.csv --out lin04.json --tn 0.4 --inputs 8 > /dev/null
"$mla" predict eval --model lin04.json --data data.csv --out ev04 > /dev/null
python3 -c "import json; m = json.load(open('ev04/metrics.json')); assert m['tn_s'] == 0.4, m['tn_s']" \
  || fail "--tn"

# 3. floor: same JSON shape; noise raises it; the analytic persistence error is given.
"$mla" predict floor --out fl > /dev/null || fail "floor"
"$mla" predict floor --out fln --noise > /dev/null || fail "floor --noise"
python3 - fl/metrics.json fln/metrics.json <<'PY' || fail "floor contract"
import json, sys
a, b = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
assert a["predictor"] == "floor" and a["horizon_steps"] == [1, 2, 3, 4, 5]
for n in ["rel_y", "rel_z", "rel_roll"]:  # excited by the reference (beam) sea
    r, rn = a["dofs"][n]["rmse"], b["dofs"][n]["rmse"]
    p = a["persistence_rmse_analytic"][n]
    assert all(x < y for x, y in zip(r, rn)), (n, r, rn)
    assert all(x < y for x, y in zip(rn, p)), (n, rn, p)
    assert all(r[i] <= r[i + 1] * 1.0001 for i in range(4)), r
PY

# 4. Errors: clear messages naming the file and the problem, exit status 1.
head -3 data.csv | cut -d, -f1-5 > nocols.csv
if "$mla" predict train --predictor linear --data nocols.csv --out x.json 2> err.txt; then
  fail "accepted a CSV without rel_* columns"; fi
grep -q "nocols.csv" err.txt && grep -q "rel_z" err.txt || fail "missing-column message: $(cat err.txt)"
sed 's/"version": 1/"version": 7/' ann6.json > v7.json
if "$mla" predict eval --model v7.json --data data.csv --out bad 2> err.txt; then fail "accepted version 7"; fi
grep -q "v7.json" err.txt && grep -q "version 7" err.txt || fail "version message: $(cat err.txt)"
head -c 500 linear.json > cut.json
if "$mla" predict eval --model cut.json --data data.csv --out bad 2> err.txt; then fail "accepted a cut file"; fi
grep -q "cut.json" err.txt || fail "corrupt-file message: $(cat err.txt)"
if "$mla" predict train --predictor ann7 --data data.csv --out x.json 2> err.txt; then fail "accepted ann7"; fi
grep -q "ann7" err.txt || fail "unknown predictor message"
python3 - ann1.json <<'PY'
import json, sys
m = json.load(open(sys.argv[1])); m["input_samples"] = 13; json.dump(m, open("ni.json", "w"))
PY
if "$mla" predict eval --model ni.json --data data.csv --out bad 2> err.txt; then fail "accepted wrong N_i"; fi
grep -q "ni.json" err.txt || fail "input-size message: $(cat err.txt)"

# 5. campaign (smoke size): all cases and predictors in one metrics.json, summary and figures.
"$mla" predict campaign --out camp --quick --inputs 8 --iterations 3 > camp.log || fail "campaign: $(tail camp.log)"
python3 - camp/metrics.json <<'PY' || fail "campaign contract"
import json, sys
m = json.load(open(sys.argv[1]))
cases = [c["name"] for c in m["cases"]]
assert cases == ["validation", "independent_seed", "noise", "noise_trained", "hs_1m", "hs_3m", "t1_7s", "t1_13s",
                 "heading_60deg"], cases
for c in m["cases"]:
    assert sorted(c["predictors"]) == sorted(["persistence", "linear", "linear-dof", "ann1", "ann6",
                                              "optimal", "floor"]), c["predictors"].keys()
    fl = c["predictors"]["floor"]["dofs"]["rel_y"]["rmse"]
    pe = c["predictors"]["persistence"]["dofs"]["rel_y"]["rmse"]
    assert all(f < p for f, p in zip(fl, pe)), (c["name"], fl, pe)
PY
[ -s camp/summary.md ] && [ -s camp/validation_rmse.svg ] && [ -s camp/models/ann6.json ] \
  || fail "campaign outputs"
# 6. With a record of `mla sea` (when that subcommand is built): the floor reads the scene from
#    FILE.csv.json, its variances match the file's, and a trained predictor sits between the
#    floor and persistence.
if "$mla" sea --help > /dev/null 2>&1; then
  "$mla" sea --duration 3600 --dt 0.2 --seed 3 --out sea.csv 2> /dev/null || fail "mla sea"
  "$mla" predict floor --data sea.csv --out seafl --inputs 20 > /dev/null || fail "floor on mla sea data"
  "$mla" predict train --predictor linear --data sea.csv --out sealin.json --inputs 20 \
    --train-fraction 0.7 > /dev/null || fail "train on mla sea data"
  "$mla" predict train --predictor persistence --data sea.csv --out seaper.json --inputs 20 > /dev/null
  "$mla" predict eval --model sealin.json --data sea.csv --out seaev --skip-fraction 0.7 \
    --compare seaper.json > /dev/null || fail "eval on mla sea data"
  python3 - seafl/metrics.json seaev/comparison.json <<'PY' || fail "floor / eval on mla sea data"
import json, sys
f, c = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
assert f["scene_from_metadata"] is True
for n in ["rel_y", "rel_z", "rel_roll"]:
    chk = f["data_check"][n]
    assert abs(chk["data_std"] / chk["theory_std"] - 1) < 0.15, (n, chk)
    lin, per = c[0]["dofs"][n]["rmse"], c[1]["dofs"][n]["rmse"]
    fl = f["dofs"][n]["rmse"]
    for j in range(5):
        assert fl[j] < lin[j] < 0.2 * per[j], (n, j, fl[j], lin[j], per[j])
PY
fi
echo "predict_cli_test: OK"
