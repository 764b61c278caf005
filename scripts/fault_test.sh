#!/usr/bin/env bash
# Fault tests (issue 9): kill -9 each onboard component in turn in the middle of a forest
# mission and check the supervisor brings it back and the search goes on; then a no-fault
# run of the same seed, during which a second ground station is started late.
#
#   scripts/fault_test.sh [--components "sliding_map frontier viewpoint topology planner"]
#       [--world forest] [--seed N] [--time-limit S] [--kill-at S] [--no-baseline] [--no-late-gs]
#       [--bin DIR] [--config-dir DIR] [--out DIR] [--recovery-timeout S] [--all-targets]
#   scripts/fault_test.sh --analyze <out>/fault-<date>-...   # re-run the checks on a finished suite
#
#   --time-limit S   mission time limit of every run (sim seconds, default 180)
#   --kill-at S      kill when the simulator's clock reaches S sim seconds (default 40)
#   --late-at S      start the late ground station at S sim seconds (default: --kill-at)
#   --components ""  no kill run: only the baseline with the late ground station
#   --all-targets    every run ends when all targets are found (the time limit is the bound)
#                    and a kill run passes only if the mission found every target
#   --config-dir DIR configs for every run (default: a copy of config/ taken at the start, in
#                    the suite directory, so that edits during the suite do not change it)
#   --bin DIR        binaries (default build/release/bin); slider_echo must print pid= and
#                    state= on diag/stats lines, the ground station must write
#                    health.supervisor in report.json (both since commit 0c5a327)
#
# One kill run per component (run_sim.sh --no-camera on a private domain, lockstep), then the
# baseline run (no kill, same seed). Per kill run it checks:
#   - the supervisor restarted the component (logs/restarts.log: one line, exit 137) and no
#     other component restarted; the report counts it (health.supervisor, and a new pid on
#     diag/stats: health.components[].restarts)
#   - the new process reports state=running on diag/stats and its output topic flows again
#     (sliding_map map/update, frontier frontier/clusters, viewpoint viewpoint/clusters,
#     topology topology/graph, planner planning/status); the times it took (wall from the
#     kill; sim from the sim time at the kill to the stamp of the first new output)
#   - the mission ran to its end with the report written, 0 collisions, 0 velocity and
#     acceleration violations, the vehicle flew on after the restart and coverage kept growing
# Late ground station (in the baseline run, at --kill-at): a second slider_ground_station
# (auto_start off, not a lockstep participant, own report directory) must show the targets
# found so far and the coverage within its first status lines, hold the frontier clusters
# when stopped (its report), and a late planning/status reader must get the planner's state.
# Output: <out>/fault-<date>/summary.json, summary.csv (+ one run directory per run; the
# runs' echo logs in <run>/echo.log). Prints the table. Exit 0 = every check passed, else 1
# with a one-line reason per failed check ("FAIL <component>: <reason>"); 2 = usage/setup.
# Every process started here is stopped on exit (trap), also on Ctrl-C.
# The whole script is one compound command: bash parses it completely before running it, so
# editing this file while a suite runs cannot change the running suite.
{
set -uo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"

components="sliding_map frontier viewpoint topology planner"
world=forest seed=1 time_limit=180 kill_at=40 late_at="" baseline=1 late_gs=1 bin="$ROOT/build/release/bin"
out="$ROOT/runs" rec_timeout=300 analyze="" config_dir="" all_targets=0
while [ $# -gt 0 ]; do
  case "$1" in
    --components) components=$2; shift 2 ;;
    --world) world=$2; shift 2 ;;
    --seed) seed=$2; shift 2 ;;
    --time-limit) time_limit=$2; shift 2 ;;
    --kill-at) kill_at=$2; shift 2 ;;
    --late-at) late_at=$2; shift 2 ;;
    --no-baseline) baseline=0; late_gs=0; shift ;;
    --no-late-gs) late_gs=0; shift ;;
    --bin) bin=$(cd "$2" && pwd) || exit 2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --config-dir) config_dir=$(cd "$2" && pwd) || exit 2; shift 2 ;;
    --recovery-timeout) rec_timeout=$2; shift 2 ;;
    --analyze) analyze=$2; shift 2 ;;
    --all-targets) all_targets=1; shift ;;
    -h|--help) sed -n '2,35p' "$0"; exit 0 ;;
    *) echo "fault_test: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
