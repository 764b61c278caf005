#!/usr/bin/env bash
# Container test (its own command, not part of scripts/test.sh: the image build compiles the
# whole project). Needs root. Steps:
#   1. installs docker.io, docker-compose, debootstrap if missing (Debian packages)
#   2. starts a private dockerd (no iptables, no bridge; own data/exec root and socket under
#      $SLIDER_DOCKER_STATE, default /var/tmp/slider-docker; run at nice $SLIDER_DOCKER_NICE, default 10)
#   3. makes the base image local/debian:bookworm with debootstrap + docker import if missing
#   4. builds slider-dds:latest from docker/Dockerfile (DOCKER_BUILDKIT=0) from a clean copy of
#      the repository (tracked + untracked, not ignored: no build/, no runs/)
#   5. brings docker/compose.yaml up with docker/compose.host.yaml (host network), waits for the
#      ground station to end the forest mission (on the last target, or at the time limit with
#      --full-time), checks the run report: every target found, no collision, no limit violation
#   6. tears everything down (containers, network, volumes, dockerd)
#
#   scripts/compose_test.sh [--world W] [--seed N] [--time-limit S] [--jobs N] [--out DIR]
#       [--skip-build] [--no-load-wait] [--smoke] [--prebuilt [DIR]] [--full-time] [--compare RUN]
#   --full-time    fly to the time limit (default: the mission ends when every target is found)
#   --compare RUN  also check the same outcome as a single-host run folder RUN (run_sim.sh, same
#                  world and seed): the same targets, no collision in either, exploration within 10 %
#   --skip-build   use the slider-dds:latest already in the private engine's store
#   --smoke        no mission: builds only slider_dds_probe (BUILD_TESTS=ON) and checks two
#                  containers of the image talk over DDS through the host-network override
#   --prebuilt     no compilation in docker: docker/Dockerfile.prebuilt packs the host's binaries
#                  (default build/release/bin; Debian 12 build) into the same runtime layout
#   --no-load-wait build even if the 1-minute load average is above 3 (default: wait up to 30 min)
# Exit code: 0 = passed.
set -uo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
world=forest seed=1 time_limit=1800 jobs=2 out="$ROOT/runs" skip_build=0 load_wait=1 smoke=0 prebuilt=""
all_targets=true compare=""
while [ $# -gt 0 ]; do
  case "$1" in
    --world) world=$2; shift 2 ;;
    --seed) seed=$2; shift 2 ;;
    --time-limit) time_limit=$2; shift 2 ;;
    --jobs) jobs=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --skip-build) skip_build=1; shift ;;
    --no-load-wait) load_wait=0; shift ;;
    --smoke) smoke=1; shift ;;
    --prebuilt) if [ $# -gt 1 ] && [ "${2#--}" = "$2" ]; then prebuilt=$2; shift 2; else prebuilt="$ROOT/build/release/bin"; shift; fi ;;
    --full-time) all_targets=false; shift ;;
    --compare) compare=$2; shift 2 ;;
    -h|--help) sed -n '2,27p' "$0"; exit 0 ;;
    *) echo "compose_test: unknown option '$1'" >&2; exit 2 ;;
  esac
done
[ "$(id -u)" -eq 0 ] || { echo "compose_test: needs root" >&2; exit 2; }
say() { echo "compose_test: $*"; }

