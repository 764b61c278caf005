#!/usr/bin/env bash
# Distributed test: two network namespaces joined by a veth pair play the drone's companion
# computer (10.200.0.1) and the ground station (10.200.0.2). Needs root (ip netns).
#
#   scripts/netns_test.sh [--dds lan_multicast|lan_unicast] [--bin DIR] [--world W] [--seed N]
#       [--mode lockstep|realtime|scaled:R] [--time-limit S] [--cut SECONDS] [--cut-at SECONDS]
#       [--out DIR] [--compare RUN_DIR] [--no-camera] [--set component.key=value ...]
#       [--probe] [--keep]
#
# Mission mode (default): companion.sh --sim in the companion namespace, ground_station.sh in
#   the other; waits for the mission end, checks the run report, prints the bytes/s across the
#   link in each direction (from the veth counters, sampled every second into link.csv).
#   --cut S      take the link down for S seconds, --cut-at seconds after start (default 60):
#                checks the drone side keeps flying (odom keeps arriving and changing on the
#                companion side), the ground station's mission time freezes, and it catches up
#                when the link returns (its mission time advances again; recovery time printed).
#   --compare D  print scripts/compare_runs of a single-host run D (run_sim.sh, same world,
#                seed and --set options) next to this run and check the outcome is the same:
#                the same targets found, no collision in either, exploration times within 10 %.
#   --no-camera, --set  passed to companion.sh and ground_station.sh (each applies the keys of
#                its own components), e.g. --set ground_station.mission.end_on_all_targets_found=true.
# Probe mode (--probe): no mission, only the DDS probe (slider_dds_probe, which keeps running
#   after its count: stopped with SIGINT after 6 s): discovery and
#   delivery across the veth with the profile, traffic of a subscribed vs an unsubscribed
#   topic, and delivery after a link cut (--cut, default 10 s).
# Everything created (namespaces, veth, processes) is removed on exit, also on failure.
# Exit code: 0 = all checks passed.
set -uo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"

profile=lan_multicast bin="" world=forest seed=1 mode=lockstep time_limit=1800 cut=0 cut_at=60
out="$ROOT/runs" probe=0 keep=0 compare="" pass=()
while [ $# -gt 0 ]; do
  case "$1" in
    --dds) profile=$2; shift 2 ;;
    --bin) bin=$2; shift 2 ;;
    --world) world=$2; shift 2 ;;
    --seed) seed=$2; shift 2 ;;
    --mode) mode=$2; shift 2 ;;
    --time-limit) time_limit=$2; shift 2 ;;
    --cut) cut=$2; shift 2 ;;
    --cut-at) cut_at=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --compare) compare=$2; shift 2 ;;
    --no-camera) pass+=(--no-camera); shift ;;
    --set) pass+=(--set "$2"); shift 2 ;;
    --probe) probe=1; shift ;;
    --keep) keep=1; shift ;;
    -h|--help) sed -n '2,25p' "$0"; exit 0 ;;
    *) echo "netns_test: unknown option '$1'" >&2; exit 2 ;;
  esac
