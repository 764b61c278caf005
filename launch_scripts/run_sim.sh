#!/usr/bin/env bash
# Runs a whole simulated search on this host: the simulator, every onboard component and
# the ground station, each in its own supervised process, on a private DDS domain.
#
#   launch_scripts/run_sim.sh [--world forest|garage|campus|file:PATH] [--seed N]
#       [--mode lockstep|realtime|scaled:RATE] [--variant NAME] [--out DIR] [--run-id ID]
#       [--domain N] [--time-limit S] [--no-perception] [--no-camera] [--dds PROFILE]
#       [--set component.key=value ...] [--record DIR]
#
# In lockstep the ground station is a participant too (the simulator waits for its ack each
# step): it then sees every tick and takes every sample at the step it was written, so its
# mission start and end, its metrics and its report are the same for every run of one flight
# (not a participant, it started the mission at whichever tick it got to first, a clock step
# or two apart between two runs on a loaded machine).
#
# --record DIR also runs slider_record (a lockstep participant: the simulator waits for it),
# which writes DIR/scans.slscan, DIR/clusters.fcrec, DIR/map_odom.slmo (and
# DIR/planning_status.csv, what the planner decided at each replan) for the component
# benchmarks (scripts/record_flights.sh). The binary: $SLIDER_RECORD_BIN, else
# $SLIDER_BIN_DIR/slider_record.
#
# Output: runs/<run-id>/ (report.json, report.md, plots, logs/). Exit code: the ground
# station's (0 = mission completed and report written; 3 = aborted: a component was lost).
set -uo pipefail
source "$(dirname "$0")/lib.sh"

world=forest seed=1 mode=lockstep variant=slider out="$SLIDER_ROOT/runs" run_id="" domain="" time_limit=1800
perception=1 camera=1 profile=loopback sets=() record_dir=
while [ $# -gt 0 ]; do
  case "$1" in
    --world) world=$2; shift 2 ;;
    --seed) seed=$2; shift 2 ;;
    --mode) mode=$2; shift 2 ;;
    --variant) variant=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --run-id) run_id=$2; shift 2 ;;
    --domain) domain=$2; shift 2 ;;
    --time-limit) time_limit=$2; shift 2 ;;
    --no-perception) perception=0; shift ;;
    --no-camera) camera=0; perception=0; shift ;;
    --dds) profile=$2; shift 2 ;;
    --set) sets+=("$2"); shift 2 ;;
    --record) record_dir=$2; shift 2 ;;
    -h|--help) sed -n '2,19p' "$0"; exit 0 ;;
    *) die "unknown option '$1' (see --help)" ;;
  esac
done

[ -x "$SLIDER_BIN_DIR/slider_sim" ] || die "no binaries in $SLIDER_BIN_DIR (build first: scripts/build.sh)"
resolve_world_and_variant "$world" "$variant"

onboard=(sliding_map frontier viewpoint topology planner)
[ $perception -eq 1 ] && onboard+=(perception)
clock_args=(--clock sim)
case "$mode" in
  # In lockstep, diag/stats come once per second of SIM time, which on a loaded machine can
  # be slower than real time: the ground station's wall-clock loss detector gets more slack.
  lockstep) clock_args+=(--lockstep); mode_sets=("sim.clock.mode=lockstep"); sets=("ground_station.health.lost_timeout_s=10" "${sets[@]+"${sets[@]}"}") ;;
  realtime) mode_sets=("sim.clock.mode=realtime") ;;
  scaled:*) mode_sets=("sim.clock.mode=scaled" "sim.clock.rate=${mode#scaled:}") ;;
  *) die "--mode: expected lockstep, realtime or scaled:RATE" ;;
esac
lockstep_members=("${onboard[@]}" ground_station)
if [ -n "$record_dir" ]; then
  record_bin=${SLIDER_RECORD_BIN:-$SLIDER_BIN_DIR/slider_record}
  [ -x "$record_bin" ] || die "--record: no slider_record at $record_bin (build it, or set SLIDER_RECORD_BIN)"
  mkdir -p "$record_dir" || die "--record: cannot create $record_dir"
  lockstep_members+=(record)
fi
participants=$(IFS=,; echo "${lockstep_members[*]}")

