#!/usr/bin/env bash
# The bunny under load, automatic LOD against full detail (issue 11's goal: 150 frames/s at 8
# connections): one glserve with --models bunny.obj, wrk posting a different view each request,
# 512x512, no MSAA, alternated runs (auto, full, auto, full) so drift falls on both.
# Writes bench/results/lod_load.md. Usage: flock /tmp/glserve-bench.lock bench/lod_load.sh [SECONDS] [CONNECTIONS]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-10}"
conns="${2:-8}"
bin=build/release/glserve
out=bench/results
port=18473
mkdir -p "$out" build/load-logs
"$bin" serve --port "$port" --queue 256 --models /usr/share/glmark2/models/bunny.obj 2>build/load-logs/lod.log &
pid=$!
trap 'kill $pid 2>/dev/null; wait $pid 2>/dev/null || true' EXIT
for _ in $(seq 200); do curl -sf "http://127.0.0.1:$port/healthz" >/dev/null && break; sleep 0.1; done
run() {  # lod -> "rps p50 p99 non2xx"
  GLSERVE_LOD="$1" wrk -t2 -c"$conns" -d2s -s bench/lod_load.lua "http://127.0.0.1:$port" >/dev/null
  GLSERVE_LOD="$1" wrk -t2 -c"$conns" -d"${seconds}s" --timeout 10s -s bench/lod_load.lua "http://127.0.0.1:$port" |
    sed -n 's/.*requests=\([0-9]*\) non2xx=\([0-9]*\) socket_errors=\([0-9]*\) rps=\([0-9.]*\) p50_ms=\([0-9.]*\) p99_ms=\([0-9.]*\).*/\4 \5 \6 \2/p'
}
declare -a rows
for round in 1 2; do
  for lod in auto 0; do rows+=("$lod $(run "$lod")"); done
done
{
  echo "# The bunny under load: automatic LOD against full detail"
  echo
  echo "Made by \`flock /tmp/glserve-bench.lock bench/lod_load.sh $seconds $conns\` on $(nproc) cores (shared), $(date -u +%F)."
  echo "wrk, $conns connections, ${seconds} s a run after 2 s of warm-up, POST /render of the bunny (69,666 triangles) at 512x512,"
  echo "Phong, no MSAA, PNG, a different view each request; runs alternated."
  echo
  echo "| lod | round | frames/s | p50 ms | p99 ms | non-2xx |"
  echo "|---|---|---|---|---|---|"
  i=0
  for r in "${rows[@]}"; do
    set -- $r
    name=$([ "$1" = auto ] && echo "automatic (1 px)" || echo "level 0 (full)")
    echo "| $name | $((i / 2 + 1)) | $2 | $3 | $4 | $5 |"
    i=$((i + 1))
  done
  echo
  echo "X-LOD of the default view: \`$(curl -s -D - -o /dev/null -X POST -H 'Content-Type: application/json' "http://127.0.0.1:$port/render" -d '{"model":"bunny","msaa":0}' | tr -d '\r' | sed -n 's/^X-LOD: //p')\`"
} >"$out/lod_load.md"
cat "$out/lod_load.md"