done
[ "$(id -u)" -eq 0 ] || { echo "netns_test: needs root (ip netns)" >&2; exit 2; }
case "$profile" in lan_multicast|lan_unicast) ;; *) echo "netns_test: --dds lan_multicast or lan_unicast" >&2; exit 2 ;; esac
if [ -z "$bin" ]; then
  for d in "$ROOT/build/release/bin" "$ROOT"/build/*/bin; do
    if [ $probe -eq 1 ]; then [ -x "$d/slider_dds_probe" ] && { bin=$d; break; }
    else [ -x "$d/slider_sim" ] && [ -x "$d/slider_planner" ] && [ -x "$d/slider_ground_station" ] && { bin=$d; break; }; fi
  done
fi
[ -n "$bin" ] || { echo "netns_test: no binaries found (build the release preset or pass --bin)" >&2; exit 2; }
export SLIDER_BIN_DIR=$bin SLIDER_CONFIG_DIR="$ROOT/config"

# Unique names: several engineers may run this at once. Interface names <= 15 characters.
NA="slider_c$$" NB="slider_g$$" VA="slc$$" VB="slg$$"
IPA=10.200.0.1 IPB=10.200.0.2
export SLIDER_DDS_IFACE=10.200.0.0 SLIDER_DDS_PEER1=$IPA SLIDER_DDS_PEER2=$IPB
export CYCLONEDDS_URI="file://$ROOT/config/dds/$profile.xml"
domain=$(( (RANDOM % 100) + 120 ))
export SLIDER_DOMAIN=$domain

PGIDS=()  # process groups started here (setsid), killed by id on exit
work=""
cleanup() {
  local g
  for g in "${PGIDS[@]+"${PGIDS[@]}"}"; do kill -TERM -- "-$g" 2>/dev/null; done
  for g in "${PGIDS[@]+"${PGIDS[@]}"}"; do
    for _ in $(seq 50); do kill -0 -- "-$g" 2>/dev/null || break; sleep 0.1; done
    kill -KILL -- "-$g" 2>/dev/null
  done
  ip netns del "$NA" 2>/dev/null; ip netns del "$NB" 2>/dev/null
  ip link del "$VA" 2>/dev/null
  [ $probe -eq 1 ] && [ $keep -eq 0 ] && [ -n "$work" ] && rm -rf "$work"
  return 0
}
trap cleanup EXIT
trap 'echo "netns_test: interrupted"; exit 130' INT TERM

fail=0
check() {  # check "description" CONDITION...
  local what=$1; shift
  if "$@"; then echo "  PASS $what"; else echo "  FAIL $what"; fail=1; fi
}
start_in() {  # start_in NS LOG CMD... -> sets LAST_PID (a new session, killed on exit)
  local ns=$1 log=$2; shift 2
  setsid ip netns exec "$ns" "$@" >"$log" 2>&1 &
  LAST_PID=$!
  PGIDS+=("$LAST_PID")
}
ctr() { ip netns exec "$NA" cat "/sys/class/net/$VA/statistics/$1"; }  # companion-side counters
link_down() { ip -n "$NA" link set "$VA" down; }
link_up() { ip -n "$NA" link set "$VA" up; }
nlines() { [ -f "$1" ] && wc -l <"$1" || echo 0; }
rate() { awk -v b="$1" -v t="$2" 'BEGIN { if (t <= 0) print "n/a"; else printf "%.0f", b / t }'; }

echo "netns_test: namespaces $NA ($IPA) <-> $NB ($IPB) via $VA/$VB, profile $profile, domain $domain, bin $bin"
ip netns add "$NA" && ip netns add "$NB" && ip link add "$VA" type veth peer name "$VB" &&
  ip link set "$VA" netns "$NA" && ip link set "$VB" netns "$NB" &&
  ip -n "$NA" addr add "$IPA/24" dev "$VA" && ip -n "$NB" addr add "$IPB/24" dev "$VB" &&
  ip -n "$NA" link set lo up && ip -n "$NB" link set lo up &&
  ip -n "$NA" link set "$VA" up && ip -n "$NB" link set "$VB" up || { echo "netns_test: namespace setup failed" >&2; exit 2; }
# veth carrier needs a moment
for _ in $(seq 50); do ip -n "$NA" link show "$VA" | grep -q "LOWER_UP" && break; sleep 0.1; done

# ---------------------------------------------------------------------------------------------
if [ $probe -eq 1 ]; then
  work=$(mktemp -d /tmp/slider_netns.XXXXXX)
  P="$bin/slider_dds_probe"
  echo "netns_test: probe mode, work dir $work"

  echo "[1] discovery + delivery $IPA -> $IPB (200 odom samples at 50 Hz)"
  start_in "$NB" "$work/sub.log" "$P" --set probe.mode=sub_odom --set "probe.out_file=$work/sub.txt"; sub=$LAST_PID
  sleep 1
  tx0=$(ctr tx_bytes) rx0=$(ctr rx_bytes) t0=$(date +%s.%N)
  ip netns exec "$NA" timeout -s INT 6 "$P" --set probe.mode=pub_odom --set probe.count=200 --set probe.period_s=0.02 >"$work/pub.log" 2>&1
  sleep 0.5
  tx1=$(ctr tx_bytes) rx1=$(ctr rx_bytes) t1=$(date +%s.%N)
  got=$(nlines "$work/sub.txt")
  check "subscriber across the veth got $got/200 samples (>= 190; best effort)" [ "$got" -ge 190 ]
  dt=$(awk -v a="$t0" -v b="$t1" 'BEGIN { print b - a }')
  echo "  link companion->ground $((tx1 - tx0)) B in ${dt}s = $(rate $((tx1 - tx0)) "$dt") B/s; ground->companion $(rate $((rx1 - rx0)) "$dt") B/s"
  sub_bytes=$((tx1 - tx0))

  echo "[2] same publisher, the other side only runs an unsubscribed participant (pub_status)"
  kill -TERM -- "-$sub" 2>/dev/null; wait "$sub" 2>/dev/null
  start_in "$NB" "$work/other.log" "$P" --set probe.mode=pub_status; other=$LAST_PID
  sleep 1
  tx0=$(ctr tx_bytes) t0=$(date +%s.%N)
  ip netns exec "$NA" timeout -s INT 6 "$P" --set probe.mode=pub_odom --set probe.count=200 --set probe.period_s=0.02 >"$work/pub2.log" 2>&1
  sleep 0.5
  tx1=$(ctr tx_bytes) t1=$(date +%s.%N)
  dt=$(awk -v a="$t0" -v b="$t1" 'BEGIN { print b - a }')
  echo "  link companion->ground $((tx1 - tx0)) B in ${dt}s = $(rate $((tx1 - tx0)) "$dt") B/s (discovery only)"
  check "unsubscribed topic does not cross the link ($((tx1 - tx0)) B < half of subscribed $sub_bytes B)" [ $(( (tx1 - tx0) * 2 )) -lt "$sub_bytes" ]
  kill -TERM -- "-$other" 2>/dev/null; wait "$other" 2>/dev/null

  [ "$cut" -gt 0 ] || cut=10
  echo "[3] link cut for ${cut}s during a 20 Hz odom stream"
  start_in "$NB" "$work/sub3.log" "$P" --set probe.mode=sub_odom --set "probe.out_file=$work/sub3.txt"; sub=$LAST_PID
  n=$(( (cut + 20) * 20 ))
  start_in "$NA" "$work/pub3.log" "$P" --set probe.mode=pub_odom --set "probe.count=$n" --set probe.period_s=0.05; pub=$LAST_PID
  sleep 5
  before=$(nlines "$work/sub3.txt")
  link_down; tdown=$(date +%s.%N)
  sleep 1; during0=$(nlines "$work/sub3.txt")
  sleep $((cut - 1))
  during1=$(nlines "$work/sub3.txt")
  link_up; tup=$(date +%s.%N)
  rec=""
  for _ in $(seq 600); do
    if [ "$(nlines "$work/sub3.txt")" -gt "$during1" ]; then rec=$(awk -v a="$tup" -v b="$(date +%s.%N)" 'BEGIN { printf "%.2f", b - a }'); break; fi
    sleep 0.1
  done
  check "samples before the cut ($before)" [ "$before" -gt 0 ]
  check "no samples during the cut ($during0 -> $during1)" [ "$during1" -eq "$during0" ]
  check "delivery resumes after the link returns (after ${rec:-never} s)" [ -n "$rec" ]
  kill -0 "$pub" 2>/dev/null; pub_alive=$?
  check "publisher kept running through the cut" [ $pub_alive -eq 0 ]
  echo "netns_test: probe mode $( [ $fail -eq 0 ] && echo PASSED || echo FAILED)"
  exit $fail
fi

# ---------------------------------------------------------------------------------------------
run_id="$(date +%Y%m%d-%H%M%S)-netns-$world-s$seed"
run_dir="$out/$run_id"
mkdir -p "$run_dir/logs" || exit 2
echo "netns_test: mission world=$world seed=$seed mode=$mode -> $run_dir"
start_in "$NB" "$run_dir/logs/ground_station.sh.log" "$ROOT/launch_scripts/ground_station.sh" --dds "$profile" \
  --domain "$domain" --run-dir "$run_dir" --mode "$mode" --world "$world" --seed "$seed" --time-limit "$time_limit" \
  "${pass[@]+"${pass[@]}"}"
gs=$LAST_PID
start_in "$NA" "$run_dir/logs/companion.sh.log" "$ROOT/launch_scripts/companion.sh" --dds "$profile" \
  --domain "$domain" --run-dir "$run_dir" --mode "$mode" --world "$world" --seed "$seed" --sim \
  "${pass[@]+"${pass[@]}"}"
comp=$LAST_PID
# Mission time as the ground station last printed it (status line "t=12.3s"), "" if none yet.
gs_time() { tr '\r' '\n' <"$run_dir/logs/ground_station/ground_station.log" 2>/dev/null | grep -o 't=[0-9.]*s' | tail -n 1 | tr -d 'ts='; }
gt() { awk -v a="$1" -v b="$2" 'BEGIN { exit !(a > b) }'; }

echo "t_s,companion_tx_bytes,companion_rx_bytes" >"$run_dir/link.csv"
tx0=$(ctr tx_bytes) rx0=$(ctr rx_bytes) start=$SECONDS
cut_done=0 rec=""
while kill -0 "$gs" 2>/dev/null; do
  el=$((SECONDS - start))
  echo "$el,$(ctr tx_bytes),$(ctr rx_bytes)" >>"$run_dir/link.csv"
  if [ "$cut" -gt 0 ] && [ $cut_done -eq 0 ] && [ $el -ge "$cut_at" ]; then
    g0=$(gs_time)
    echo "netns_test: t=${el}s link DOWN for ${cut}s (ground station at mission time ${g0:-?} s)"
    link_down
    # Watch odometry on the drone side while the link is down. The watcher (slider_dds_probe)
    # lives only while the link is down, so the ground station never sees it as a component.
    start_in "$NA" "$run_dir/logs/odom_companion.log" "$bin/slider_dds_probe" --set probe.mode=sub_odom \
      --set "probe.out_file=$run_dir/odom_during_cut.txt"
    watcher=$LAST_PID
    sleep 2; a0=$(nlines "$run_dir/odom_during_cut.txt"); x0=$(tail -n 1 "$run_dir/odom_during_cut.txt" 2>/dev/null | cut -d' ' -f3)
    sleep $((cut > 3 ? cut - 3 : 1)); a1=$(nlines "$run_dir/odom_during_cut.txt"); x1=$(tail -n 1 "$run_dir/odom_during_cut.txt" 2>/dev/null | cut -d' ' -f3)
    kill -INT -- "-$watcher" 2>/dev/null; sleep 1
    g1=$(gs_time)
    link_up; tup=$(date +%s.%N); echo "netns_test: link UP (ground station at ${g1:-?} s; drone odom x ${x0:-?} -> ${x1:-?} during the cut)"
    for _ in $(seq 1200); do
      g2=$(gs_time)
      if [ -n "$g2" ] && [ -n "$g1" ] && gt "$g2" "$(awk -v a="$g1" 'BEGIN { print a + 1 }')"; then
        rec=$(awk -v a="$tup" -v b="$(date +%s.%N)" 'BEGIN { printf "%.2f", b - a }'); break
      fi
      kill -0 "$gs" 2>/dev/null || break
      sleep 0.1
    done
    echo "netns_test: ground station mission time ${g1:-?} s -> ${g2:-?} s, ${rec:-no} catch-up after link up"
    cut_done=1
  fi
  if [ $((SECONDS - start)) -gt $((time_limit + 600)) ]; then echo "netns_test: ground station still running after the time limit"; break; fi
  sleep 1
done
wait "$gs" 2>/dev/null; gs_rc=$?
tx1=$(ctr tx_bytes) rx1=$(ctr rx_bytes) dur=$((SECONDS - start))
for _ in $(seq 300); do kill -0 "$comp" 2>/dev/null || break; sleep 0.1; done
kill -0 "$comp" 2>/dev/null; comp_alive=$?

echo "netns_test: results"
check "ground station exited 0 (got $gs_rc)" [ "$gs_rc" -eq 0 ]
report_ok=1; [ -f "$run_dir/report.md" ] && [ -f "$run_dir/report.json" ] || report_ok=0
check "run report written ($run_dir/report.md, report.json)" [ $report_ok -eq 1 ]
check "companion side ended within 30 s of the ground station" [ $comp_alive -ne 0 ]
if [ "$cut" -gt 0 ]; then
  if [ $cut_done -eq 1 ]; then
    check "drone side kept running during the cut (odom on the companion side: $a0 -> $a1 samples)" [ "$a1" -gt "$a0" ]
    moved=0; [ -n "${x0:-}" ] && [ "${x0:-}" != "${x1:-}" ] && moved=1
    check "drone side kept moving during the cut (odom x ${x0:-?} -> ${x1:-?})" [ $moved -eq 1 ]
    frozen=0; [ -n "$g0" ] && [ -n "$g1" ] && ! gt "$g1" "$(awk -v a="$g0" 'BEGIN { print a + 2 }')" && frozen=1
    check "ground station frozen during the cut (mission time ${g0:-?} -> ${g1:-?} s)" [ $frozen -eq 1 ]
    check "ground station caught up after the link returned (after ${rec:-never} s; status every ground_station.status_period_s)" [ -n "$rec" ]
  else
    check "link cut happened (mission shorter than --cut-at $cut_at s)" false
  fi
fi
echo "netns_test: link traffic over ${dur}s: companion->ground $((tx1 - tx0)) B = $(rate $((tx1 - tx0)) $dur) B/s;" \
  "ground->companion $((rx1 - rx0)) B = $(rate $((rx1 - rx0)) $dur) B/s (per-second samples: $run_dir/link.csv)"
awk -F, 'NR > 2 { d = $2 - p; if (d > m) m = d } { p = $2 } END { if (NR > 2) print "netns_test: peak companion->ground " m " B/s" }' "$run_dir/link.csv"
if [ -n "$compare" ] && [ -f "$run_dir/report.json" ]; then
  echo "netns_test: single host ($compare) vs two namespaces ($run_dir):"
  python3 "$ROOT/scripts/compare_runs" --label single-host --label netns --same-outcome "$compare" "$run_dir" \
    | tee "$run_dir/compare.md"
  same=$(grep '^same outcome' "$run_dir/compare.md")
  check "${same:-same outcome: no comparison}" [ "${same#same outcome yes}" != "$same" ]
fi
echo "netns_test: $( [ $fail -eq 0 ] && echo PASSED || echo FAILED) (logs: $run_dir/logs/)"
exit $fail