[ -n "$run_id" ] || run_id="$(date +%Y%m%d-%H%M%S)-$world-$variant-s$seed"
run_id=${run_id//[:\/]/_}
run_dir="$out/$run_id"
logdir="$run_dir/logs"
# A run folder is one run's: the frontier and planner resume from its state/ (a supervisor
# restart within the run), so a second run there would start from the first one's frontier
# clusters and pose history, and mix its logs into the first one's.
if [ -d "$run_dir" ] && [ -n "$(ls -A "$run_dir" 2>/dev/null)" ]; then
  die "run folder $run_dir already exists (a new run would resume its state/); use another --run-id or remove it"
fi
mkdir -p "$logdir" || die "cannot create $logdir"
domain=$(claim_domain "$domain") || exit 2
export SLIDER_DOMAIN=$domain
dds_profile "$profile"

launch() {
  local c=$1; shift
  local extra=()
  mapfile -d '' extra < <(sets_for "$c")
  supervise "$c" "$logdir" "$SLIDER_BIN_DIR/slider_$c" "${clock_args[@]}" --config "$SLIDER_CONFIG_DIR/$c.yaml" \
    "${scenario_cfg[@]+"${scenario_cfg[@]}"}" "${variant_cfg[@]+"${variant_cfg[@]}"}" "$@" "${extra[@]+"${extra[@]}"}"
}

cleanup() { stop_all "$logdir"; release_domain "$domain"; }
trap 'echo "run_sim: interrupted, stopping"; cleanup; exit 130' INT TERM

echo "run_sim: world=$world seed=$seed mode=$mode variant=$variant domain=$domain -> $run_dir"
{
  echo "world: $world"; echo "seed: $seed"; echo "mode: $mode"; echo "variant: $variant"; echo "domain: $domain"
  echo "git_commit: $(git -C "$SLIDER_ROOT" rev-parse HEAD 2>/dev/null || echo unknown)"
} >"$run_dir/run.yaml"

commit=$(git -C "$SLIDER_ROOT" rev-parse --short HEAD 2>/dev/null || echo unknown)
# Every component of the stack is expected; one that never reports or falls silent (health's
# lost_timeout_s) aborts the mission (ground station exit 3): a search with a component gone,
# e.g. a planner that refused its config, measures nothing.
required=$(IFS=,; echo "${onboard[*]},sim")
launch ground_station --set "ground_station.run_dir=$run_dir" --set "ground_station.run_label=$variant" \
  --set "ground_station.health.expected_components=[$required]" --set "ground_station.mission.abort_on_lost=[$required]" \
  --set "ground_station.git_commit=$commit" \
  --set "ground_station.mission.time_limit_s=$time_limit" --set "ground_station.scene=$world"
# frontier and planner keep their state in the run's state/ folder (state_sets): a supervisor
# restart resumes from it.
mkdir -p "$run_dir/state"
for c in "${onboard[@]}"; do
  mapfile -d '' st < <(state_sets "$c" "$run_dir")
  launch "$c" "${st[@]+"${st[@]}"}"
done
if [ -n "$record_dir" ]; then
  supervise record "$logdir" "$record_bin" "${clock_args[@]}" --out "$record_dir" --scene "${world//[^A-Za-z0-9_.-]/_}"
fi
sim_sets=()
for s in "${world_sets[@]}" "${mode_sets[@]}"; do sim_sets+=(--set "$s"); done
sim_sets+=(--set "sim.world.seed=$seed" --set "sim.targets.seed=$((seed + 6))" --set "sim.lockstep.participants=[$participants]")
[ $camera -eq 0 ] && sim_sets+=(--set "sim.camera.enabled=false")
launch sim "${sim_sets[@]}"

# The ground station decides when the mission is over; its exit ends the run.
gs_pid=${SUPERVISED_PIDS[0]}
wait "$gs_pid"; rc=$?
cleanup
if [ -f "$logdir/restarts.log" ]; then echo "run_sim: restarts:"; cat "$logdir/restarts.log"; fi
if [ -f "$run_dir/report.md" ]; then
  echo "run_sim: report: $run_dir/report.md"
  sed -n '1,40p' "$run_dir/report.md"
else
  echo "run_sim: no report written (ground station exit $rc); see $logdir/"
fi
exit "$rc"
