#!/usr/bin/env bash
# Contract test of `mla otg batch` and `mla otg plot` (run by CTest: bash this MLA WORKDIR).
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
cli_test_begin otg "$@"

# 1. Independent problems: header, one row per problem, the generator's refusals named in the
#    error column; starts beyond the limits solved.
cat > "$work/in.csv" <<'CSV'
case,p0,v0,a0,target,vmax,amax,dmax,jmax
fig43,0,0.4,0,0.1,1,16,16,250
rest,0,0,0,1,1,2,2,10
neg,0,0,0,1,1,1,1,-1
tiny,0,0,0,1,1,1e-12,1,1
back,2,-0.5,0.3,-1,1,2,2,10
beyond,0,0,2,4,0.25,2.25,2.25,1.26
CSV
"$mla" otg batch < "$work/in.csv" > "$work/out.csv"
head -1 "$work/out.csv" | grep -qx "case,axis,duration,p_end,v_end,a_end,max_abs_v,max_abs_a,max_abs_j,calc_ns,error" \
  || fail "output header"
[[ $(wc -l < "$work/out.csv") -eq 7 ]] || fail "expected 6 result rows"
/usr/bin/python3 - "$work/out.csv" <<'PY'
import csv, sys
rows = {r["case"]: r for r in csv.DictReader(open(sys.argv[1]))}
def num(r, k): return float(r[k])
r = rows["rest"]
# rest-to-rest closed form: T = d/v + v/a + a/j = 1 + 0.5 + 0.2
assert abs(num(r, "duration") - 1.7) < 1e-12, r
assert abs(num(r, "p_end") - 1.0) < 1e-9 and abs(num(r, "v_end")) < 1e-9 and abs(num(r, "a_end")) < 1e-9
assert num(r, "max_abs_v") <= 1 + 1e-9 and num(r, "max_abs_a") <= 2 + 1e-9 and num(r, "max_abs_j") <= 10 + 1e-9
assert r["error"] == "" and float(r["calc_ns"]) > 0
for case, field in (("neg", "jmax = -1 must be positive"), ("tiny", "amax = 9.9999999999999998e-13 is outside")):
    assert field in rows[case]["error"], rows[case]
    assert rows[case]["duration"] == "" and rows[case]["calc_ns"] == ""
b = rows["back"]
assert abs(num(b, "p_end") + 1.0) < 1e-9 and b["error"] == ""
# a start whose acceleration carries it beyond v_max: a trajectory, ending at rest on target
e = rows["beyond"]
assert e["error"] == "" and abs(num(e, "p_end") - 4.0) < 1e-9 and abs(num(e, "v_end")) < 1e-9, e
assert num(e, "max_abs_j") <= 1.26 * (1 + 1e-12), e
print("batch ok")
PY

# 2. Synchronized: rows sharing a case end together; axis counts in input order.
cat > "$work/sync.csv" <<'CSV'
case,p0,v0,a0,target,vmax,amax,dmax,jmax
m,0,0,0,1,1,2,2,10
m,0,0,0,3,1,2,2,10
m,0.5,0.2,0,-0.5,1,2,2,10
solo,0,0,0,2,1,1,1,1
CSV
"$mla" otg batch --sync < "$work/sync.csv" > "$work/sync_out.csv"
/usr/bin/python3 - "$work/sync_out.csv" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
m = [r for r in rows if r["case"] == "m"]
assert [r["axis"] for r in m] == ["0", "1", "2"], m
durations = {float(r["duration"]) for r in m}
assert len(durations) == 1, durations
# the slowest axis (3 rad at v 1: T = 3 + 0.5 + 0.2) sets the common duration
assert abs(durations.pop() - 3.7) < 1e-12
for r, target in zip(m, (1, 3, -0.5)):
    assert abs(float(r["p_end"]) - target) < 1e-9 and abs(float(r["v_end"])) < 1e-9
print("sync ok")
PY

# 2b. An axis at rest on its target and an axis at v_max whose target is its full-stop position:
#     the first holds, the second stops and holds, both end with the slowest axis.
printf 'case,p0,v0,a0,target,vmax,amax,dmax,jmax\na,0,1,0,1,1,1,1,1\na,0,0,0,1,1,1,1,1\nb,0,0,0,0,1,1,1,1\nb,0,1,0,1,1,1,1,1\n' \
  | "$mla" otg batch --sync > "$work/sync2_out.csv"
/usr/bin/python3 - "$work/sync2_out.csv" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert len(rows) == 4 and all(r["error"] == "" for r in rows), rows
a = [r for r in rows if r["case"] == "a"]
assert abs(float(a[0]["duration"]) - 2 * 4 ** (1 / 3)) < 1e-12, a  # the rest-to-rest axis' T
for r in rows:
    assert abs(float(r["v_end"])) < 1e-12 and float(r["max_abs_v"]) <= 1 + 1e-12, r
