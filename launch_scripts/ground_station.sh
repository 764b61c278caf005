#!/usr/bin/env bash
# Runs the ground station (monitor, metrics, run report, mission commands), supervised like
# run_sim.sh does, and optionally the simulator. Pair it with launch_scripts/companion.sh on
# the drone's computer (same --domain, same --dds profile family).
#
#   launch_scripts/ground_station.sh [--dds PROFILE] [--domain N] [--run-dir DIR]
#       [--mode lockstep|realtime|scaled:RATE|real] [--sim] [--world forest|garage|campus|file:PATH]
#       [--seed N] [--variant NAME] [--time-limit S] [--no-perception] [--no-camera]
#       [--set component.key=value ...]
#
#   --run-dir DIR   the report goes to DIR (report.md, report.json, plots), logs to
#                   DIR/logs/ground_station/ (default runs/<date>-<world>-<variant>-s<seed>)
#   --sim           run the simulator on this side. Only for one host or a fast wired link:
#                   lidar/points and camera/images (~MB/s) then cross the link. Across hosts
#                   run it with the sensors: companion.sh --sim (docs/deployment.md).
#   --no-perception / --no-camera only matter with --sim (the lockstep participant list must
#                   match what companion.sh runs).
# Exit code: the ground station's (0 = mission completed and report written).
set -uo pipefail
source "$(dirname "$0")/lib.sh"

world=forest seed=1 mode=lockstep variant=slider run_dir="" domain="${SLIDER_DOMAIN:-0}" time_limit=1800
perception=1 camera=1 profile=lan_multicast with_sim=0 sets=()
while [ $# -gt 0 ]; do
  case "$1" in
    --dds) profile=$2; shift 2 ;;
    --domain) domain=$2; shift 2 ;;
    --run-dir) run_dir=$2; shift 2 ;;
    --mode) mode=$2; shift 2 ;;
    --sim) with_sim=1; shift ;;
    --world) world=$2; shift 2 ;;
    --seed) seed=$2; shift 2 ;;
    --variant) variant=$2; shift 2 ;;
    --time-limit) time_limit=$2; shift 2 ;;
    --no-perception) perception=0; shift ;;
    --no-camera) camera=0; perception=0; shift ;;
    --set) sets+=("$2"); shift 2 ;;
    -h|--help) sed -n '2,19p' "$0"; exit 0 ;;
    *) die "unknown option '$1' (see --help)" ;;
  esac
done

[ -x "$SLIDER_BIN_DIR/slider_ground_station" ] || die "no $SLIDER_BIN_DIR/slider_ground_station (build first)"
case "$mode" in
  # lockstep: diag/stats come once per second of sim time, slower than wall time on a loaded
  # machine: a longer health timeout, as run_sim.sh sets it.
  lockstep) clock_args=(--clock sim); mode_sets=("sim.clock.mode=lockstep")
            sets=("ground_station.health.lost_timeout_s=10" "${sets[@]+"${sets[@]}"}") ;;
  realtime) clock_args=(--clock sim); mode_sets=("sim.clock.mode=realtime") ;;
  scaled:*) clock_args=(--clock sim); mode_sets=("sim.clock.mode=scaled" "sim.clock.rate=${mode#scaled:}") ;;
  real) clock_args=(--clock system); mode_sets=()
        [ $with_sim -eq 1 ] && die "--mode real runs no simulator (drop --sim)" ;;
  *) die "--mode: expected lockstep, realtime, scaled:RATE or real" ;;
esac
# The ground station is not a lockstep participant (the simulator never waits for the radio
# link); the simulator itself, when run here, is the lockstep coordinator.
sim_clock_args=(--clock sim)
[ "$mode" = lockstep ] && sim_clock_args+=(--lockstep)
resolve_world_and_variant "$world" "$variant"

[ -n "$run_dir" ] || run_dir="$SLIDER_ROOT/runs/$(date +%Y%m%d-%H%M%S)-$world-$variant-s$seed"
logdir="$run_dir/logs/ground_station"
mkdir -p "$logdir" || die "cannot create $logdir"
rm -f "$logdir/.stopping"
export SLIDER_DOMAIN=$domain
dds_profile "$profile"

launch() {
  local c=$1; shift
  local extra=() cfg=()
  mapfile -d '' extra < <(sets_for "$c")
  [ -f "$SLIDER_CONFIG_DIR/$c.yaml" ] && cfg=(--config "$SLIDER_CONFIG_DIR/$c.yaml")
  supervise "$c" "$logdir" "$SLIDER_BIN_DIR/slider_$c" --domain "$domain" "${cfg[@]+"${cfg[@]}"}" \
    "${scenario_cfg[@]+"${scenario_cfg[@]}"}" "${variant_cfg[@]+"${variant_cfg[@]}"}" "$@" "${extra[@]+"${extra[@]}"}"
}
trap 'echo "ground_station: interrupted, stopping"; stop_all "$logdir"; exit 130' INT TERM

echo "ground_station: mode=$mode domain=$domain dds=$CYCLONEDDS_URI$([ $with_sim -eq 1 ] && echo " + sim") -> $run_dir"
{
  echo "world: $world"; echo "seed: $seed"; echo "mode: $mode"; echo "variant: $variant"; echo "domain: $domain"
  echo "deployment: split (ground_station.sh$([ $with_sim -eq 1 ] && echo " --sim"))"; echo "dds: $CYCLONEDDS_URI"
  echo "git_commit: $(git -C "$SLIDER_ROOT" rev-parse HEAD 2>/dev/null || echo unknown)"
} >"$run_dir/run.yaml"

# Keys as read by components/ground_station/node/ground_station_node.cpp.
launch ground_station "${clock_args[@]}" --set "ground_station.run_dir=$run_dir" --set "ground_station.run_label=$variant" \
  --set "ground_station.mission.time_limit_s=$time_limit" --set "ground_station.scene=$world" \
  --set "ground_station.git_commit=$(git -C "$SLIDER_ROOT" rev-parse --short HEAD 2>/dev/null || echo unknown)"
if [ $with_sim -eq 1 ]; then
  echo "ground_station: WARNING: simulator on the ground side: lidar/points and camera/images cross the link" >&2
  onboard=(sliding_map frontier viewpoint topology planner)
  [ $perception -eq 1 ] && onboard+=(perception)
  participants=$(IFS=,; echo "${onboard[*]}")
  sim_sets=()
  for s in "${world_sets[@]}" "${mode_sets[@]}"; do sim_sets+=(--set "$s"); done
  sim_sets+=(--set "sim.world.seed=$seed" --set "sim.targets.seed=$((seed + 6))" --set "sim.lockstep.participants=[$participants]")
  [ $camera -eq 0 ] && sim_sets+=(--set "sim.camera.enabled=false")
  launch sim "${sim_clock_args[@]}" "${sim_sets[@]}"
fi

gs_pid=${SUPERVISED_PIDS[0]}
wait "$gs_pid"; rc=$?
stop_all "$logdir"
[ -f "$logdir/restarts.log" ] && { echo "ground_station: restarts:"; cat "$logdir/restarts.log"; }
if [ -f "$run_dir/report.md" ]; then
  echo "ground_station: report: $run_dir/report.md"
  sed -n '1,40p' "$run_dir/report.md"
else
  echo "ground_station: no report written (exit $rc); see $logdir/"
fi
exit "$rc"
