#!/usr/bin/env bash
# Speed against error at the defaults (issue 25), every figure from this one run, 512x512:
#   served   frames/s under 8 connections (wrk, bench/models.lua, a different view each request) of
#            each sample in three modes: "defaults" (the model and the view alone: aa auto, the automatic
#            level of detail), "noaa" (the same, aa none) and "full" (full detail, no MSAA)
#   error    PSNR of the defaults and noaa frames against the full-detail MSAA 4 frame of the same
#            view, at 8 views (yaw 0, 45, ... 315, pitch 15); what auto drew and the triangles (X-LOD)
#   peer     headless Chromium + three.js, full detail, canvas.toDataURL (bench/peer/peer.mjs)
# Writes bench/results/defaults.md, defaults.txt (raw lines) and defaults.svg (frames/s against PSNR).
# Usage: bench/defaults.sh [SECONDS per wrk run, default 8] [SECONDS per peer mode, default 5]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-8}"
peer_seconds="${2:-5}"
scripts/setup.sh --preset release --with-browser >/dev/null
command -v wrk >/dev/null || apt-get install -y -q --no-install-recommends wrk >/dev/null
[ -d bench/peer/node_modules/three ] || (cd bench/peer && npm ci --no-audit --no-fund --loglevel=error)

bin=build/release/glserve
out=bench/results
raw="$out/defaults.txt"
mkdir -p "$out" build/load-logs
: >"$raw"
port=18474
tmp="$(mktemp -d)"
samples=(/usr/share/glmark2/models/bunny.obj /usr/share/assimp/models/glTF2/2CylinderEngine-glTF-Binary/2CylinderEngine.glb
         /usr/share/assimp/models/glTF2/BoxTextured-glTF-Binary/BoxTextured.glb /usr/share/assimp/models/OBJ/spider.obj)
flags=()
for m in "${samples[@]}"; do flags+=(--models "$m"); done
"$bin" serve --port "$port" --queue 256 --store none "${flags[@]}" 2>build/load-logs/defaults.log &
server_pid=$!
trap 'kill -TERM $server_pid 2>/dev/null || true; rm -rf "$tmp"' EXIT
for _ in $(seq 600); do curl -sf "http://127.0.0.1:$port/healthz" >/dev/null && break; sleep 0.1; done

names=(house bunny 2CylinderEngine BoxTextured spider)
echo "== error: PSNR against full-detail MSAA 4" >&2
for name in "${names[@]}"; do
  for yaw in 0 45 90 135 180 225 270 315; do
    view="\"model\":\"$name\",\"width\":512,\"height\":512,\"view\":{\"yaw\":$yaw,\"pitch\":15}"
    for mode in defaults noaa truth; do
      case $mode in
        defaults) body="{$view}" ;;
        noaa) body="{$view,\"aa\":\"none\"}" ;;
        truth) body="{$view,\"aa\":\"msaa4\",\"lod\":{\"level\":0}}" ;;
      esac
      curl -sf -D "$tmp/$mode.h" -o "$tmp/$mode.png" -H 'Content-Type: application/json' -d "$body" \
        "http://127.0.0.1:$port/render?model=$name"
    done
    for mode in defaults noaa; do
      aa=$(tr -d '\r' <"$tmp/$mode.h" | sed -n 's/^X-Antialiasing: //Ip')
      tris=$(tr -d '\r' <"$tmp/$mode.h" | sed -n 's/^X-LOD: .*triangles=\([0-9]*\).*/\1/Ip')
      psnr=$(python3 bench/frame_psnr.py "$tmp/$mode.png" "$tmp/truth.png")
      echo "GLSERVE_ERROR model=$name mode=$mode yaw=$yaw aa=$aa triangles=${tris:-0} psnr=$psnr" | tee -a "$raw"
    done
  done
done

echo "== served (8 connections)" >&2
for name in "${names[@]}"; do
  for mode in defaults noaa full; do
    GLSERVE_MODEL="$name" GLSERVE_MODE="$mode" wrk -t2 -c8 -d2s -s bench/models.lua "http://127.0.0.1:$port" >/dev/null
    line=$(GLSERVE_MODEL="$name" GLSERVE_MODE="$mode" wrk -t2 -c8 -d"${seconds}s" --timeout 10s -s bench/models.lua \
             "http://127.0.0.1:$port" | grep GLSERVE_WRK)
    echo "model=$name mode=$mode connections=8 size=512 $line" | tee -a "$raw"
  done
done
kill -TERM "$server_pid"; wait "$server_pid" || true

echo "== peer (headless Chromium + three.js, full detail)" >&2
(cd bench/peer && node peer.mjs "../../$bin" 512 "$peer_seconds") | sed 's/^GLSERVE_PEER /GLSERVE_PEER model=house /' | tee -a "$raw"
for m in "${samples[@]}"; do (cd bench/peer && node peer.mjs "../../$bin" 512 "$peer_seconds" "$m") | tee -a "$raw"; done

python3 bench/defaults_report.py "$raw" "$out/defaults.md" "$out/defaults.svg" "bench/defaults.sh $*"
echo "wrote $out/defaults.md, $out/defaults.svg" >&2
