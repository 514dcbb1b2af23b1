#!/usr/bin/env bash
# The server's two heap settings against each other (renderer/heap_tuning.h):
#   keep  glibc's mmap and trim thresholds fixed high at start (keepFreedHeapMemory),
#         so that llvmpipe's per-draw vertex buffers stay warm
#   trim  malloc_trim(0) every 5 s in the server, so that the RSS follows what is in use
# Four servers in turn (both, keep only, trim only, neither; GLSERVE_HEAP_TUNING), each
# with the bunny: wrk (8 connections) on the bunny at full detail and on the house at the
# server's defaults, a different view each request, then the server's RSS and peak RSS.
# Every figure from this one run. Writes bench/results/heap.md.
# Usage: bench/heap.sh [SECONDS per run, default 10]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-10}"
scripts/setup.sh --preset release >/dev/null
command -v wrk >/dev/null || apt-get install -y -q --no-install-recommends wrk >/dev/null
bunny=/usr/share/glmark2/models/bunny.obj
[ -f "$bunny" ] || { echo "heap.sh: $bunny missing (glmark2-data)" >&2; exit 1; }
bin=build/release/glserve
port=18475
url="http://127.0.0.1:$port"
out=bench/results/heap.md
mkdir -p build/heap-logs

status_kib() { awk -v f="$2:" '$1 == f {print $2}' "/proc/$1/status"; }
rate() {  # lua script, environment...: frames/s and p99 over $seconds after 2 s of warm-up
  local script="$1"; shift
  env "$@" wrk -t2 -c8 -d2s -s "$script" "$url" >/dev/null
  env "$@" wrk -t2 -c8 -d"${seconds}s" --timeout 10s -s "$script" "$url" | awk '/GLSERVE_WRK/ {
    for (i = 2; i <= NF; ++i) { split($i, kv, "="); v[kv[1]] = kv[2] } printf "%s %s %s\n", v["rps"], v["p99_ms"], v["non2xx"] }'
}

{
  echo "# Heap settings (bench/heap.sh)"
  echo
  echo "Run on $(date -u +%Y-%m-%d) by \`bench/heap.sh $seconds\` on $(nproc) cores. One server at a time, \`--models $bunny\`,"
  echo "wrk -t2 -c8 for $seconds s after 2 s of warm-up, a different view each request: the bunny at full"
  echo "detail (\`lod.level\` 0, no MSAA: the large draw the keep setting is for) and the house at the"
  echo "server's defaults. RSS and peak RSS (VmHWM) of the server after both runs."
  echo
  echo "| setting (GLSERVE_HEAP_TUNING) | bunny full detail frames/s | p99 ms | house frames/s | p99 ms | RSS MiB | peak MiB |"
  echo "|---|---|---|---|---|---|---|"
} >"$out"

for setting in keep,trim keep trim none; do
  GLSERVE_HEAP_TUNING="$setting" "$bin" serve --port "$port" --models "$bunny" 2>"build/heap-logs/$setting.log" &
  pid=$!
  trap 'kill -TERM "$pid" 2>/dev/null || true' EXIT
  for _ in $(seq 300); do curl -sf "$url/healthz" >/dev/null && break; sleep 0.1; done
  read -r bunny_rps bunny_p99 bunny_bad < <(rate bench/lod_load.lua GLSERVE_LOD=0)
  read -r house_rps house_p99 house_bad < <(rate bench/load.lua GLSERVE_AA=default)
  sleep 6  # one trim period, so that trim's effect on the RSS shows
  rss=$(( $(status_kib "$pid" VmRSS) / 1024 )); peak=$(( $(status_kib "$pid" VmHWM) / 1024 ))
  kill -TERM "$pid"; wait "$pid" || true
  echo "$setting: bunny $bunny_rps frames/s (p99 $bunny_p99 ms, non-2xx $bunny_bad), house $house_rps (p99 $house_p99, non-2xx $house_bad), RSS $rss MiB, peak $peak MiB"
  echo "| $setting | $bunny_rps | $bunny_p99 | $house_rps | $house_p99 | $rss | $peak |" >>"$out"
done
echo "wrote $out"
