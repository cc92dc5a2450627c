#!/usr/bin/env bash
# Latency, jitter and rows results of `sslplan run` against `sslplan sim serve` on this
# machine, over loopback. Usage: crates/ssl/measure.sh [SECONDS]; RT=1 runs both programs
# under SCHED_FIFO (chrt; root or CAP_SYS_NICE), the simulator above the AI.
set -euo pipefail
cd "$(dirname "$0")/../.."
secs=${1:-15}
cargo build --release -p sslplan -q
bin=target/release/sslplan
out=$(mktemp -d)
sim_prio=() ai_prio=()
if [ "${RT:-0}" = 1 ]; then sim_prio=(chrt -f 30); ai_prio=(chrt -f 20); fi
summary() {
  python3 - "$@" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
for path in sys.argv[2:]:
    r = json.load(open(path))
    print(f"  {r['team']:6} reached {r['targets_reached']}/{r['robots_controlled']}, "
          f"crashes seen {r['bot_crashes']} (contacts {r['contacts']}), "
          f"latency median {r['latency']['median_ms']:.3f} ms p99 {r['latency']['p99_ms']:.3f} ms "
          f"max {r['latency']['max_ms']:.3f} ms, period median {r['loop_period']['median_ms']:.3f} ms "
          f"p99 jitter {r['loop_jitter']['p99_ms']:.3f} ms, deadline misses {r['deadline_misses']}, "
          f"cycles {r['cycles']}, rejected {r['packets_rejected']}")
print(f"  sim    contacts {s['contacts']['contacts']}, crashes {s['contacts']['crashes']}, "
      f"frame interval p99 {s['frame_interval']['p99_ms']:.3f} ms")
PY
}
echo "load: $(cut -d' ' -f1-3 /proc/loadavg)"
echo "1) sim serve (11 vs 11, 4 cameras, 100 Hz) + run --team blue --targets rows"
"${sim_prio[@]}" $bin sim serve --duration $((secs + 3)) --json >"$out/s1.json" 2>/dev/null &
sleep 0.5
"${ai_prio[@]}" $bin run --team blue --targets rows --duration "$secs" --quiet --json "$out/b1.json"
wait
summary "$out/s1.json" "$out/b1.json"
echo "2) the same with run --team yellow --targets rows at the same time"
"${sim_prio[@]}" $bin sim serve --duration $((secs + 3)) --json >"$out/s2.json" 2>/dev/null &
sleep 0.5
"${ai_prio[@]}" $bin run --team yellow --targets rows --duration "$secs" --quiet --json "$out/y2.json" &
"${ai_prio[@]}" $bin run --team blue --targets rows --duration "$secs" --quiet --json "$out/b2.json"
wait
summary "$out/s2.json" "$out/b2.json" "$out/y2.json"
rm -rf "$out"
