#!/usr/bin/env bash
# Soak: SECONDS (default 300) at 64 connections against one glserve with its
# defaults: only 200s and 503s may come back, and the RSS at minute 5 must stay
# within 10% of minute 1. Writes bench/results/soak.md, with the RSS every 30 s.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-300}"
scripts/setup.sh --preset release >/dev/null
command -v wrk >/dev/null || apt-get install -y -q --no-install-recommends wrk >/dev/null
bin=build/release/glserve
port=18491
"$bin" serve --port "$port" 2>build/soak-server.log &
pid=$!
trap 'kill -TERM $pid 2>/dev/null || true' EXIT
for _ in $(seq 100); do curl -sf "http://127.0.0.1:$port/healthz" >/dev/null && break; sleep 0.1; done

rss() { awk '/VmRSS/ {print $2}' "/proc/$pid/status"; }
samples=build/soak-rss.txt
: >"$samples"
( for t in $(seq 1 "$seconds"); do sleep 1; echo "$t $(rss)" >>"$samples"; done ) &
sampler=$!
line=$(GLSERVE_SIZE=512 wrk -t2 -c64 -d"${seconds}s" --timeout 10s -s bench/load.lua "http://127.0.0.1:$port" | grep GLSERVE_WRK)
wait "$sampler" || true

statuses=$(curl -sf "http://127.0.0.1:$port/metrics" | grep '^glserve_requests_total{route="/render"' | sed 's/.*status="\([0-9]*\)"} \(.*\)/\1:\2/' | tr '\n' ' ')
others=$(curl -sf "http://127.0.0.1:$port/metrics" | grep '^glserve_requests_total{route="/render"' | { grep -v 'status="200"' || true; } | { grep -v 'status="503"' || true; } | wc -l)
at() { awk -v t="$1" '$1 == t {print $2}' "$samples"; }
m1=$(at 60) m5=$(at "$seconds")
[ -n "$m1" ] || m1=$(head -1 "$samples" | cut -d' ' -f2)
growth=$(python3 -c "print(f'{100 * ($m5 - $m1) / $m1:+.1f}')")
mkdir -p bench/results
{
  echo "# Soak"
  echo
  echo "Made by \`bench/soak.sh $*\` on $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), $(nproc) cores: ${seconds} s at 64 connections, 512x512, default flags (queue 64)."
  echo
  echo "- wrk: \`$line\`"
  echo "- /render statuses from the server's /metrics: $statuses(statuses other than 200 and 503: $others)"
  echo "- RSS at minute 1: $((m1 / 1024)) MiB; at the end: $((m5 / 1024)) MiB ($growth%)."
  echo "- RSS every 30 s (s: MiB): $(awk '$1 % 30 == 0 {printf "%d: %d, ", $1, $2 / 1024}' "$samples")"
} >bench/results/soak.md
cat bench/results/soak.md
