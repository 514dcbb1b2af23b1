#!/usr/bin/env bash
# The viewer page in Chromium (WebGL off) while a script drags the house, at
# loopback, 50 Mbit/s with 20 ms and 10 Mbit/s with 40 ms (Chrome DevTools
# network emulation), for the page and its PNG-only one-in-flight mode, in one
# run: frames shown per second while dragging, input-to-frame p50/p95.
# Each condition runs ROUNDS times in turn; the report takes medians.
# Writes bench/results/page.md, page.svg and page.json (every run).
# Usage: bench/page.sh [DRAG SECONDS, default 4] [ROUNDS, default 3]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-4}"
rounds="${2:-3}"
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
node bench/peer/page_bench.mjs "http://127.0.0.1:$port/" bench/results/page.json "$seconds" "$rounds"
python3 - "$seconds" "$rounds" <<'PY'
import json, statistics, sys
runs = json.load(open("bench/results/page.json"))
seconds, rounds = sys.argv[1], sys.argv[2]
rows = []  # one per (network, mode), in the order measured
for r in runs:
    key = (r["network"], r["mode"])
    if not rows or all((x["network"], x["mode"]) != key for x in rows):
        rows.append({"network": r["network"], "mode": r["mode"], "frameCss": r["frameCss"], "runs": []})
    next(x for x in rows if (x["network"], x["mode"]) == key)["runs"].append(r)
# A run with no input answered has no latencies (NaN in the JSON): its medians leave it out.
def med(row, field):
    values = [r[field] for r in row["runs"] if r[field] is not None and r[field] == r[field]]
    return statistics.median(values) if values else float("nan")
out = ["# The page while dragging", "",
       f"Made by `bench/page.sh {seconds} {rounds}`: Debian's Chromium, WebGL disabled, viewport 1100x700 (the frame"
       f" {rows[0]['frameCss']} CSS pixels, devicePixelRatio 1), glserve with its defaults on the same 2-core machine. A script"
       f" drags for {seconds} s, a pointer move of 3 px every 16 ms. *frames/s*: frames decoded on screen"
       " during the drag; *input to frame*: from a pointer move to the first frame on screen whose request"
       " included it. Network by Chrome DevTools emulation (`Network.emulateNetworkConditions`; loopback has none, and"
       f" no DevTools Network domain). Each condition ran {rounds} times, in turn; the table holds each column's"
       " median over the runs (p95 also its worst run), *frames/s, each run* the spread.", "",
       "| network | page | frames/s | input to frame p50 ms | p95 ms (worst run) | inputs | never shown, all runs | frames/s, each run |",
       "|---|---|---|---|---|---|---|---|"]
for row in rows:
    each = ", ".join(f"{r['framesPerSecond']:.1f}" for r in row["runs"])
    out.append(f"| {row['network']} | {row['mode']} | {med(row, 'framesPerSecond'):.1f} | {med(row, 'p50'):.0f} |"
               f" {med(row, 'p95'):.0f} ({max((r['p95'] for r in row['runs'] if r['p95'] is not None), default=float('nan')):.0f}) | {med(row, 'inputs'):.0f} | {sum(r['missed'] for r in row['runs'])} | {each} |")
out += ["", "Goals (issue 12): 10 Mbit/s with 40 ms at least 20 frames/s and p95 at most 200 ms; 50 Mbit/s with"
        " 20 ms at least 30 frames/s; loopback at least 40.", "", "![frames/s and p95 input to frame](page.svg)", ""]
open("bench/results/page.md", "w").write("\n".join(out))
print("\n".join(out))

# The plot: frames/s (bars, left) and p95 input to frame (dots, right) for each network, both pages.
networks = list(dict.fromkeys(r["network"] for r in rows))
modes = list(dict.fromkeys(r["mode"] for r in rows))
W, H, left, right, top, bottom = 740, 360, 60, 95, 40, 60
fmax = max(60.0, max(med(r, "framesPerSecond") for r in rows) * 1.1)
lmax = max(400.0, max(med(r, "p95") for r in rows) * 1.1)
colors = ["#3b6ea8", "#c8873a"]
group = (W - left - right) / len(networks)
bar = group / (len(modes) + 1)
y = lambda v, vmax: top + (H - top - bottom) * (1 - v / vmax)
svg = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{H}" font-family="sans-serif" font-size="12">',
       f'<rect width="{W}" height="{H}" fill="white"/>',
       f'<text x="{W/2}" y="20" text-anchor="middle" font-size="14">The page while dragging (medians of {rounds} runs)</text>']
for k in range(0, int(fmax) + 1, 10):
    svg.append(f'<line x1="{left}" x2="{W-right}" y1="{y(k, fmax):.1f}" y2="{y(k, fmax):.1f}" stroke="#eee"/>'
               f'<text x="{left-6}" y="{y(k, fmax)+4:.1f}" text-anchor="end">{k}</text>')
for k in range(0, int(lmax) + 1, 100):
    svg.append(f'<text x="{W-right+6}" y="{y(k, lmax)+4:.1f}">{k} ms</text>')
svg.append(f'<text x="16" y="{H/2}" transform="rotate(-90 16 {H/2})" text-anchor="middle">frames/s (bars)</text>')
svg.append(f'<text x="{W-14}" y="{H/2}" transform="rotate(90 {W-14} {H/2})" text-anchor="middle">p95 input to frame (dots)</text>')
for g, net in enumerate(networks):
    x0 = left + g * group + bar / 2
    svg.append(f'<text x="{left + g*group + group/2:.1f}" y="{H-bottom+18}" text-anchor="middle">{net}</text>')
    for m, mode in enumerate(modes):
        row = next(r for r in rows if r["network"] == net and r["mode"] == mode)
        fps, p95 = med(row, "framesPerSecond"), med(row, "p95")
        x = x0 + m * bar
        svg.append(f'<rect x="{x:.1f}" y="{y(fps, fmax):.1f}" width="{bar*0.9:.1f}" height="{y(0, fmax)-y(fps, fmax):.1f}" fill="{colors[m]}"/>'
                   f'<text x="{x+bar*0.45:.1f}" y="{y(fps, fmax)-4:.1f}" text-anchor="middle">{fps:.0f}</text>'
                   f'<circle cx="{x+bar*0.45:.1f}" cy="{y(p95, lmax):.1f}" r="4" fill="black" stroke="{colors[m]}" stroke-width="2"/>')
for m, mode in enumerate(modes):
    svg.append(f'<rect x="{left + m*260}" y="{H-22}" width="12" height="12" fill="{colors[m]}"/>'
               f'<text x="{left + m*260 + 18}" y="{H-12}">{mode}</text>')
svg.append('</svg>')
open("bench/results/page.svg", "w").write("\n".join(svg) + "\n")
PY