done
for c in $components; do
  case "$c" in sliding_map|frontier|viewpoint|topology|planner) ;; *) echo "fault_test: --components: unknown '$c'" >&2; exit 2 ;; esac
done
for b in slider_sim slider_echo slider_ground_station; do
  [ -x "$bin/$b" ] || { echo "fault_test: no $bin/$b (build first or pass --bin)" >&2; exit 2; }
done
export SLIDER_BIN_DIR=$bin

if [ -n "$analyze" ]; then
  suite=$(cd "$analyze" && pwd) || exit 2
  names=()
  for c in sliding_map frontier viewpoint topology planner; do [ -f "$suite/kill_$c.env" ] && names+=("kill_$c"); done
  [ -f "$suite/baseline.env" ] && names+=(baseline)
  [ ${#names[@]} -gt 0 ] || { echo "fault_test: --analyze: no *.env in $suite" >&2; exit 2; }
  kill_at=$(grep -h '^kill_at=' "$suite"/*.env | head -n 1 | cut -d= -f2); kill_at=${kill_at:-40}
else
suite="$out/fault-$(date +%Y%m%d-%H%M%S)-$world-s$seed"
mkdir -p "$suite" || exit 2
# Every run of a suite reads the same configuration: a snapshot of config/ taken now (the
# repository's files may change while the suite runs), unless --config-dir is given.
if [ -z "$config_dir" ]; then cp -r "$ROOT/config" "$suite/config" || exit 2; config_dir="$suite/config"; fi
export SLIDER_CONFIG_DIR=$config_dir
export CYCLONEDDS_URI="file://$config_dir/dds/loopback.xml"   # as run_sim.sh --dds loopback
echo "fault_test: world=$world seed=$seed time limit ${time_limit}s kill at ${kill_at}s, bin $bin, config $SLIDER_CONFIG_DIR -> $suite"

PGIDS=()   # process groups started here (setsid), stopped by id on exit
cleanup() {
  local g
  for g in "${PGIDS[@]+"${PGIDS[@]}"}"; do kill -TERM -- "-$g" 2>/dev/null; done
  for g in "${PGIDS[@]+"${PGIDS[@]}"}"; do
    for _ in $(seq 80); do kill -0 -- "-$g" 2>/dev/null || break; sleep 0.1; done
    kill -KILL -- "-$g" 2>/dev/null
  done
  PGIDS=()
  return 0
}
trap cleanup EXIT
trap 'echo "fault_test: interrupted"; exit 130' INT TERM
start_bg() {  # start_bg LOG CMD... -> LAST_PID (a new session = process group)
  local log=$1; shift
  setsid "$@" >"$log" 2>&1 </dev/null &
  LAST_PID=$!
  PGIDS+=("$LAST_PID")
}
stop_group() {  # stop_group PGID: TERM, up to 8 s, then KILL
  kill -TERM -- "-$1" 2>/dev/null
  for _ in $(seq 80); do kill -0 -- "-$1" 2>/dev/null || break; sleep 0.1; done
  kill -KILL -- "-$1" 2>/dev/null
  wait "$1" 2>/dev/null
  local g keep=()
  for g in "${PGIDS[@]+"${PGIDS[@]}"}"; do [ "$g" = "$1" ] || keep+=("$g"); done
  PGIDS=("${keep[@]+"${keep[@]}"}")
}
now() { date +%s.%N; }
# Last sim time seen on sim/truth in an echo log ("" if none yet).
sim_time() { grep -a ' sim/truth t=' "$1" 2>/dev/null | tail -n 1 | sed 's/.* sim\/truth t=\([0-9.]*\).*/\1/'; }
ge() { awk -v a="$1" -v b="$2" 'BEGIN { exit !(a >= b) }'; }

output_topic() {
  case "$1" in
    sliding_map) echo map/update ;; frontier) echo frontier/clusters ;; viewpoint) echo viewpoint/clusters ;;
    topology) echo topology/graph ;; planner) echo planning/status ;;
  esac
}

