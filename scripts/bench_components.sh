#!/usr/bin/env bash
# Runs the component benchmarks (frontier_bench, vptopo_bench, planner_bench) on every
# recorded flight (scripts/record_flights.sh) and writes one Markdown table per bench with the
# paper's figures beside ours.
#
#   scripts/bench_components.sh [--flights DIR] [--out DIR] [--worlds forest,garage,campus]
#                               [--bin DIR] [--skip-run]
#
# Input:  DIR/<world>/{scans.slscan,clusters.fcrec,map_odom.slmo} (default bench_results/flights)
# Output: OUT/<world>/{frontier,vptopo,planner}_bench.json and OUT/components.md (default
#         bench_results/components); the tables are printed too. --skip-run only rebuilds the
#         tables from existing JSON. Bench binaries: --bin, else $SLIDER_BIN_DIR, else
#         build/release/bin. Times are thread CPU time per call (mean ± std, p50 / p95).
set -uo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
flights="$root/bench_results/flights" out="$root/bench_results/components" worlds="" bin="${SLIDER_BIN_DIR:-$root/build/release/bin}"
skip_run=0
die() { echo "bench_components: error: $*" >&2; exit 2; }
while [ $# -gt 0 ]; do
  case "$1" in
    --flights) flights=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --worlds) worlds=$2; shift 2 ;;
    --bin) bin=$2; shift 2 ;;
    --skip-run) skip_run=1; shift ;;
    -h|--help) sed -n '2,14p' "$0"; exit 0 ;;
    *) die "unknown option '$1' (see --help)" ;;
  esac
