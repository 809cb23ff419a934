#!/usr/bin/env bash
# Contract test of the numeric flags of every `mla` subcommand (except otg): bash
# flags_cli_test.sh MLA_BINARY WORK_DIR. Every numeric flag refuses nan, inf, -1e308, 1e308,
# hexadecimal and garbage before any work, with an exit status != 0 and a message naming the
# flag and the value; --out paths that cannot be written fail at once; records that do not fit
# in memory are refused with their size.
set -uo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
cli_test_begin flags "$@"

sea_flags="--hs --period --gamma --direction-deg --scale --flng-roll-damping --fender-gap --lngc-heading-deg --spreading-s --directions --swell-hs --swell-period --swell-gamma --swell-direction-deg --swell-spreading-s"
predict_sea="--hs --period --direction-deg --gamma"
noise="--noise-base-m --noise-ppm --noise-range-m --noise-baseline-m --noise-seed"
declare -A flags=(
  ["sea"]="$sea_flags --duration --dt --seed"
  ["sea spectrum"]="$sea_flags"
  ["predict train"]="--tn --inputs --horizon --hidden --train-fraction --restarts --iterations --seed --lambda $predict_sea $noise"
  ["predict eval"]="--skip-fraction $noise"
  ["predict floor"]="--tn --inputs --horizon --loading $predict_sea $noise"
  ["predict campaign"]="--inputs --restarts --iterations"
  ["kin fk"]="--joints --flng-attitude"
  ["kin ik"]="--flng-attitude --initial-joints --max-iterations --max-restarts --position-tolerance --orientation-tolerance --gain"
  ["dyn rnea"]="--q --qd --qdd --base-omega --base-omegadot --base-accel --gravity"
  ["dyn split"]="--q --qd --qdd --base-omega --base-omegadot --base-accel --gravity"
  ["dyn study"]="--duration --seed --step"
  ["pursuit"]="--seed --duration --horizon --steps"
  ["run"]="--seed"
  ["ident frf"]="--fs --nfft --overlap"
  ["ident step"]="--settling-band --delay-threshold --final-fraction"
  ["ident sweep"]="--range --fine-range --fine-step --coarse-step --hold --rest --fs"
  ["ident gain-curve"]="--degree --settle-fraction --still-threshold"
  ["ident chirp"]="--fs --amplitude --f0 --f1 --resolution --averages --overlap"
  ["ident modes"]="--min-coherence --min-bins --max-modes"
  ["joint bode"]="--seed --frequencies --f-min --f-max"
  ["joint step"]="--u --duration"
  ["joint swing"]="--move-deg --seed --kernel-mode-hz"
  ["calib base-frame"]="--joint2-slew-deg --min-sweep-deg"
  ["calib identify"]="--tool-point --loss-scale-mm --max-iterations"
  ["calib select-poses"]="--count --tool-point"
  ["calib simulate"]="--poses --validation-poses --seed --deviation-scale"
  ["otg batch"]="--step"
)
# `mla campaign` exists when the Python package is built (MLA_BUILD_PYTHON).
if "$mla" --help 2>&1 | grep -q '^  campaign'; then
  flags["campaign run"]="--workers"
  flags["campaign operability"]="--success-threshold"
fi
checked=0
for sub in "${!flags[@]}"; do
  for flag in ${flags[$sub]}; do
    for value in nan inf -1e308 1e308 0x10 12abc; do
      # shellcheck disable=SC2086
      out=$(timeout 20 "$mla" $sub "$flag=$value" < /dev/null 2>&1)
      status=$?
      [[ $status -ne 0 ]] || fail "mla $sub $flag=$value accepted"
      [[ $status -ne 124 ]] || fail "mla $sub $flag=$value ran (timeout) instead of failing"
      [[ "$out" == *"$flag '$value'"* ]] || fail "mla $sub $flag=$value: flag and value not named: $out"
      checked=$((checked + 1))
    done
  done
done
(( checked > 300 )) || fail "only $checked flag checks ran"

# Seeds: negative, beyond 2^64 - 1.
for seed in -5 -1 18446744073709551616; do
  out=$("$mla" pursuit --seed=$seed 2>&1) && fail "pursuit --seed $seed accepted"
  [[ "$out" == *"--seed '$seed'"* ]] || fail "seed $seed not named: $out"
done

# Output paths are checked before the work (each would compute for minutes otherwise).
for cmd in "pursuit --out /proc/mla/out" "run --quiet --out /proc/mla/out" \
           "sea --duration 3600 --dt 0.1 --seed 1 --out /proc/mla/out.csv" \
           "sea spectrum --out-dir /proc/mla/out" \
           "predict campaign --out /proc/mla/out" \
           "kin figure --arm dcma --out /proc/mla/out" \
           "dyn study --scenario dcma-reference-sea --out /proc/mla/out" \
           "scene check dcma-reference-sea --out /proc/mla/out" \
           "calib simulate --arm iiwa --out /proc/mla/out" \
           "calib select-poses --arm iiwa --data none.csv --count 20 --out /proc/mla/out"; do
  start=$SECONDS
  # shellcheck disable=SC2086
  out=$(timeout 20 "$mla" $cmd 2>&1) && fail "mla $cmd accepted"
  (( SECONDS - start <= 5 )) || fail "mla $cmd failed only after $((SECONDS - start)) s"
  [[ "$out" == *"--out"*"/proc/mla"* ]] || fail "mla $cmd: output path not named: $out"
done
"$mla" sea --duration 200 --dt 0.5 --seed 1 --out rec.csv 2> /dev/null || fail "small record"
"$mla" predict train --predictor persistence --data rec.csv --inputs 4 --horizon 2 \
  --out /proc/mla/model.json > out.txt 2>&1 && fail "predict train to /proc accepted"
grep -q -- "--out" out.txt || fail "predict train --out not named: $(cat out.txt)"
"$mla" predict train --predictor persistence --data rec.csv --inputs 4 --horizon 2 \
  --out model.json > /dev/null || fail "persistence model"
"$mla" predict eval --model model.json --data rec.csv --out /proc/mla/eval > out.txt 2>&1 &&
  fail "predict eval to /proc accepted"
grep -q -- "--out" out.txt || fail "predict eval --out not named: $(cat out.txt)"

# A record that does not fit in memory is refused with its size, before any allocation.
out=$(timeout 20 "$mla" sea --duration 1.9e7 --dt 0.1 --seed 1 --out big.csv 2>&1) &&
  fail "a 190e6-sample record was accepted"
[[ "$out" == *"190000000 samples"*"GB"* ]] || fail "record size not given: $out"
[[ ! -e big.csv ]] || fail "big.csv written"

# Flags that do not apply are refused.
out=$("$mla" pursuit --model model.json 2>&1) && fail "--model without --reference predicted accepted"
[[ "$out" == *"--model applies only with --reference predicted"* ]] || fail "--model: $out"
out=$("$mla" predict eval --model model.json --data rec.csv --out e --noise-ppm 3 2>&1) &&
  fail "--noise-ppm without --noise accepted"
[[ "$out" == *"--noise-ppm applies only with --noise"* ]] || fail "--noise-ppm: $out"
out=$("$mla" kin ik --arm dcma --max-iterations 10 < /dev/null 2>&1)
[[ "$out" == *"applies only to a serial robot"* || "$out" == *"error"* ]] || fail "kin --max-iterations: $out"
echo "flags_cli_test: $checked flag checks passed"
