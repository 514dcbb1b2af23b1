#!/usr/bin/env bash
# The viewer page in Chromium (WebGL off) while a script drags the house, at
# loopback, 50 Mbit/s with 20 ms and 10 Mbit/s with 40 ms (Chrome DevTools
# network emulation), for the page and its PNG-only one-in-flight mode, in one
# run: frames shown per second while dragging, input-to-frame p50/p95.
# Writes bench/results/page.md and page.json.
# Usage: bench/page.sh [DRAG SECONDS, default 4]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-4}"
scripts/setup.sh --preset release --with-browser >/dev/null
want="$(node -p "require('./bench/peer/package-lock.json').packages['node_modules/playwright-core'].version")"
have="$(node -p "require('./bench/peer/node_modules/playwright-core/package.json').version" 2>/dev/null || true)"
if [ ! -d bench/peer/node_modules/three ] || [ "$have" != "$want" ]; then
  (cd bench/peer && npm ci --no-audit --no-fund --loglevel=error)
fi
mkdir -p build/load-logs bench/results
build/release/glserve serve --port 0 2>build/load-logs/page.log &
pid=$!
trap 'kill -TERM $pid 2>/dev/null; wait $pid 2>/dev/null || true' EXIT
port=""
for _ in $(seq 100); do
  port=$(sed -n "s/.*listening on [^ ]* port \([0-9]*\).*/\1/p" build/load-logs/page.log | head -1)
  [ -n "$port" ] && curl -sf "http://127.0.0.1:$port/healthz" >/dev/null && break
  sleep 0.1
done
[ -n "$port" ] || { echo "glserve did not start: build/load-logs/page.log" >&2; exit 1; }
node bench/peer/page_bench.mjs "http://127.0.0.1:$port/" bench/results/page.json "$seconds"
python3 - "$seconds" <<'PY'
import json, sys
rows = json.load(open("bench/results/page.json"))
out = ["# The page while dragging", "",
       f"Made by `bench/page.sh {sys.argv[1]}`: Debian's Chromium, WebGL disabled, viewport 1100x700 (the frame"
       f" {rows[0]['frameCss']} CSS pixels, devicePixelRatio 1), glserve with its defaults on the same 2-core machine. A script"
       f" drags for {sys.argv[1]} s, a pointer move of 3 px every 16 ms. *frames/s*: frames decoded on screen"
       " during the drag; *input to frame*: from a pointer move to the first frame on screen whose request"
       " included it. Network by Chrome DevTools emulation (`Network.emulateNetworkConditions`).", "",
       "| network | page | frames/s | input to frame p50 ms | p95 ms | inputs | never shown |",
       "|---|---|---|---|---|---|---|"]
for r in rows:
    out.append(f"| {r['network']} | {r['mode']} | {r['framesPerSecond']:.1f} | {r['p50']:.0f} | {r['p95']:.0f} | {r['inputs']} | {r['missed']} |")
out += ["", "Goals (issue 12): 10 Mbit/s with 40 ms at least 20 frames/s and p95 at most 200 ms; 50 Mbit/s with"
        " 20 ms at least 30 frames/s; loopback at least 40.", ""]
open("bench/results/page.md", "w").write("\n".join(out))
print("\n".join(out))
PY