done
[ -d "$flights" ] || die "no flights directory $flights (record first: scripts/record_flights.sh)"
if [ -z "$worlds" ]; then  # every recorded flight, the paper's worlds first in the paper's order
  for w in forest garage campus; do [ -f "$flights/$w/clusters.fcrec" ] && worlds="${worlds:+$worlds,}$w"; done
  for d in "$flights"/*/; do
    w=$(basename "$d")
    case ",forest,garage,campus," in *",$w,"*) continue ;; esac
    [ -f "$d/clusters.fcrec" ] && worlds="${worlds:+$worlds,}$w"
  done
fi
[ -n "$worlds" ] || die "no recorded flight in $flights"
IFS=, read -r -a list <<<"$worlds"
if [ $skip_run -eq 0 ]; then
  for b in frontier_bench vptopo_bench planner_bench; do [ -x "$bin/$b" ] || die "no $b in $bin (build it, or pass --bin)"; done
fi

rc=0
for w in "${list[@]}"; do
  fdir="$flights/$w" odir="$out/$w"
  for f in scans.slscan clusters.fcrec map_odom.slmo; do [ -f "$fdir/$f" ] || die "$fdir: no $f"; done
  mkdir -p "$odir" || die "cannot create $odir"
  [ $skip_run -eq 1 ] && continue
  for b in frontier_bench vptopo_bench planner_bench; do
    echo "bench_components: $b on $w" >&2
    if ! "$bin/$b" --replay "$fdir" --out "$odir" >"$odir/$b.log" 2>&1; then
      echo "bench_components: $b failed on $w (see $odir/$b.log):" >&2
      tail -n 3 "$odir/$b.log" >&2
      rc=1
    fi
  done
done

python3 - "$out" "$flights" "${list[@]}" <<'EOF' || rc=1
import json, os, sys
out, flights, worlds = sys.argv[1], sys.argv[2], sys.argv[3:]
PAPER_FRT = {"forest": (4.80, 7.29, 1.40), "garage": (5.86, 16.17, 2.92), "campus": (5.29, 9.86, 3.42)}
PAPER_T2 = {"forest": (0.030, 0.019, 0.014), "garage": (0.022, 0.009, 0.010), "campus": (0.034, 0.010, 0.009)}
MB = 1e6

def load(w, name):
    p = os.path.join(out, w, name)
    try:
        with open(p) as f:
            return json.load(f)
    except (OSError, ValueError) as e:
        print(f"bench_components: {p}: {e}", file=sys.stderr)
        return None

def t(s):  # "mean ± std (p50 / p95)" in ms
    if not s:
        return "–"
    return f"{s['mean_ms']:.2f} ± {s['std_ms']:.2f} ({s['p50_ms']:.2f} / {s['p95_ms']:.2f})"

def ok(c):
    return "yes" if c else "**no**"

def paper(d, w, i, scale=1.0, fmt="{:.2f}"):
    return fmt.format(d[w][i] * scale) if w in d else "–"

lines = ["# Component benchmarks on recorded simulator flights", ""]
lines.append("Flights: " + ", ".join(
    f"{w} ({(load(w, 'frontier_bench.json') or {}).get('flight_s', 0):.0f} s)" for w in worlds) +
    f" from `{os.path.relpath(flights)}` (scripts/record_flights.sh). Ours: thread CPU time per call on this "
    "2-core machine, mean ± std (p50 / p95), ms. Paper: i5-12500H, mean.")
lines += ["", "## Frontier detection (paper Table IV)", "",
          "| World | scans | F_local ms | F_global ms | F_global/F_local (p50) | paper F_local / F_global ms | M_obs MB | T_hist MB | M_hist MB | Env. MB | paper Env. MB | point store MB | grid MB | F_local p50 ≤ 2.5 ms | ≥ 2× | Env. ≤ ½ paper |",
          "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
for w in worlds:
    j = load(w, "frontier_bench.json")
    if not j:
        continue
    fl, fg = j["F_local"], j["F_global"]
    m = fl["memory_peak"]
    sm = j.get("sliding_map_memory_peak", {})
    env = m["env_total_bytes"] / MB
    sp = j["speedup_p50_cpu_global_over_local"]
    lines.append(f"| {w} | {j['scans']} | {t(fl['per_scan_cpu'])} | {t(fg['per_scan_cpu'])} | {sp:.2f} | "
                 f"{paper(PAPER_FRT, w, 0)} / {paper(PAPER_FRT, w, 1)} | {m['obs_map_bytes'] / MB:.3f} | {m['hist_tree_bytes'] / MB:.3f} | "
                 f"{m['hist_orientation_bytes'] / MB:.3f} | {env:.3f} | {paper(PAPER_FRT, w, 2)} | "
                 f"{sm.get('point_store_bytes', 0) / MB:.2f} | {sm.get('grid_bytes', 0) / MB:.2f} | "
                 f"{ok(fl['per_scan_cpu']['p50_ms'] <= 2.5)} | {ok(sp >= 2.0)} | "
                 f"{ok(w in PAPER_FRT and env <= PAPER_FRT[w][2] / 2)} |")
lines += ["", "Memory: peak bytes of F_local's structures over the flight (F_global's M_obs peak is in the JSON); "
          "point store and grid: a sliding_map core fed the same scans with the recorded window.", ""]

lines += ["## Candidate generation and topology (paper Table II: Can., Topo.)", "",
          "| World | deltas | Can. IVC ms | Can. recluster ms | IVC speed-up (mean / last quarter) | paper Can. ms | Topo. ms | paper Topo. ms | Can. IVC ≤ 10 ms | Topo. ≤ 5 ms |",
          "|---|---|---|---|---|---|---|---|---|---|"]
for w in worlds:
    j = load(w, "vptopo_bench.json")
    if not j or w not in j.get("scenes", {}):
        continue
    s = j["scenes"][w]
    lines.append(f"| {w} | {s['steps']} | {t(s['can_ivc'])} | {t(s['can_recluster'])} | {s['ivc_speedup_mean']:.2f} / "
                 f"{s['ivc_speedup_last_quarter']:.2f} | {paper(PAPER_T2, w, 0, 1e3, '{:.0f}')} | {t(s['topo'])} | "
                 f"{paper(PAPER_T2, w, 1, 1e3, '{:.0f}')} | {ok(s['can_ivc']['mean_ms'] <= 10)} | {ok(s['topo']['mean_ms'] <= 5)} |")
lines += ["", "Can. = ViewpointCore::update per frontier-cluster delta the stack published (generation + clustering + cost "
          "updates), IVC and re-clustering on the same input; Topo. = TopologyCore::update per delta.", ""]

lines += ["## Target selection and local planning (paper Table II: Sel.)", "",
          "| World | replans | Sel. ms | paper Sel. ms | local planning ms | local success | VCs used (mean / max) | Sel. ≤ 5 ms | local ≤ 10 ms |",
          "|---|---|---|---|---|---|---|---|---|"]
for w in worlds:
    j = load(w, "planner_bench.json")
    if not j or w not in j.get("worlds", {}):
        continue
    s = j["worlds"][w]
    sel, loc = s["selection"]["cpu"], s["local_planning"]["cpu"]
    succ = s["local_success"] / max(1, s["replans"])
    lines.append(f"| {w} | {s['replans']} | {t(sel)} | {paper(PAPER_T2, w, 2, 1e3, '{:.0f}')} | {t(loc)} | {succ:.0%} | "
                 f"{s['vcs_used_mean']:.1f} / {s['vcs_used_max']:.0f} | {ok(sel.get('mean_ms', 1e9) <= 5)} | {ok(loc.get('mean_ms', 1e9) <= 10)} |")
lines += ["", "Replans every 0.1 s of recorded time from the recorded odometry; viewpoint clusters and graph rebuilt "
          "from the recorded deltas through the viewpoint and topology cores. Goals compare means (the paper reports means).", ""]
text = "\n".join(lines)
path = os.path.join(out, "components.md")
with open(path, "w") as f:
    f.write(text + "\n")
print(text)
print(f"\nwritten to {path}")
EOF
exit $rc
