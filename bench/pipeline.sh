#!/usr/bin/env bash
# Pipelined clients (wrk sending N requests before reading an answer, as its
# pipeline scripts and some load testers do) against plain keep-alive, one run,
# depths alternated so that a noisy neighbour hits them alike. 512x512, a
# different view each request (bench/load.lua). Writes bench/results/pipeline.md.
# Usage: bench/pipeline.sh [SECONDS per run, default 5] [CONNECTIONS, default 8]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-5}" connections="${2:-8}"
command -v wrk >/dev/null || apt-get install -y -q --no-install-recommends wrk >/dev/null
bin=build/release/glserve
[ -x "$bin" ] || scripts/setup.sh --preset release >/dev/null
mkdir -p build/load-logs bench/results
"$bin" serve --port 0 2>build/load-logs/pipeline.log &
pid=$!
trap 'kill -TERM $pid 2>/dev/null; wait $pid 2>/dev/null || true' EXIT
port=""
for _ in $(seq 100); do
  port=$(sed -n "s/.*listening on [^ ]* port \([0-9]*\).*/\1/p" build/load-logs/pipeline.log | head -1)
  [ -n "$port" ] && curl -sf "http://127.0.0.1:$port/healthz" >/dev/null && break
  sleep 0.1
done
[ -n "$port" ] || { echo "glserve did not start: build/load-logs/pipeline.log" >&2; exit 1; }
GLSERVE_PIPELINE=1 wrk -t2 -c"$connections" -d2s -s bench/load.lua "http://127.0.0.1:$port" >/dev/null  # warm-up
declare -A rps errors non2xx
for round in 1 2; do
  for depth in 1 2 4 8; do
    line=$(GLSERVE_PIPELINE=$depth wrk -t2 -c"$connections" -d"${seconds}s" --timeout 10s -s bench/load.lua \
      "http://127.0.0.1:$port" | grep GLSERVE_WRK)
    echo "round=$round depth=$depth $line" >&2
    r=$(sed -n 's/.*rps=\([0-9.]*\).*/\1/p' <<<"$line")
    rps[$depth]="${rps[$depth]:-} $r"
    errors[$depth]=$(( ${errors[$depth]:-0} + $(sed -n 's/.*socket_errors=\([0-9]*\).*/\1/p' <<<"$line") ))
    non2xx[$depth]=$(( ${non2xx[$depth]:-0} + $(sed -n 's/.*non2xx=\([0-9]*\).*/\1/p' <<<"$line") ))
  done
done
{
  echo "# Pipelined requests against plain keep-alive"
  echo
  echo "Made by \`bench/pipeline.sh $seconds $connections\` on $(nproc) cores ($(date -u +%Y-%m-%d)): glserve with its defaults,"
  echo "$connections connections, wrk sending *depth* requests (512x512, no MSAA, a new view each) before reading"
  echo "the answers; two rounds, depths alternated. wrk counts answers: a dropped request would show as a"
  echo "timeout (socket error) and a stalled connection."
  echo
  echo "| depth | frames/s (round 1, round 2) | mean | socket errors | non-2xx |"
  echo "|---|---|---|---|---|"
  for depth in 1 2 4 8; do
    read -r a b <<<"${rps[$depth]}"
    printf '| %d | %s, %s | %.1f | %d | %d |\n' "$depth" "$a" "$b" "$(echo "($a + $b) / 2" | bc -l)" "${errors[$depth]}" "${non2xx[$depth]}"
  done
} > bench/results/pipeline.md
cat bench/results/pipeline.md
