# Shared by the launch scripts: locating binaries and configs, the supervisor, cleanup.
# shellcheck shell=bash

SLIDER_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
: "${SLIDER_BIN_DIR:=$SLIDER_ROOT/build/release/bin}"
: "${SLIDER_CONFIG_DIR:=$SLIDER_ROOT/config}"
export SLIDER_CONFIG_DIR

die() { echo "$(basename "$0"): error: $*" >&2; exit 2; }

# dds_profile NAME -> sets CYCLONEDDS_URI to config/dds/NAME.xml (unless already set)
dds_profile() {
  local f="$SLIDER_CONFIG_DIR/dds/$1.xml"
  [ -f "$f" ] || die "unknown DDS profile '$1' (no $f)"
  export CYCLONEDDS_URI="${CYCLONEDDS_URI:-file://$f}"
}

SUPERVISED_PIDS=()
# supervise NAME LOGDIR CMD...: runs CMD, restarting it when it exits non-zero (crash,
# kill -9) until it exits 0 (mission over) or the run stops. Restarts are logged to
# LOGDIR/restarts.log as "<unix time> <name> <exit code>".
# claim_domain [N]: prints a DDS domain id no other run on this host holds (N if given and
# free, else a free one in 100..199), holding it by a lock directory under
# ${TMPDIR:-/tmp}/slider-domains until the owning process (pid $$) exits; a stale claim
# (its owner gone) is taken over. Concurrent runs on one host then never share a domain.
claim_domain() {
  local want=${1:-} base="${TMPDIR:-/tmp}/slider-domains" d start i
  mkdir -p "$base" || die "cannot create $base"
  start=$(( RANDOM % 100 ))
  for i in $(seq 0 99); do
    d=${want:-$(( 100 + (start + i) % 100 ))}
    if mkdir "$base/$d" 2>/dev/null || { ! kill -0 "$(cat "$base/$d/pid" 2>/dev/null)" 2>/dev/null && rm -rf "$base/$d" && mkdir "$base/$d" 2>/dev/null; }; then
      echo $$ >"$base/$d/pid"
      echo "$d"
      return 0
    fi
    [ -n "$want" ] && die "DDS domain $want is in use by another run on this host (pid $(cat "$base/$d/pid" 2>/dev/null)); pick another --domain"
  done
  die "no free DDS domain in 100..199 (see $base)"
}
release_domain() { rm -rf "${TMPDIR:-/tmp}/slider-domains/$1"; }

supervise() {
  local name=$1 logdir=$2; shift 2
  (
    trap 'kill -TERM "$child" 2>/dev/null; wait "$child" 2>/dev/null; exit 0' TERM INT
    local restarts=0
    while :; do
      "$@" >>"$logdir/$name.log" 2>&1 &
      child=$!
      echo "$child" >"$logdir/$name.pid"
      wait "$child"; rc=$?
      [ "$rc" -eq 0 ] && exit 0
      [ -f "$logdir/.stopping" ] && exit 0
      if [ "$rc" -eq 3 ]; then  # a deliberate end with a failure (the ground station aborted the mission)
        echo "[supervisor] $name ended with exit 3: not restarting" >>"$logdir/$name.log"
        exit 3
      fi
      restarts=$((restarts + 1))
      echo "$(date +%s) $name $rc" >>"$logdir/restarts.log"
      echo "[supervisor] $name exited with $rc: restart #$restarts" >>"$logdir/$name.log"
      if [ "$rc" -eq 2 ]; then  # start-up error (bad config): restarting will not help
        echo "[supervisor] $name failed to start (exit 2): not restarting" >>"$logdir/$name.log"
        exit 2
      fi
      sleep 0.5
    done
  ) &
  SUPERVISED_PIDS+=($!)
}

stop_all() {
  local logdir=$1
  touch "$logdir/.stopping"
  for p in "${SUPERVISED_PIDS[@]}"; do kill -TERM "$p" 2>/dev/null || true; done
  local deadline=$((SECONDS + 5))
  for p in "${SUPERVISED_PIDS[@]}"; do
    while kill -0 "$p" 2>/dev/null && [ $SECONDS -lt $deadline ]; do sleep 0.1; done
  done
  # Anything still alive after 5 s is killed, children included.
  for f in "$logdir"/*.pid; do [ -f "$f" ] && kill -KILL "$(cat "$f")" 2>/dev/null || true; done
  for p in "${SUPERVISED_PIDS[@]}"; do kill -KILL "$p" 2>/dev/null || true; done
  wait 2>/dev/null || true
}

# resolve_world_and_variant WORLD VARIANT: sets world_sets (sim --set values),
# scenario_cfg and variant_cfg (--config arguments) for every launcher.
resolve_world_and_variant() {
  local world=$1 variant=$2 scen
  case "$world" in
    forest|garage|campus) world_sets=("sim.world.kind=$world") ;;
    file:*) world_sets=("sim.world.kind=file" "sim.world.map_path=${world#file:}") ;;
    *) die "--world: unknown world '$world'" ;;
  esac
  scen="$SLIDER_CONFIG_DIR/scenarios/${world%%:*}.yaml"
  scenario_cfg=()
  [ -f "$scen" ] && scenario_cfg=(--config "$scen")
  variant_cfg=()
  if [ "$variant" != slider ]; then
    [ -f "$SLIDER_CONFIG_DIR/variants/$variant.yaml" ] || die "--variant: no config/variants/$variant.yaml"
    variant_cfg=(--config "$SLIDER_CONFIG_DIR/variants/$variant.yaml")
  fi
}

# state_sets COMPONENT RUN_DIR: the --set overrides that keep a component's state in
# RUN_DIR/state/ so that a supervisor restart resumes from it (frontier: L_clu checkpoint and
# pose history; planner: the mission's home), NUL-separated like sets_for.
state_sets() {
  case "$1" in
    frontier) printf -- '--set\0%s\0' "frontier.checkpoint.file=$2/state/frontier.fcrec" ;;
    planner) printf -- '--set\0%s\0' "planner.home_file=$2/state/planner.home" ;;
  esac
}

# sets_for COMPONENT: the --set overrides from the global array `sets` whose first key is
# COMPONENT, NUL-separated as "--set" "key=value" pairs (read with mapfile -d '').
sets_for() {
  local c=$1 s
  for s in "${sets[@]+"${sets[@]}"}"; do [ "${s%%.*}" = "$c" ] && printf -- '--set\0%s\0' "$s"; done
}
