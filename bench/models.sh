#!/usr/bin/env bash
# Speed on models (issue 10, item 10), every figure from this one run, at 512 and 1024:
#   in process  render ms (median of warm renders: draw + readback, Phong, no MSAA), triangles, GPU bytes:
#               the house, the bunny, 2CylinderEngine, BoxTextured, spider, and UV spheres of about
#               1k, 10k, 100k and 1M triangles (OBJ files written to a temp dir now, never committed)
#   served      frames/s under 8 connections (wrk, bench/models.lua: a different view each request)
#   peer        headless Chromium + three.js (GLTFLoader, OBJLoader + MTLLoader, Phong, the same framing):
#               PNG by canvas.toDataURL and by element screenshot
# Writes bench/results/models.md, models.txt (raw lines) and models.svg (render ms against triangles).
# Usage: bench/models.sh [SECONDS per wrk run, default 10] [SECONDS per peer mode, default 6]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-10}"
peer_seconds="${2:-6}"
scripts/setup.sh --preset release --with-browser >/dev/null
command -v wrk >/dev/null || apt-get install -y -q --no-install-recommends wrk >/dev/null
want="$(node -p "require('./bench/peer/package-lock.json').packages['node_modules/playwright-core'].version")"
have="$(node -p "require('./bench/peer/node_modules/playwright-core/package.json').version" 2>/dev/null || true)"
if [ ! -d bench/peer/node_modules/three ] || [ "$have" != "$want" ]; then
  (cd bench/peer && npm ci --no-audit --no-fund --loglevel=error)
fi

bin=build/release/glserve
out=bench/results
raw="$out/models.txt"
mkdir -p "$out" build/load-logs
: >"$raw"
port=18473
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

bunny=/usr/share/glmark2/models/bunny.obj
engine=/usr/share/assimp/models/glTF2/2CylinderEngine-glTF-Binary/2CylinderEngine.glb
box=/usr/share/assimp/models/glTF2/BoxTextured-glTF-Binary/BoxTextured.glb
spider=/usr/share/assimp/models/OBJ/spider.obj
models=("$bunny" "$engine" "$box" "$spider")

echo "== spheres" >&2
spheres=()
for n in 1000 10000 100000 1000000; do
  python3 bench/sphere_obj.py "$n" "$tmp/sphere$n.obj" >/dev/null
  spheres+=("$tmp/sphere$n.obj")
done

echo "== in process" >&2
# LP_NUM_THREADS=0 as the server runs (--llvmpipe-threads 0): the GL worker rasterizes.
LP_NUM_THREADS=0 build/release/bench/glserve-models --sizes 512,1024 --house "${models[@]}" "${spheres[@]}" | tee -a "$raw"

echo "== served (8 connections)" >&2
model_flags=()
for m in "${models[@]}"; do model_flags+=(--models "$m"); done
"$bin" serve --port "$port" --queue 256 "${model_flags[@]}" 2>build/load-logs/models.log &
server_pid=$!
trap 'kill -TERM $server_pid 2>/dev/null || true; rm -rf "$tmp"' EXIT
for _ in $(seq 300); do curl -sf "http://127.0.0.1:$port/healthz" >/dev/null && break; sleep 0.1; done
curl -sf "http://127.0.0.1:$port/models" >"$tmp/models.json"
for name in house bunny 2CylinderEngine BoxTextured spider; do
  for size in 512 1024; do
    GLSERVE_MODEL="$name" GLSERVE_SIZE="$size" wrk -t2 -c8 -d2s -s bench/models.lua "http://127.0.0.1:$port" >/dev/null
    line=$(GLSERVE_MODEL="$name" GLSERVE_SIZE="$size" wrk -t2 -c8 -d"${seconds}s" --timeout 10s -s bench/models.lua \
             "http://127.0.0.1:$port" | grep GLSERVE_WRK)
    echo "model=$name connections=8 size=$size $line" | tee -a "$raw"
  done
done
kill -TERM "$server_pid"; wait "$server_pid" || true

echo "== peer (headless Chromium + three.js)" >&2
for m in house "${models[@]}"; do
  for size in 512 1024; do
    if [ "$m" = house ]; then
      (cd bench/peer && node peer.mjs "../../$bin" "$size" "$peer_seconds") | sed 's/^GLSERVE_PEER /GLSERVE_PEER model=house /' | tee -a "$raw"
    else
      (cd bench/peer && node peer.mjs "../../$bin" "$size" "$peer_seconds" "$m") | tee -a "$raw"
    fi
  done
done

python3 bench/models_report.py "$raw" "$tmp/models.json" "$out/models.md" "$out/models.svg" "bench/models.sh $*"
echo "wrote $out/models.md, $out/models.svg" >&2
