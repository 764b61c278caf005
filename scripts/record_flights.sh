#!/usr/bin/env bash
# Records a simulator flight per world for the component benchmarks (scripts/bench_components.sh):
# the whole stack in lockstep with slider_record as an extra participant.
#
#   scripts/record_flights.sh [--worlds forest,garage,campus] [--seed N] [--time-limit S]
#                             [--out DIR] [--camera] [-- extra run_sim.sh options]
#
# Output (not in git, large): DIR/<world>/{scans.slscan,clusters.fcrec,map_odom.slmo,planning_status.csv,flight.txt}
# and the run itself in DIR/<world>/run/ (report, logs). DIR defaults to bench_results/flights.
# Defaults: seed 1, 120 s of sim time, no camera (the benches need no images).
# slider_record: $SLIDER_RECORD_BIN, else $SLIDER_BIN_DIR/slider_record (build/release/bin).
set -uo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
worlds=forest,garage,campus seed=1 time_limit=120 out="$root/bench_results/flights" camera=(--no-camera) extra=()
die() { echo "record_flights: error: $*" >&2; exit 2; }
while [ $# -gt 0 ]; do
  case "$1" in
    --worlds) worlds=$2; shift 2 ;;
    --seed) seed=$2; shift 2 ;;
    --time-limit) time_limit=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --camera) camera=(); shift ;;
    --) shift; extra=("$@"); break ;;
    -h|--help) sed -n '2,12p' "$0"; exit 0 ;;
    *) die "unknown option '$1' (see --help)" ;;
  esac
done
[[ "$seed" =~ ^[0-9]+$ ]] || die "--seed: expected a non-negative integer, got '$seed'"
[[ "$time_limit" =~ ^[0-9]+([.][0-9]+)?$ ]] || die "--time-limit: expected seconds, got '$time_limit'"
: "${SLIDER_BIN_DIR:=$root/build/release/bin}"
export SLIDER_RECORD_BIN="${SLIDER_RECORD_BIN:-$SLIDER_BIN_DIR/slider_record}"
[ -x "$SLIDER_RECORD_BIN" ] || die "no slider_record at $SLIDER_RECORD_BIN (build it, or set SLIDER_RECORD_BIN)"

rc_all=0
IFS=, read -r -a list <<<"$worlds"
for w in "${list[@]}"; do
  dir="$out/$w"
  rm -rf "$dir" && mkdir -p "$dir" || die "cannot create $dir"
  echo "record_flights: $w (seed $seed, ${time_limit} s sim time) -> $dir"
  start=$(date +%s)
  "$root/launch_scripts/run_sim.sh" --world "$w" --seed "$seed" --time-limit "$time_limit" "${camera[@]+"${camera[@]}"}" \
    --out "$dir" --run-id run --record "$dir" "${extra[@]+"${extra[@]}"}" >"$dir/run_sim.log" 2>&1
  rc=$?
  wall=$(( $(date +%s) - start ))
  {
    echo "world: $w"; echo "seed: $seed"; echo "time_limit_s: $time_limit"; echo "run_sim_exit: $rc"; echo "wall_s: $wall"
    echo "git_commit: $(git -C "$root" rev-parse HEAD 2>/dev/null || echo unknown)"
    for f in scans.slscan clusters.fcrec map_odom.slmo; do
      [ -f "$dir/$f" ] && echo "bytes.$f: $(stat -c %s "$dir/$f")"
    done
    grep -h "recorded .* scans" "$dir/run/logs/record.log" 2>/dev/null | tail -1 | sed 's/^.*recorded/recorded:/'
  } >"$dir/flight.txt"
  if [ $rc -ne 0 ] || ! tail -n 1 "$dir/clusters.fcrec" 2>/dev/null | grep -qx end; then
    echo "record_flights: $w FAILED (run_sim exit $rc; see $dir/run_sim.log and $dir/run/logs/)" >&2
    rc_all=1
  fi
  sed 's/^/  /' "$dir/flight.txt"
done
exit $rc_all