# run_mission NAME COMPONENT|"" -> runs one mission; writes $suite/NAME.env (facts for the analysis)
run_mission() {
  local name=$1 victim=$2
  # 220..231: outside run_sim.sh's automatic range (100..199) and netns_test.sh's (120..219);
  # run_sim.sh claims it (lib.sh claim_domain) and fails if another run holds it.
  local domain i
  for i in $(seq 12); do
    domain=$(( 220 + RANDOM % 12 ))
    [ -d "${TMPDIR:-/tmp}/slider-domains/$domain" ] || break
  done
  local run_id
  run_id="$(basename "$suite")-$name"
  local run_dir="$suite/$run_id" env="$suite/$name.env"
  mkdir -p "$run_dir"
  : >"$env"
  local echo_log="$run_dir/echo.log"
  echo "fault_test: [$name] domain $domain -> $run_dir"
  # The topic watcher: every line prefixed with the wall time it arrived.
  start_bg "$run_dir/echo.stderr" bash -c "'$bin/slider_echo' --domain $domain sim/truth diag/stats map/update \
    frontier/clusters viewpoint/clusters topology/graph planning/status targets/detections \
    | perl -MTime::HiRes=time -ne 'BEGIN { \$| = 1 } printf \"%.3f %s\", time, \$_' >'$echo_log'"
  local echo_pg=$LAST_PID
  local t_start
  t_start=$(now)
  start_bg "$suite/$name.run_sim.log" "$ROOT/launch_scripts/run_sim.sh" --world "$world" --seed "$seed" --no-camera \
    --domain "$domain" --time-limit "$time_limit" --out "$suite" --run-id "$run_id" \
    $([ $all_targets -eq 1 ] && echo --set ground_station.mission.end_on_all_targets_found=true)
  local sim_pg=$LAST_PID
  { echo "all_targets=$all_targets"; echo "run_dir=$run_dir"; echo "echo_log=$echo_log"; echo "victim=$victim"; echo "kill_at=$kill_at"; echo "domain=$domain"; echo "t_start=$t_start"; } >>"$env"

  # Wait until the mission is well under way.
  local deadline=$((SECONDS + 600)) st=""
  while :; do
    st=$(sim_time "$echo_log")
    [ -n "$st" ] && ge "$st" "$kill_at" && break
    kill -0 "$sim_pg" 2>/dev/null || { echo "reason=run_sim.sh ended before sim time ${kill_at}s" >>"$env"; break; }
    [ $SECONDS -gt $deadline ] && { echo "reason=sim time ${st:-none} < ${kill_at}s after 600 s wall" >>"$env"; break; }
    sleep 0.5
  done
  echo "t_underway=$(now)" >>"$env"

  if [ -n "$victim" ] && kill -0 "$sim_pg" 2>/dev/null && [ -n "$st" ] && ge "$st" "$kill_at"; then
    local pidf="$run_dir/logs/$victim.pid" old new=""
    old=$(cat "$pidf" 2>/dev/null)
    if [ -z "$old" ] || ! tr '\0' '\n' <"/proc/$old/cmdline" 2>/dev/null | head -n 1 | grep -q "/slider_$victim\$"; then
      echo "reason=no live slider_$victim process in $pidf (pid '${old}')" >>"$env"
    else
      local ks t_kill
      ks=$(sim_time "$echo_log")
      kill -KILL "$old"; t_kill=$(now)
      echo "fault_test: [$name] kill -9 slider_$victim (pid $old) at sim ${ks}s"
      { echo "old_pid=$old"; echo "t_kill=$t_kill"; echo "sim_kill=$ks"; } >>"$env"
      local d2=$((SECONDS + rec_timeout))
      while [ $SECONDS -lt $d2 ]; do
        new=$(cat "$pidf" 2>/dev/null)
        [ -n "$new" ] && [ "$new" != "$old" ] && { echo "new_pid=$new"; echo "t_respawn=$(now)"; } >>"$env" && break
        sleep 0.05
      done
      # Healthy again: wait for state=running on diag/stats with the new pid, and new output.
      local topic
      topic=$(output_topic "$victim")
      while [ -n "$new" ] && [ $SECONDS -lt $d2 ]; do
        grep -aq " diag/stats $victim .* pid=$new state=running" "$echo_log" &&
          awk -v t="$(grep '^t_respawn=' "$env" | cut -d= -f2)" -v tp="$topic" \
            '$2 == tp && $1 > t { f = 1; exit } END { exit !f }' "$echo_log" && break
        kill -0 "$sim_pg" 2>/dev/null || break
        sleep 0.5
      done
    fi
  fi

  if [ "$name" = baseline ] && [ $late_gs -eq 1 ] && [ -n "$late_at" ]; then
    while kill -0 "$sim_pg" 2>/dev/null; do
      st=$(sim_time "$echo_log"); [ -n "$st" ] && ge "$st" "$late_at" && break
      sleep 0.5
    done
  fi
  if [ "$name" = baseline ] && [ $late_gs -eq 1 ] && kill -0 "$sim_pg" 2>/dev/null; then
    late_ground_station "$domain" "$run_dir" "$echo_log" "$env"
  fi

  # The mission ends on its time limit (or by itself): run_sim.sh exits with the ground station.
  local wall_limit=$((SECONDS + time_limit * 8 + 600))
  while kill -0 "$sim_pg" 2>/dev/null && [ $SECONDS -lt $wall_limit ]; do sleep 1; done
  if kill -0 "$sim_pg" 2>/dev/null; then
    echo "reason=run_sim.sh still running $((time_limit * 8 + 600)) s after the kill (stopped)" >>"$env"
    stop_group "$sim_pg"; echo "gs_rc=timeout" >>"$env"
  else
    wait "$sim_pg"; echo "gs_rc=$?" >>"$env"
  fi
  echo "t_end=$(now)" >>"$env"
  stop_group "$echo_pg"
  # Leftovers (a component that did not stop with the run) are a failure of the cleanup.
  local left=""
  for f in "$run_dir"/logs/*.pid; do
    p=$(cat "$f" 2>/dev/null); [ -n "$p" ] && kill -0 "$p" 2>/dev/null && left="$left $(basename "$f" .pid)($p)"
  done
  [ -n "$left" ] && { echo "leftover=$left" >>"$env"; for f in "$run_dir"/logs/*.pid; do kill -KILL "$(cat "$f")" 2>/dev/null; done; }
  echo "fault_test: [$name] done (run_sim exit $(grep '^gs_rc=' "$env" | cut -d= -f2), $(awk -v a="$t_start" -v b="$(now)" 'BEGIN { printf "%.0f", b - a }') s wall)"
}

# late_ground_station DOMAIN RUN_DIR ECHO_LOG ENV: a second ground station joins now.
late_ground_station() {
  local domain=$1 run_dir=$2 echo_log=$3 env=$4
  local late_dir="$run_dir/late_gs" log="$run_dir/late_gs.log"
  mkdir -p "$late_dir"
  local t0 s0
  t0=$(now); s0=$(sim_time "$echo_log")
  echo "fault_test: [baseline] late ground station at sim ${s0}s"
  start_bg "$log" env SLIDER_DOMAIN="$domain" "$bin/slider_ground_station" --clock sim --domain "$domain" \
    --config "$SLIDER_CONFIG_DIR/ground_station.yaml" --set "ground_station.run_dir=$late_dir/late" \
    --set ground_station.mission.auto_start=false --set ground_station.status_period_s=1 \
    --set ground_station.report.plots=false --set ground_station.run_label=late
  local gs=$LAST_PID
  { echo "late_t0=$t0"; echo "late_sim0=$s0"; } >>"$env"
  # Its status lines ("[waiting] t=... cov X% targets a/N (geo g/N) ...") for 20 s of wall time.
  sleep 20
  # A late planning/status reader (what an operator tool started now sees first).
  timeout -s INT 5 env SLIDER_DOMAIN="$domain" "$bin/slider_echo" --domain "$domain" planning/status frontier/clusters \
    >"$run_dir/late_echo.log" 2>&1
  echo "late_t1=$(now)" >>"$env"
  stop_group "$gs"   # SIGTERM: the ground station writes its report on shutdown
  echo "late_sim1=$(sim_time "$echo_log")" >>"$env"
}

names=()
for c in $components; do run_mission "kill_$c" "$c"; names+=("kill_$c"); done
[ $baseline -eq 1 ] && { run_mission baseline ""; names+=(baseline); }
cleanup
fi

python3 - "$suite" "$kill_at" "${names[@]}" <<'PY'
import csv, json, os, re, sys

suite, kill_at, names = sys.argv[1], float(sys.argv[2]), sys.argv[3:]
TOPIC = {"sliding_map": "map/update", "frontier": "frontier/clusters", "viewpoint": "viewpoint/clusters",
         "topology": "topology/graph", "planner": "planning/status"}
fails = []
# The victim's working state as it shows on the bus: (topic, line prefix, regex of a size).
STATE = {"sliding_map": ("diag/stats", "sliding_map ", r"sliding_map\.occupied_cells=(\d+)"),
         "frontier": ("frontier/clusters", "", r"total=(\d+)"),
         "viewpoint": ("viewpoint/clusters", "", r"vcs=(\d+)"),
         "topology": ("topology/graph", "", r"nodes=(\d+)"),
         "planner": ("planning/status", "", r"replans=(\d+)")}
STATE_NAME = {"sliding_map": "occupied cells", "frontier": "frontier clusters", "viewpoint": "viewpoint clusters",
              "topology": "graph nodes", "planner": "replans"}

def env_of(name):
    d = {}
    for line in open(os.path.join(suite, name + ".env")):
        k, _, v = line.rstrip("\n").partition("=")
        if k == "reason" and k in d: d[k] += "; " + v
        else: d.setdefault(k, v)
    return d

def echo_lines(path):
    out = []
    try:
        for line in open(path, errors="replace"):
            p = line.split(" ", 2)
            if len(p) < 3: continue
            try: out.append((float(p[0]), p[1], p[2].rstrip("\n")))
            except ValueError: pass
    except FileNotFoundError: pass
    return out

def stamp(rest):
    m = re.search(r"\bt=([0-9.eE+-]+)", rest)
    return float(m.group(1)) if m else None

def at(series, t, col=1):
    """value of a report series at mission time t (last sample <= t)"""
    v = None
    for row in series:
        if row[0] <= t: v = row[col]
        else: break
    return v

def load_report(run_dir):
    try: return json.load(open(os.path.join(run_dir, "report.json")))
    except (OSError, ValueError) as e: return None

rows = {}
for name in names:
    e = env_of(name)
    victim = e.get("victim", "")
    label = victim or "baseline"
    r = {"run": name, "component": label, "run_dir": e.get("run_dir", "")}
    bad = []
    def check(ok, why):
        if not ok: bad.append(why)
    if e.get("reason"): bad.append(e["reason"])
    rep = load_report(e["run_dir"])
    check(e.get("gs_rc") == "0", "run_sim.sh / ground station exit %s (expected 0)" % e.get("gs_rc"))
    check(rep is not None, "no readable report.json in " + e["run_dir"])
    check(not e.get("leftover"), "processes left after the run:" + e.get("leftover", ""))
    started_s = rep["mission"]["started_s"] if rep else 0.0
    if rep:
        s = rep["safety"]
        r.update(collisions=s["collisions"], velocity_violations=s["velocity_violations"],
                 acceleration_violations=s["acceleration_violations"])
        check(s["collisions"] == 0, "%d collisions" % s["collisions"])
        check(s["velocity_violations"] == 0 and s["acceleration_violations"] == 0,
              "limit violations: velocity %d, acceleration %d" % (s["velocity_violations"], s["acceleration_violations"]))
        t2 = rep["table2"]
        r.update(mission_time_s=round(rep["mission"]["ended_s"] - started_s, 1),
                 end_reason=rep["mission"]["end_reason"],
                 targets_end=t2["targets_found_geometric"], targets_total=t2["targets_total"],
                 coverage_end=round(rep["safety"]["coverage"], 4), distance_m=round(t2["flight_distance_truth_m"] or 0, 1))
    lines = echo_lines(e.get("echo_log", ""))
    restart_lines = []
    try: restart_lines = [l.split() for l in open(os.path.join(e["run_dir"], "logs", "restarts.log")) if l.strip()]
    except FileNotFoundError: pass
    r["restarts_log"] = " ".join("%s:%s" % (l[1], l[2]) for l in restart_lines if len(l) == 3) or "-"
    if victim:
        mine = [l for l in restart_lines if len(l) == 3 and l[1] == victim]
        others = [l for l in restart_lines if len(l) == 3 and l[1] != victim]
        check(len(mine) == 1 and mine[0][2] == "137", "restarts.log: expected one '%s 137' line, got %s" % (victim, mine))
        check(not others, "other components restarted too: %s" % others)
        if rep:
            sv = rep["health"].get("supervisor")
            if sv is None: bad.append("report.json has no health.supervisor (ground station older than 0c5a327)")
            else:
                r["report_supervisor_restarts"] = sv["total_restarts"]
                check(sv["total_restarts"] == 1 and sv["per_component"].get(victim) == 1,
                      "report supervisor count %s %s (expected 1 for %s)" % (sv["total_restarts"], sv["per_component"], victim))
            pid_restarts = {h["component"]: h["restarts"] for h in rep["health"]["components"]}
            r["report_pid_restarts"] = pid_restarts.get(victim)
            check(pid_restarts.get(victim) == 1, "report health.components[%s].restarts = %s (expected 1)" % (victim, pid_restarts.get(victim)))
        tk = float(e["t_kill"]) if e.get("t_kill") else None
        sk = float(e["sim_kill"]) if e.get("sim_kill") else None
        r["killed_at_sim_s"] = sk
        if tk is None:
            bad.append("component was not killed")
        else:
            new = e.get("new_pid")
            check(bool(new), "supervisor did not start a new slider_%s" % victim)
            if e.get("t_respawn"): r["respawn_wall_s"] = round(float(e["t_respawn"]) - tk, 2)
            stats = [(w, rest) for w, tp, rest in lines if tp == "diag/stats" and w > tk and rest.startswith(victim + " ")
                     and ("pid=%s " % new) in rest]
            run = [(w, rest) for w, rest in stats if " state=running " in rest]
            if stats: r["first_stats_wall_s"] = round(stats[0][0] - tk, 2)
            check(bool(run), "no diag/stats state=running from the new %s (pid %s)" % (victim, new))
            if run: r["running_wall_s"] = round(run[0][0] - tk, 2)
            t_resp = float(e["t_respawn"]) if e.get("t_respawn") else tk
            outs = [(w, stamp(rest)) for w, tp, rest in lines if tp == TOPIC[victim] and w > t_resp]
            check(bool(outs), "%s did not flow again after the restart" % TOPIC[victim])
            if outs:
                r["output_wall_s"] = round(outs[0][0] - tk, 2)
                if outs[0][1] is not None and sk is not None: r["output_sim_s"] = round(outs[0][1] - sk, 2)
                # Output gap as the consumers saw it (last sample of the old process -> first new).
                before = [w for w, tp, rest in lines if tp == TOPIC[victim] and w <= tk]
                if before: r["output_gap_wall_s"] = round(outs[0][0] - before[-1], 2)
            # The simulator's stall: sim time during the wall seconds after the kill.
            truth = [(w, stamp(rest)) for w, tp, rest in lines if tp == "sim/truth"]
            after = [s for w, s in truth if w <= tk + 30]
            if after and sk is not None: r["sim_advance_30s_wall"] = round(after[-1] - sk, 2)
            # Working state before the kill, and 10 sim s after it (vs the baseline at that time).
            topic, prefix, rx = STATE[victim]
            vals = [(w, stamp(rest), re.search(rx, rest)) for w, tp, rest in lines if tp == topic and rest.startswith(prefix)]
            vals = [(w, t, int(m.group(1))) for w, t, m in vals if m and t is not None]
            pre = [v for w, t, v in vals if w <= tk]
            post = [v for w, t, v in vals if w > t_resp and sk is not None and t >= sk + 10]
            r["state_measure"] = STATE_NAME[victim]
            r["state_before_kill"] = pre[-1] if pre else None
            r["state_10s_after"] = post[0] if post else None
            r["_state"] = (topic, prefix, rx, sk)
        if rep and sk is not None:
            tm = sk - started_s
            ser = rep["series"]
            cov_k = at(ser["coverage"], tm); tg_k = at(ser["targets_found"], tm)
            r.update(coverage_at_kill=round(cov_k, 4) if cov_k is not None else None, targets_at_kill=tg_k)
            if cov_k is not None:
                check(rep["safety"]["coverage"] > cov_k + 0.005,
                      "coverage did not keep growing after the restart (%.4f at the kill, %.4f at the end)" % (cov_k, rep["safety"]["coverage"]))
            if tg_k is not None: check(r["targets_end"] >= tg_k, "targets went down")
            if e.get("all_targets") == "1":
                t2 = rep["table2"]
                check(t2["targets_found_geometric"] == t2["targets_total"],
                      "mission did not find every target after the restart (%d of %d by %s)" %
                      (t2["targets_found_geometric"], t2["targets_total"], rep["mission"].get("end_reason")))
            traj = [p for p in ser["trajectory"] if p[0] >= tm]
            dist = sum(((b[1]-a[1])**2 + (b[2]-a[2])**2 + (b[3]-a[3])**2) ** 0.5 for a, b in zip(traj, traj[1:]))
            r["distance_after_kill_m"] = round(dist, 1)
            check(dist > 10.0, "the vehicle flew only %.1f m after the kill" % dist)
    else:
        check(not restart_lines, "baseline had restarts: %s" % restart_lines)
        if e.get("late_t0") and rep:
            lt0 = float(e["late_t0"]); r["late_joined_sim_s"] = e.get("late_sim0")
            log = open(os.path.join(e["run_dir"], "late_gs.log"), errors="replace").read().replace("\r", "\n")
            status = [l for l in log.split("\n") if l.startswith("[")]
            m = None
            for l in status:
                m = re.search(r"cov ([0-9.]+)% targets \d+/(\d+|\?) \(geo (\d+)/", l)
                if m: break
            truth = [(w, rest) for w, tp, rest in lines if tp == "sim/truth" and w <= lt0 + 3]
            ref = truth[-1][1] if truth else ""
            rm = re.search(r"seen=(\d+)/(\d+) coverage=([0-9.eE+-]+)", ref)
            check(m is not None, "late ground station printed no status line with coverage/targets")
            if m and rm:
                r["late_gs_first_status"] = status[0][:90]
                r["late_gs_targets"] = "%s/%s" % (m.group(3), m.group(2)); r["truth_targets_at_join"] = "%s/%s" % (rm.group(1), rm.group(2))
                r["late_gs_coverage_pct"] = float(m.group(1)); r["truth_coverage_pct_at_join"] = round(100 * float(rm.group(3)), 1)
                check(int(m.group(3)) >= int(rm.group(1)) and m.group(2) == rm.group(2),
                      "late ground station: targets %s/%s, truth at its start %s/%s" % (m.group(3), m.group(2), rm.group(1), rm.group(2)))
                check(abs(float(m.group(1)) - 100 * float(rm.group(3))) < 2.0,
                      "late ground station: coverage %s%% vs truth %.1f%%" % (m.group(1), 100 * float(rm.group(3))))
            late = load_report(os.path.join(e["run_dir"], "late_gs", "late"))
            check(late is not None, "late ground station wrote no report (late_gs/late/report.json)")
            fcs = [stamp(rest) for w, tp, rest in lines if tp == "frontier/clusters"]
            tot = [re.search(r"total=(\d+)", rest) for w, tp, rest in lines if tp == "frontier/clusters" and w <= float(e["late_t1"])]
            tot = [int(x.group(1)) for x in tot if x]
            if late is not None:
                r["late_gs_frontiers"] = len(late["frontiers"]); r["frontier_total_at_stop"] = tot[-1] if tot else None
                check(len(late["frontiers"]) > 0, "late ground station has no frontier clusters")
                if tot: check(abs(len(late["frontiers"]) - tot[-1]) <= max(5, tot[-1] // 5),
                              "late ground station holds %d frontier clusters, frontier reports %d" % (len(late["frontiers"]), tot[-1]))
            le = open(os.path.join(e["run_dir"], "late_echo.log"), errors="replace").read()
            pm = re.search(r"planning/status t=\S+ state=(\w+)", le)
            r["late_planner_status"] = pm.group(1) if pm else None
            check(pm is not None, "a late planning/status reader got nothing within 5 s")
    r["result"] = "PASS" if not bad else "FAIL"
    r["reasons"] = "; ".join(bad)
    rows[name] = r
    for b in bad: fails.append("FAIL %s: %s" % (label, b))

base = rows.get("baseline")
if base:
    brep = load_report(base["run_dir"])
    for r in rows.values():
        if r["component"] != "baseline" and brep:
            r["baseline_targets_end"] = base.get("targets_end"); r["baseline_coverage_end"] = base.get("coverage_end")
            if r.get("_state") and r["_state"][3] is not None:
                topic, prefix, rx, sk = r["_state"]
                for w, tp, rest in echo_lines(env_of("baseline")["echo_log"]):
                    t = stamp(rest); m = re.search(rx, rest)
                    if tp == topic and rest.startswith(prefix) and m and t is not None and t >= sk + 10:
                        r["baseline_state_10s_after"] = int(m.group(1)); break
for r in rows.values(): r.pop("_state", None)

cols = ["component", "result", "killed_at_sim_s", "respawn_wall_s", "first_stats_wall_s", "running_wall_s", "output_wall_s",
        "output_sim_s", "output_gap_wall_s", "sim_advance_30s_wall", "restarts_log", "report_supervisor_restarts", "report_pid_restarts",
        "collisions", "velocity_violations", "acceleration_violations", "distance_after_kill_m", "coverage_at_kill", "coverage_end",
        "targets_at_kill", "targets_end", "targets_total", "baseline_coverage_end", "baseline_targets_end", "mission_time_s",
        "distance_m", "state_measure", "state_before_kill", "state_10s_after", "baseline_state_10s_after", "late_gs_targets", "truth_targets_at_join", "late_gs_coverage_pct", "truth_coverage_pct_at_join",
        "late_joined_sim_s", "late_gs_frontiers", "frontier_total_at_stop", "late_planner_status", "end_reason", "reasons", "run_dir"]
with open(os.path.join(suite, "summary.csv"), "w", newline="") as f:
    w = csv.DictWriter(f, fieldnames=cols, extrasaction="ignore")
    w.writeheader()
    for r in rows.values(): w.writerow(r)
json.dump({"schema": "slider.fault_test/1", "suite": suite, "kill_at_sim_s": kill_at, "runs": list(rows.values()),
           "passed": not fails, "failures": fails}, open(os.path.join(suite, "summary.json"), "w"), indent=1)

def g(r, k):
    v = r.get(k); return "-" if v is None else str(v)
print("\n| component | result | respawn (wall s) | running (wall s) | output again (wall s) | output again (sim s) | "
      "sim advance 30 s after kill | restarts.log | report (sup/pid) | coll. | viol. | flown after kill (m) | "
      "coverage kill→end (baseline end) | targets kill→end (baseline end) |")
print("|" + "---|" * 14)
for r in rows.values():
    print("| %s | %s | %s | %s | %s | %s | %s | %s | %s/%s | %s | %s/%s | %s | %s → %s (%s) | %s → %s (%s) |" % (
        r["component"], r["result"], g(r, "respawn_wall_s"), g(r, "running_wall_s"), g(r, "output_wall_s"), g(r, "output_sim_s"),
        g(r, "sim_advance_30s_wall"), g(r, "restarts_log"), g(r, "report_supervisor_restarts"), g(r, "report_pid_restarts"),
        g(r, "collisions"), g(r, "velocity_violations"), g(r, "acceleration_violations"), g(r, "distance_after_kill_m"),
        g(r, "coverage_at_kill"), g(r, "coverage_end"), g(r, "baseline_coverage_end"),
        g(r, "targets_at_kill"), g(r, "targets_end"), g(r, "baseline_targets_end")))
print("\n| component | working state | before the kill | 10 sim s after the kill | baseline at that time |\n|---|---|---|---|---|")
for r in rows.values():
    if r.get("state_measure"):
        print("| %s | %s | %s | %s | %s |" % (r["component"], r["state_measure"], g(r, "state_before_kill"), g(r, "state_10s_after"),
                                         g(r, "baseline_state_10s_after")))
if base and base.get("late_gs_targets"):
    print("\nlate ground station (joined at sim %ss): targets %s (truth %s), coverage %s%% (truth %s%%), "
          "frontier clusters %s (frontier reports %s), late planning/status reader: %s" % (
          g(base, "late_joined_sim_s"), g(base, "late_gs_targets"), g(base, "truth_targets_at_join"), g(base, "late_gs_coverage_pct"),
          g(base, "truth_coverage_pct_at_join"), g(base, "late_gs_frontiers"), g(base, "frontier_total_at_stop"),
          g(base, "late_planner_status")))
print("\nsummary: %s/summary.json, summary.csv" % suite)
for f_ in fails: print(f_)
print("fault_test: %s" % ("PASSED" if not fails else "FAILED (%d checks)" % len(fails)))
sys.exit(0 if not fails else 1)
PY
exit $?
}