# 1. packages ------------------------------------------------------------------------------
need=()
for p in docker.io docker-compose debootstrap; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || need+=("$p")
done
if [ ${#need[@]} -gt 0 ]; then
  say "installing ${need[*]}"
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${need[@]}" || exit 2
fi
DOCKER=/usr/bin/docker            # the Debian client, whatever else is on PATH
COMPOSE=/usr/bin/docker-compose

# 2. private dockerd -----------------------------------------------------------------------
STATE=${SLIDER_DOCKER_STATE:-/var/tmp/slider-docker}
mkdir -p "$STATE/data" "$STATE/exec"
SOCK="$STATE/docker.sock"
export DOCKER_HOST="unix://$SOCK"
project="slider$$"
dockerd_pid="" ctx="" compose_files=(-f "$ROOT/docker/compose.yaml" -f "$ROOT/docker/compose.host.yaml")
teardown() {
  if [ -n "$dockerd_pid" ]; then
    if [ $smoke -eq 0 ]; then
      "$COMPOSE" -p "$project" "${compose_files[@]}" logs --no-color >"${logfile:-/dev/null}" 2>&1
      "$COMPOSE" -p "$project" "${compose_files[@]}" down -v --remove-orphans >/dev/null 2>&1
    fi
    "$DOCKER" ps -aq --filter "label=slider.test=$project" | xargs -r "$DOCKER" rm -f >/dev/null 2>&1
    kill -TERM "$dockerd_pid" 2>/dev/null
    for _ in $(seq 100); do kill -0 "$dockerd_pid" 2>/dev/null || break; sleep 0.2; done
    kill -KILL "$dockerd_pid" 2>/dev/null
    say "dockerd stopped"
  fi
  [ -n "$ctx" ] && rm -rf "$ctx"
  return 0
}
trap teardown EXIT
trap 'say interrupted; exit 130' INT TERM

if [ -S "$SOCK" ] && "$DOCKER" info >/dev/null 2>&1; then
  say "a dockerd already answers on $SOCK (not started here, not stopped here)"
else
  rm -f "$SOCK"
  # Containers inherit dockerd's niceness: builds and runs yield to other work on a shared machine.
  nice -n "${SLIDER_DOCKER_NICE:-10}" dockerd --iptables=false --ip6tables=false --bridge=none --data-root "$STATE/data" --exec-root "$STATE/exec" \
    -H "unix://$SOCK" --pidfile "$STATE/dockerd.pid" >"$STATE/dockerd.log" 2>&1 &
  dockerd_pid=$!
  for _ in $(seq 120); do "$DOCKER" info >/dev/null 2>&1 && break; sleep 0.5; done
  "$DOCKER" info >/dev/null 2>&1 || { say "dockerd did not come up (see $STATE/dockerd.log)"; exit 2; }
  say "dockerd $dockerd_pid on $SOCK"
fi

# 3. base image ----------------------------------------------------------------------------
if ! "$DOCKER" image inspect local/debian:bookworm >/dev/null 2>&1; then
  if [ ! -d "$STATE/rootfs-bookworm" ]; then
    say "debootstrap bookworm (minbase) -> $STATE/rootfs-bookworm"
    rm -rf "$STATE/rootfs-bookworm.tmp"
    debootstrap --variant=minbase bookworm "$STATE/rootfs-bookworm.tmp" http://deb.debian.org/debian \
      >"$STATE/debootstrap.log" 2>&1 || { say "debootstrap failed (see $STATE/debootstrap.log)"; exit 2; }
    mv "$STATE/rootfs-bookworm.tmp" "$STATE/rootfs-bookworm"
  fi
  tar -C "$STATE/rootfs-bookworm" -c . | "$DOCKER" import - local/debian:bookworm >/dev/null || exit 2
  say "imported local/debian:bookworm"
fi

# 4. image ---------------------------------------------------------------------------------
image=slider-dds:latest build_args=(--build-arg "JOBS=$jobs")
commit=$(git -C "$ROOT" rev-parse --short HEAD 2>/dev/null || echo unknown)
[ -n "$(git -C "$ROOT" status --porcelain 2>/dev/null)" ] && commit="$commit-dirty"
build_args+=(--build-arg "GIT_COMMIT=$commit")
if [ $smoke -eq 1 ]; then
  image=slider-dds:smoke
  build_args+=(--build-arg BUILD_TESTS=ON --build-arg BUILD_TARGETS=slider_dds_probe)
fi
if [ -n "$prebuilt" ]; then
  image=slider-dds:prebuilt
  [ -x "$prebuilt/slider_ground_station" ] || { say "no binaries in $prebuilt"; exit 2; }
  ctx=$(mktemp -d /tmp/slider_ctx.XXXXXX)
  mkdir -p "$ctx/bin" "$ctx/docker"
  for f in "$prebuilt"/slider_*; do [ -f "$f" ] && [ -x "$f" ] && cp "$f" "$ctx/bin/"; done
  cp -r "$ROOT/config" "$ROOT/launch_scripts" "$ctx/"; cp -r "$ROOT/docker/cyclonedds" "$ctx/docker/"
  for f in $(ldd "$ctx"/bin/* | awk '/=> \// { print $3 }' | sort -u); do
    g=$(readlink -f "$f")  # alternatives (libblas.so.3 -> /etc/alternatives -> ...)
    dpkg -S "$f" 2>/dev/null || dpkg -S "${f#/usr}" 2>/dev/null || dpkg -S "/usr$f" 2>/dev/null \
      || dpkg -S "$g" 2>/dev/null || dpkg -S "${g#/usr}" 2>/dev/null || echo "no package owns $f" >&2
  done | cut -d: -f1 | sort -u | grep -v -- '-dev$' >"$ctx/runtime-packages.txt"
  say "building $image from $prebuilt ($(ls "$ctx/bin" | wc -l) binaries, $(wc -l <"$ctx/runtime-packages.txt") runtime packages)"
  t0=$SECONDS
  DOCKER_BUILDKIT=0 "$DOCKER" build --network host -f "$ROOT/docker/Dockerfile.prebuilt" -t "$image" --build-arg "GIT_COMMIT=$commit" "$ctx" \
    >"$STATE/build.log" 2>&1 || { say "image build failed (tail of $STATE/build.log):"; tail -30 "$STATE/build.log"; exit 1; }
  say "built $image in $((SECONDS - t0)) s, $("$DOCKER" image inspect -f '{{.Size}}' "$image" | awk '{ printf "%.0f MB", $1 / 1e6 }')"
elif [ $skip_build -eq 0 ] || ! "$DOCKER" image inspect "$image" >/dev/null 2>&1; then
  if [ $load_wait -eq 1 ]; then
    for _ in $(seq 180); do
      load=$(cut -d' ' -f1 /proc/loadavg)
      awk -v l="$load" 'BEGIN { exit !(l <= 3) }' && break
      say "load $load > 3: waiting before the image build"; sleep 10
    done
  fi
  ctx=$(mktemp -d /tmp/slider_ctx.XXXXXX)
  (cd "$ROOT" && git ls-files -co --exclude-standard -z | xargs -0 tar -c --ignore-failed-read 2>/dev/null) | tar -C "$ctx" -x
  say "building $image (context $(du -sh "$ctx" | cut -f1), JOBS=$jobs)"
  t0=$SECONDS
  DOCKER_BUILDKIT=0 "$DOCKER" build --network host -f "$ctx/docker/Dockerfile" -t "$image" "${build_args[@]}" "$ctx" \
    >"$STATE/build.log" 2>&1 || { say "image build failed (tail of $STATE/build.log):"; tail -30 "$STATE/build.log"; exit 1; }
  say "built $image in $((SECONDS - t0)) s, $("$DOCKER" image inspect -f '{{.Size}}' "$image" | awk '{ printf "%.0f MB", $1 / 1e6 }')"
fi

domain=$(( (RANDOM % 100) + 120 ))
if [ $smoke -eq 1 ]; then
  # 5'. two containers, host network, DDS on loopback
  say "smoke: probe pub/sub in two containers (host network, domain $domain)"
  common=(--rm --network host --label "slider.test=$project" -e "SLIDER_DOMAIN=$domain"
          -e CYCLONEDDS_URI=file:///opt/slider/config/dds/loopback.xml)
  smoke_dir=$(mktemp -d /tmp/slider_smoke.XXXXXX)
  "$DOCKER" run -d "${common[@]}" -v "$smoke_dir:/out" --name "${project}_sub" "$image" \
    slider_dds_probe --set probe.mode=sub_odom --set probe.out_file=/out/sub.txt >/dev/null
  sleep 2
  "$DOCKER" run "${common[@]}" --name "${project}_pub" "$image" \
    timeout -s INT 6 slider_dds_probe --set probe.mode=pub_odom --set probe.count=100 --set probe.period_s=0.02 >/dev/null 2>&1
  sleep 1
  got=$(wc -l <"$smoke_dir/sub.txt" 2>/dev/null || echo 0)
  "$DOCKER" rm -f "${project}_sub" >/dev/null 2>&1
  rm -rf "$smoke_dir"
  if [ "$got" -ge 95 ]; then say "smoke PASSED ($got/100 samples between containers)"; exit 0; fi
  say "smoke FAILED ($got/100 samples)"; exit 1
fi

# 5. mission -------------------------------------------------------------------------------
run_id="$(date +%Y%m%d-%H%M%S)-compose-$world-s$seed"
mkdir -p "$out"
out=$(cd "$out" && pwd)
logfile="$out/$run_id.compose.log"
export SLIDER_DOMAIN=$domain SLIDER_RUN_ID=$run_id SLIDER_WORLD=$world SLIDER_SEED=$seed \
  SLIDER_TARGET_SEED=$((seed + 6)) SLIDER_TIME_LIMIT_S=$time_limit SLIDER_RUNS=$out SLIDER_IMAGE=$image \
  SLIDER_END_ON_ALL_TARGETS=$all_targets
say "compose up: project $project, domain $domain, world $world, seed $seed -> $out/$run_id"
"$COMPOSE" -p "$project" "${compose_files[@]}" up -d --no-build || { say "compose up failed"; exit 1; }
gs=$("$COMPOSE" -p "$project" "${compose_files[@]}" ps -q ground_station)
[ -n "$gs" ] || { say "no ground_station container"; exit 1; }
t0=$SECONDS
rc=""
while [ $((SECONDS - t0)) -lt $((time_limit + 600)) ]; do
  if [ "$("$DOCKER" inspect -f '{{.State.Status}}' "$gs")" = exited ]; then
    rc=$("$DOCKER" inspect -f '{{.State.ExitCode}}' "$gs"); break
  fi
  sleep 5
done
wall=$((SECONDS - t0))
say "ground station exit code ${rc:-none (timed out)} after $wall s (wall)"
"$COMPOSE" -p "$project" "${compose_files[@]}" ps
restarts=$("$DOCKER" inspect -f '{{.Name}} {{.RestartCount}}' $("$COMPOSE" -p "$project" "${compose_files[@]}" ps -q) | awk '$2 > 0')
[ -n "$restarts" ] && say "restarts: $restarts"
fail=0
[ "$rc" = 0 ] || { say "FAIL ground station did not end the mission with exit 0"; fail=1; }
if [ -f "$out/$run_id/report.md" ] && [ -f "$out/$run_id/report.json" ]; then
  say "report: $out/$run_id/report.md"; sed -n '1,30p' "$out/$run_id/report.md"
  # Outcome checks on the report, not on times: every target, no collision, no limit violation
  # (and, with --compare, the single-host run's outcome).
  checks=(--outcome); runs=("$out/$run_id") labels=(--label compose)
  [ -n "$compare" ] && { checks+=(--same-outcome); runs=("$compare" "$out/$run_id"); labels=(--label single-host --label compose); }
  python3 "$ROOT/scripts/compare_runs" "${labels[@]}" "${checks[@]}" "${runs[@]}" | tee "$out/$run_id/compare.md" \
    || { say "FAIL outcome checks (above)"; fail=1; }   # pipefail: compare_runs' status
else
  say "FAIL no run report in $out/$run_id"; fail=1
fi
say "$([ $fail -eq 0 ] && echo PASSED || echo FAILED) (compose logs: $logfile)"
exit $fail
