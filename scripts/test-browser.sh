#!/usr/bin/env bash
# End-to-end test of the field view in a real browser: records a short `rows` evaluation
# (32 robots with plans) as a trace, serves it with `sslplan view`, opens it in headless
# Chromium (Debian's package, installed when missing), checks what is drawn against the
# trace (scripts/browser-test.mjs), measures draw rate and stream size, and saves the
# screenshot the README shows (docs/img/view.png).
set -euo pipefail
cd "$(dirname "$0")/.."

if ! command -v chromium >/dev/null; then
    apt-get update
    DEBIAN_FRONTEND=noninteractive apt-get install -y chromium
fi
if ! command -v node >/dev/null; then
    apt-get update
    DEBIAN_FRONTEND=noninteractive apt-get install -y nodejs
fi

cargo build -p sslplan --locked
bin=target/debug/sslplan
work=$(mktemp -d)
pids=()
cleanup() {
    for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
    wait 2>/dev/null || true
    rm -rf "$work"
}
trap cleanup EXIT

"$bin" evaluate --scenario rows --runs 1 --time-limit 6 --threads 2 --quiet \
    --trace "$work/rows.jsonl" >/dev/null

# Free ports on loopback, chosen by the kernel.
port() { python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1",0)); print(s.getsockname()[1])'; }
view_port=$(port)
devtools_port=$(port)

"$bin" view "$work/rows.jsonl" --listen "127.0.0.1:$view_port" 2>"$work/view.log" &
pids+=($!)
chromium --headless --no-sandbox --disable-gpu --disable-quic --no-first-run \
    --disable-background-networking --disable-component-update --disable-sync \
    --user-data-dir="$work/profile" --window-size=1280,860 \
    --remote-debugging-address=127.0.0.1 --remote-debugging-port="$devtools_port" \
    about:blank 2>"$work/chromium.log" &
pids+=($!)

mkdir -p docs/img
if ! node --experimental-websocket scripts/browser-test.mjs "$devtools_port" \
    "http://127.0.0.1:$view_port/" "$work/rows.jsonl" docs/img/view.png; then
    echo "--- sslplan view log"; cat "$work/view.log"
    exit 1
fi
echo "browser: 1 passed, 0 failed"
