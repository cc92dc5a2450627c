#!/usr/bin/env bash
# Latency, jitter and rows results of `sslplan run` against `sslplan sim serve` on this
# machine, over loopback. Usage: crates/ssl/measure.sh [SECONDS]; RT=1 runs both programs
# under SCHED_FIFO (chrt; root or CAP_SYS_NICE), the simulator above the AI; PROFILE=dev uses
# the debug build (behaviour only: its timing is not representative).
set -euo pipefail
cd "$(dirname "$0")/../.."
secs=${1:-15}
profile=${PROFILE:-release}
cargo build --profile "$profile" -p sslplan -q
dir=$profile; [ "$profile" = dev ] && dir=debug
bin=target/$dir/sslplan
out=$(mktemp -d)
sim_prio=() ai_prio=()
if [ "${RT:-0}" = 1 ]; then sim_prio=(chrt -f 30); ai_prio=(chrt -f 20); fi
summary() {
  python3 - "$@" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
for path in sys.argv[2:]:
    r = json.load(open(path))
    print(f"  {r['team']:6} reached {r['targets_reached']}/{r['robots_controlled']} (last second), "
          f"crashes seen {r['bot_crashes']} (contacts {r['contacts']}), paced by {r['paced_by']}: "
          f"frame period median {r['frame_period']['median_ms']:.3f} ms, "
          f"loop period median {r['loop_period']['median_ms']:.3f} ms, "
          f"jitter p99 {r['loop_jitter']['p99_ms']:.3f} ms; "
          f"latency median {r['latency']['median_ms']:.3f} ms p99 {r['latency']['p99_ms']:.3f} ms "
          f"max {r['latency']['max_ms']:.3f} ms, cycle time p99 {r['cycle_time']['p99_ms']:.3f} ms, "
          f"timer lateness p99 {r['timer_lateness']['p99_ms']:.3f} ms, "
          f"deadline misses {r['deadline_misses']}, cycles {r['cycles']} "
          f"({r['vision_cycles']} vision, {r['timer_cycles']} timer), "
          f"vision rejected {r['vision_rejected']}, sim replies {r['sim_replies']}, "
          f"sim errors {r['sim_errors']}, warnings {len(r['warnings'])}")
print(f"  sim    contacts {s['contacts']['contacts']}, crashes {s['contacts']['crashes']}, "
      f"frame interval p99 {s['frame_interval']['p99_ms']:.3f} ms")
PY
}
echo "load: $(cut -d' ' -f1-3 /proc/loadavg)"
echo "1) sim serve (11 vs 11, 4 cameras, 100 Hz) + run --team blue --targets rows"
"${sim_prio[@]}" $bin sim serve --duration $((secs + 3)) --json >"$out/s1.json" 2>/dev/null &
sleep 0.5
"${ai_prio[@]}" $bin run --team blue --targets rows --referee none --duration "$secs" --quiet --json "$out/b1.json"
wait
summary "$out/s1.json" "$out/b1.json"
echo "2) the same with run --team yellow --targets rows at the same time"
"${sim_prio[@]}" $bin sim serve --duration $((secs + 3)) --json >"$out/s2.json" 2>/dev/null &
sleep 0.5
"${ai_prio[@]}" $bin run --team yellow --targets rows --referee none --duration "$secs" --quiet --json "$out/y2.json" &
"${ai_prio[@]}" $bin run --team blue --targets rows --referee none --duration "$secs" --quiet --json "$out/b2.json"
wait
summary "$out/s2.json" "$out/b2.json" "$out/y2.json"
rm -rf "$out"