b = [r for r in rows if r["case"] == "b"]
assert abs(float(b[0]["duration"]) - 2.0) < 1e-12 and abs(float(b[1]["p_end"]) - 1) < 1e-12, b
print("sync stop-and-hold ok")
PY

# 2c. Discrete durations, phase synchronization, position ranges.
"$mla" otg batch --sync --phase --step 0.03 < "$work/sync.csv" > "$work/sync3_out.csv"
printf 'case,p0,v0,a0,target,vmax,amax,dmax,jmax,qmin,qmax\nin,0,1,0,0.3,1,2,2,10,-1,0.4\nout,0,1,0,0.3,1,2,2,10,-1,0.31\nbad,0,0,0,2,1,2,2,10,-1,1\n' \
  | "$mla" otg batch > "$work/range_out.csv"
/usr/bin/python3 - "$work/sync3_out.csv" "$work/range_out.csv" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
m = [r for r in rows if r["case"] == "m"]
assert {r["sync_mode"] for r in m} == {"time-fallback"}, m  # axis 2 moves: not collinear
solo = [r for r in rows if r["case"] == "solo"]
assert solo[0]["sync_mode"] == "phase", solo
for r in rows:
    k = float(r["duration"]) / 0.03
    assert abs(k - round(k)) < 1e-9, r
ranged = {r["case"]: r for r in csv.DictReader(open(sys.argv[2]))}
assert ranged["in"]["error"] == "" and abs(float(ranged["in"]["p_end"]) - 0.3) < 1e-9, ranged
assert "qmax" in ranged["out"]["error"] and "cannot stop inside" in ranged["out"]["error"], ranged
assert "target" in ranged["bad"]["error"] and "position range" in ranged["bad"]["error"], ranged
print("step, phase, ranges ok")
PY
if "$mla" otg batch --phase < "$work/sync.csv" > /dev/null 2> "$work/err.txt"; then
  fail "--phase without --sync accepted"
fi
grep -q -- "--phase needs --sync" "$work/err.txt" || fail "--phase message: $(cat "$work/err.txt")"
h11='case,p0,v0,a0,target,vmax,amax,dmax,jmax,qmin,qmax\n'
if printf "${h11}a,0,0,0,1,1,1,1,1,0,1e\n" | "$mla" otg batch > /dev/null 2> "$work/err.txt"; then
  fail "qmax '1e' accepted"
fi
grep -qF "line 2: qmax = '1e' is not a decimal number" "$work/err.txt" || fail "qmax message"

# 3. Malformed input is refused before any work (exit 2, nothing on stdout), naming the line,
#    the field and the value, binary bytes escaped.
refused() {  # refused INPUT EXPECTED_MESSAGE
  if printf "$1" | "$mla" otg batch > "$work/refused_out.csv" 2> "$work/refused_err.txt"; then
    fail "accepted: $1"
  fi
  [[ ! -s "$work/refused_out.csv" ]] || fail "output written for: $1"
  grep -qF -- "$2" "$work/refused_err.txt" || fail "message for $1: $(cat "$work/refused_err.txt")"
}
h='case,p0,v0,a0,target,vmax,amax,dmax,jmax\n'
refused "${h}a,0,0,0,1,1,1,1,1\nb,0,0,0x10,1,1,1,1,1\n" "line 3: a0 = '0x10' is not a decimal number"
refused "${h}a,0,0,nan,1,1,1,1,1\n" "line 2: a0 = 'nan' is not a decimal number"
refused "${h}short,0,0\n" "line 2: expected 9 fields"
refused "${h}\x01\xfe,0,0,0,1,1,1,1,1\n" "line 2: case = '\\x01\\xFE' must be printable ASCII"
if LC_ALL=C grep -q $'[\x01\xfe]' "$work/refused_err.txt"; then fail "raw bytes echoed"; fi

# 3b. A wrong header is refused with a message naming the expected header.
if echo "a,b,c" | "$mla" otg batch > /dev/null 2> "$work/err.txt"; then fail "bad header accepted"; fi
grep -q "case,p0,v0,a0,target,vmax,amax,dmax,jmax" "$work/err.txt" || fail "header message"

# 4. The showcase figures are written and are SVG documents.
"$mla" otg plot --out "$work/figures" > "$work/figures.txt"
for f in otg_fig4_3_example otg_sync_7axis otg_limit_change otg_full_stop otg_jerk_patterns; do
  [[ -s "$work/figures/$f.svg" ]] || fail "missing $f.svg"
  grep -q "<svg" "$work/figures/$f.svg" || fail "$f.svg is not SVG"
  grep -q "<path d=\"M" "$work/figures/$f.svg" || fail "$f.svg has no curve"
done
"$mla" --help | grep -q "otg" || fail "mla --help lists otg"
echo "otg cli ok"
