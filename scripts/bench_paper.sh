#!/usr/bin/env bash
# The paper's benchmark (Tables II-IV): every world x seed x method, the full stack in
# lockstep with the paper's settings (13 m LiDAR range, 0.2 m observation resolution,
# r_camera = 5 m, r_lidar = 12 m, r_vc = r_nbr = 10 m, v_max = a_max = 5, 16 targets,
# 0.1 m map with a 30x30x8 m window, 30x30x30 m in campus: the defaults in config/).
# Long: not part of the default tests.
#
#   scripts/bench_paper.sh [--quick] [--worlds "forest garage campus"] [--seeds "1 2 3 4 5"]
#                          [--methods "slider f_global recluster epic greedy"] [--out DIR]
#                          [--time-limit S]
# --quick: one forest seed, SLIDER only. Writes DIR/tables.md (and every run under DIR/).
set -euo pipefail
cd "$(dirname "$0")/.."
worlds="forest garage campus" seeds="1 2 3 4 5" methods="slider f_global recluster epic greedy"
out="bench_results/paper-$(date +%Y%m%d-%H%M%S)" time_limit=3600
while [ $# -gt 0 ]; do
  case "$1" in
    --quick) worlds=forest seeds=1 methods=slider; shift ;;
    --worlds) worlds=$2; shift 2 ;;
    --seeds) seeds=$2; shift 2 ;;
    --methods) methods=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --time-limit) time_limit=$2; shift 2 ;;
    *) echo "bench_paper: unknown option $1" >&2; exit 2 ;;
  esac
done
for w in $worlds; do for m in $methods; do for s in $seeds; do
  if [ -e "$out/$w-$m-s$s" ]; then
    echo "bench_paper: error: $out/$w-$m-s$s already exists (run_sim.sh refuses a used run folder); use another --out" >&2
    exit 2
  fi
done; done; done
bash scripts/build.sh >/dev/null
mkdir -p "$out"
runs=()
for w in $worlds; do
  for m in $methods; do
    for s in $seeds; do
      id="$w-$m-s$s"
      echo "bench_paper: $id"
      # Geometric completeness drives the benchmark (the camera renderer would dominate the
      # CPU budget of a 2-core machine); the AprilTag path is measured by issue 7's tests.
      # A search ends when every target is found (exploration time = time to the last target),
      # or at the time limit (completeness below 100 %).
      launch_scripts/run_sim.sh --world "$w" --seed "$s" --variant "$m" --mode lockstep --no-camera \
        --out "$out" --run-id "$id" --time-limit "$time_limit" \
        --set ground_station.mission.end_on_all_targets_found=true >"$out/$id.log" 2>&1 || echo "bench_paper: $id exited $?"
      runs+=("$out/$id")
    done
  done
done
scripts/paper_tables "${runs[@]}" | tee "$out/tables.md"
echo "bench_paper: tables in $out/tables.md"
