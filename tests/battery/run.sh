#!/usr/bin/env bash
# Bit-identity battery of the experiment engine: runs the CLI on fixed seeds (compare, a 200-run
# envelope, a 10-move adaptation sequence, blend, ramp, the other observers and predictors, a
# weak brake with motor braking, the magnet path, replay and identify of a recorded log) and
# prints the SHA-256 of every output, one "hash  name" line each (sha256sum format).
#
#   tests/battery/run.sh                 print the hashes
#   tests/battery/run.sh --check         compare with tests/battery/SHA256SUMS (exit 1 on a change)
#   tests/battery/run.sh --write         rewrite tests/battery/SHA256SUMS
#
# PREDSTOP: the command that runs the CLI (default: "python3 -m predstop"), e.g.
#   PREDSTOP="build/venv/bin/predstop" tests/battery/run.sh --check
# BATTERY_KEEP=DIR keeps the outputs in DIR (default: a temporary folder, removed at the end).
# About 70 s on a loaded 2-core machine.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
sums="$here/SHA256SUMS"
mode="${1:-print}"
read -r -a cli <<< "${PREDSTOP:-python3 -m predstop}"

if [[ -n "${BATTERY_KEEP:-}" ]]; then
  out="$BATTERY_KEEP"
  mkdir -p "$out"
else
  out="$(mktemp -d)"
  trap 'rm -rf "$out"' EXIT
fi

# One case: NAME then the CLI arguments; stdout goes to NAME.out. Exit codes 0 and 3 (a run that
# did not stop, e.g. the weak brake) are results; anything else fails the battery.
case_() {
  local name="$1"
  shift
  local rc=0
  (cd "$out" && "${cli[@]}" "$@" > "$name.out" 2> "$name.err") || rc=$?
  if [[ $rc -ne 0 && $rc -ne 3 ]]; then
    echo "battery: case $name failed (exit $rc):" >&2
    cat "$out/$name.err" >&2
    exit 2
  fi
  echo "$rc" > "$out/$name.rc"
}

# Controllers side by side (trajectory CSVs + summary) on the reference and two other plants.
case_ compare_paper compare --scenario paper --seed 1 --controllers reactive,predictive,pid,mpc --out compare_paper --json
case_ compare_heavy compare --scenario heavy --seed 2 --controllers reactive,predictive,pid --out compare_heavy --json
case_ compare_magnet compare --scenario magnet --seed 3 --controllers predictive --out compare_magnet --json
# The reference run's trajectory (also the log replayed and identified below).
case_ run_paper run --scenario paper --seed 1 --csv run_paper.csv --json
# Predictor, observers and modes.
case_ run_constant_speed run --scenario paper --seed 4 --set controller.predictor=constant_speed --set observer.kind=tracking --csv run_constant_speed.csv --json
case_ run_kalman run --scenario paper --seed 5 --set observer.kind=kalman --csv run_kalman.csv --json
case_ run_blend run --scenario paper --seed 6 --mode blend --csv run_blend.csv --json
case_ run_ramp run --scenario paper --seed 7 --mode ramp --csv run_ramp.csv --json
case_ run_reverse_ramp run --scenario reverse --seed 8 --mode ramp --csv run_reverse_ramp.csv --json
case_ run_reactive run --scenario load-step --seed 9 --controller reactive --csv run_reactive.csv --json
# Brake supervision: a weak brake, detected, with motor braking.
case_ run_weak_brake run --scenario paper --seed 10 --set brake.delivered_pct=30 --set brake.motor_braking_nm=0.02 --csv run_weak_brake.csv --json
# Adaptation across 10 moves (learner + drive identification + bridge cut-off), and the baseline.
case_ moves_braking run --scenario paper --seed 11 --moves 10 --set motion.speed_random_min_dps=60 --set motion.speed_random_max_dps=300 --set brake.fade_per_move_pct=2 --set load.change_per_move_nm=2e-4 --moves-csv moves_braking.csv --csv moves_braking_traj.csv --json
case_ moves_terminal run --scenario paper --seed 12 --moves 10 --set controller.adaptation=terminal --moves-csv moves_terminal.csv --json
case_ moves_blend run --scenario paper --seed 13 --moves 4 --mode blend --moves-csv moves_blend.csv --json
# A 200-run envelope (5 speeds × 5 distances × 8 seeds).
case_ envelope envelope --scenario paper --seed 14 --speeds 40:400:5 --targets 10:360:5 --seeds 8 --csv envelope.csv --json
# A short Monte Carlo sweep with drawn plant keys.
case_ sweep sweep --scenario paper --seed 15 --runs 20 --controllers reactive,predictive --vary plant.inertia_kgm2=4e-4:6e-4 --vary brake.torque_nm=0.016:0.024 --csv sweep.csv --json
# Replay and identify the recorded reference run.
case_ replay replay --input run_paper.csv --csv replay.csv --scenario paper --json
case_ replay_constant_speed replay --input run_paper.csv --csv replay_constant_speed.csv --scenario paper --set controller.predictor=constant_speed --json
case_ identify identify --input run_paper.csv --input moves_braking_traj.csv --output identify.toml --json

# The MPC's solve times are wall-clock: blanked, the rest of each summary row is hashed.
for f in "$out"/compare_*/summary.csv; do
  awk -F, -v OFS=, 'NR == 1 { for (i = 1; i <= NF; ++i) if ($i ~ /^mpc_solve_time/) drop[i] = 1 }
                    { for (i in drop) if (NR > 1) $i = ""; print }' "$f" > "$f.tmp" && mv "$f.tmp" "$f"
done

hashes="$(cd "$out" && find . -type f ! -name '*.err' | sed 's|^\./||' | LC_ALL=C sort | xargs sha256sum)"
case "$mode" in
  print) echo "$hashes" ;;
  --write) echo "$hashes" > "$sums"; echo "wrote $sums ($(wc -l < "$sums") hashes)" ;;
  --check)
    if diff <(cat "$sums") <(echo "$hashes"); then
      echo "battery: $(wc -l < "$sums") outputs identical"
    else
      echo "battery: outputs differ from $sums (< committed, > now)" >&2
      exit 1
    fi
    ;;
  *) echo "usage: $0 [--check|--write]" >&2; exit 2 ;;
esac
