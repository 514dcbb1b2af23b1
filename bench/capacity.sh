#!/usr/bin/env bash
# What one replica serves, per model, for docs/operations.md's sizing: wrk
# with 8 connections against one glserve with its defaults (2 workers) on this
# machine's cores, each sample model at rest (512x512 PNG, aa auto, automatic
# LOD: what the page asks once you let go) and while dragging (400x282 JPEG 70,
# no AA, lod 2 px: what it asks as you drag), SECONDS each, a new view every request.
# Writes bench/results/capacity.md. Usage: bench/capacity.sh [SECONDS, default 8]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-8}"
scripts/setup.sh --preset release >/dev/null
work=build/capacity
rm -rf "$work" && mkdir -p "$work"
port=18680
build/release/glserve serve --port "$port" --store "$work/store" \
  --models /usr/share/glmark2/models/bunny.obj \
  --models /usr/share/assimp/models/glTF2/2CylinderEngine-glTF-Binary/2CylinderEngine.glb \
  --models /usr/share/assimp/models/glTF2/BoxTextured-glTF-Binary/BoxTextured.glb \
  --models /usr/share/assimp/models/OBJ/spider.obj 2>"$work/server.log" &
server=$!
trap 'kill -TERM $server 2>/dev/null || true; wait 2>/dev/null || true' EXIT
until curl -sf "http://127.0.0.1:$port/healthz" >/dev/null; do sleep 0.05; done
cores=$(nproc)
table="| model | at rest: frames/s | per core | p50 ms | dragging: frames/s | per core | p50 ms |
|---|---|---|---|---|---|---|"
for model in house bunny 2CylinderEngine BoxTextured spider; do
  line=()
  for mode in rest drag; do
    GLSERVE_MODEL=$model GLSERVE_MODE=$mode wrk -t2 -c8 -d2s -s bench/capacity.lua "http://127.0.0.1:$port" >/dev/null  # warm
    out=$(GLSERVE_MODEL=$model GLSERVE_MODE=$mode wrk -t2 -c8 -d"${seconds}s" --timeout 10s -s bench/capacity.lua \
      "http://127.0.0.1:$port" | grep GLSERVE_WRK)
    rps=$(echo "$out" | tr ' ' '\n' | sed -n 's/^rps=//p')
    p50=$(echo "$out" | tr ' ' '\n' | sed -n 's/^p50_ms=//p')
    non2xx=$(echo "$out" | tr ' ' '\n' | sed -n 's/^non2xx=//p')
    [ "$non2xx" = 0 ] || { echo "capacity.sh: $model $mode: $non2xx answers not 2xx" >&2; exit 1; }
    line+=("$rps" "$(awk -v r="$rps" -v c="$cores" 'BEGIN { printf "%.1f", r / c }')" "$p50")
  done
  table+=$'\n'"| $model | ${line[0]} | ${line[1]} | ${line[2]} | ${line[3]} | ${line[4]} | ${line[5]} |"
done
echo "$table"
{
  echo "# One replica's frames/s per model, at rest and while dragging"
  echo
  echo "Made by \`bench/capacity.sh $seconds\` on $(date -u +%Y-%m-%d), $cores cores ($(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')), llvmpipe:"
  echo "one glserve with its defaults (2 workers), wrk -t2 -c8 with a new view every request (\`bench/capacity.lua\`)."
  echo "*At rest*: 512x512 PNG, \`aa\` auto, automatic LOD (what the page asks once input rests). *Dragging*:"
  echo "400x282 JPEG quality 70, no anti-aliasing, \`lod.max_pixel_error\` 2 (what the page asks while you drag"
  echo "a 799x563 frame at half resolution). *Per core*: frames/s over the $cores cores (wrk shares them)."
  echo
  echo "$table"
} >bench/results/capacity.md
