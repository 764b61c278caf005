#!/usr/bin/env bash
# Runs what flies on the drone's companion computer: sliding_map, frontier, viewpoint,
# topology, planner and perception, each in its own supervised process (lib.sh `supervise`,
# as in run_sim.sh). With --sim the simulator runs here too: it stands in for the drone's
# sensors and vehicle, so lidar/points and camera/images stay on this host (docs/deployment.md).
#
#   launch_scripts/companion.sh [--dds PROFILE] [--domain N] [--run-dir DIR]
#       [--mode lockstep|realtime|scaled:RATE|real] [--sim] [--world forest|garage|campus|file:PATH]
#       [--seed N] [--variant NAME] [--no-perception] [--no-camera] [--set component.key=value ...]
#
#   --dds PROFILE   config/dds/PROFILE.xml: loopback, lan_multicast, lan_unicast (default lan_multicast;
#                   a CYCLONEDDS_URI already set wins). LAN profiles read SLIDER_DDS_IFACE etc.
#   --domain N      DDS domain (default $SLIDER_DOMAIN, else 0); must match the ground station.
#   --run-dir DIR   logs go to DIR/logs/companion/ (default runs/<date>-companion)
#   --mode          clock: lockstep/realtime/scaled = simulated (components on sim/clock),
#                   real = real drone (system clock, no simulator). Default lockstep.
#   --sim           also run the simulator here (simulation across hosts: keep it with the sensors).
# Exit code: 0 when every onboard component ended on mission END, else the first failure's code.
set -uo pipefail
source "$(dirname "$0")/lib.sh"

world=forest seed=1 mode=lockstep variant=slider run_dir="" domain="${SLIDER_DOMAIN:-0}"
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
    --no-perception) perception=0; shift ;;
    --no-camera) camera=0; perception=0; shift ;;
    --set) sets+=("$2"); shift 2 ;;
    -h|--help) sed -n '2,18p' "$0"; exit 0 ;;
    *) die "unknown option '$1' (see --help)" ;;
  esac
done

onboard=(sliding_map frontier viewpoint topology planner)
[ $perception -eq 1 ] && onboard+=(perception)
for c in "${onboard[@]}"; do [ -x "$SLIDER_BIN_DIR/slider_$c" ] || die "no $SLIDER_BIN_DIR/slider_$c (build first)"; done

case "$mode" in
  lockstep) clock_args=(--clock sim --lockstep); mode_sets=("sim.clock.mode=lockstep") ;;
  realtime) clock_args=(--clock sim); mode_sets=("sim.clock.mode=realtime") ;;
  scaled:*) clock_args=(--clock sim); mode_sets=("sim.clock.mode=scaled" "sim.clock.rate=${mode#scaled:}") ;;
  real) clock_args=(--clock system); mode_sets=()
        [ $with_sim -eq 1 ] && die "--mode real runs no simulator (drop --sim)" ;;
  *) die "--mode: expected lockstep, realtime, scaled:RATE or real" ;;
esac
resolve_world_and_variant "$world" "$variant"

[ -n "$run_dir" ] || run_dir="$SLIDER_ROOT/runs/$(date +%Y%m%d-%H%M%S)-companion"
logdir="$run_dir/logs/companion"
mkdir -p "$logdir" || die "cannot create $logdir"
rm -f "$logdir/.stopping"
export SLIDER_DOMAIN=$domain
dds_profile "$profile"

launch() {
  local c=$1; shift
  local extra=() cfg=()
  mapfile -d '' extra < <(sets_for "$c")
  [ -f "$SLIDER_CONFIG_DIR/$c.yaml" ] && cfg=(--config "$SLIDER_CONFIG_DIR/$c.yaml")
  supervise "$c" "$logdir" "$SLIDER_BIN_DIR/slider_$c" "${clock_args[@]}" --domain "$domain" "${cfg[@]+"${cfg[@]}"}" \
    "${scenario_cfg[@]+"${scenario_cfg[@]}"}" "${variant_cfg[@]+"${variant_cfg[@]}"}" "$@" "${extra[@]+"${extra[@]}"}"
}
trap 'echo "companion: interrupted, stopping"; stop_all "$logdir"; exit 130' INT TERM

echo "companion: ${onboard[*]}$([ $with_sim -eq 1 ] && echo " + sim") mode=$mode domain=$domain dds=$CYCLONEDDS_URI -> $logdir"
# frontier and planner keep their state in the run's state/ folder (state_sets): a supervisor
# restart resumes from it.
mkdir -p "$run_dir/state"
for c in "${onboard[@]}"; do
  mapfile -d '' st < <(state_sets "$c" "$run_dir")
  launch "$c" "${st[@]+"${st[@]}"}"
done
if [ $with_sim -eq 1 ]; then
  participants=$(IFS=,; echo "${onboard[*]}")
  sim_sets=()
  for s in "${world_sets[@]}" "${mode_sets[@]}"; do sim_sets+=(--set "$s"); done
  sim_sets+=(--set "sim.world.seed=$seed" --set "sim.targets.seed=$((seed + 6))" --set "sim.lockstep.participants=[$participants]")
  [ $camera -eq 0 ] && sim_sets+=(--set "sim.camera.enabled=false")
  launch sim "${sim_sets[@]}"
fi

# Every onboard component exits 0 on mission END (sent by the ground station); the run is
# over when all of them are.
rc=0
for p in "${SUPERVISED_PIDS[@]}"; do
  wait "$p"; r=$?
  [ $rc -eq 0 ] && [ $r -ne 0 ] && rc=$r
done
stop_all "$logdir"
[ -f "$logdir/restarts.log" ] && { echo "companion: restarts:"; cat "$logdir/restarts.log"; }
echo "companion: done (exit $rc)"
exit "$rc"
