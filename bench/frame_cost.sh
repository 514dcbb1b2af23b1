#!/usr/bin/env bash
# Where one model's frame spends its time on this GL: the render time the server reports
# (Server-Timing "render": clear, draw, glFinish; the resolve, readback and encode are left out)
# of the default request and of variants that each change one thing, one request at a time
# on an otherwise idle server, every figure from this one run.
#   variants   aa none / ssaa2 / msaa4, Gouraud, 256 and 1024 a side, full detail, the coarsest
#              levels, 2 and 4 times the framing distance (each with aa none beside the defaults)
#   figures    median, 10th and 90th percentile over REPS renders at each of 4 views
#              (yaw 30, 120, 210, 300; pitch 15), and the median as a share of the defaults'
# Writes bench/results/frame_cost.md.
# Usage: bench/frame_cost.sh [MODEL FILE, default 2CylinderEngine] [REPS per view, default 7]
set -euo pipefail
cd "$(dirname "$0")/.."
file="${1:-/usr/share/assimp/models/glTF2/2CylinderEngine-glTF-Binary/2CylinderEngine.glb}"
reps="${2:-7}"
scripts/setup.sh --preset release >/dev/null
bin=build/release/glserve
out=bench/results/frame_cost.md
name="$(basename "${file%.*}")"
port=18475
mkdir -p build/load-logs
"$bin" serve --port "$port" --store none --models "$file" 2>build/load-logs/frame_cost.log &
server_pid=$!
trap 'kill -TERM $server_pid 2>/dev/null || true' EXIT
for _ in $(seq 600); do curl -sf "http://127.0.0.1:$port/healthz" >/dev/null && break; sleep 0.1; done
curl -sf "http://127.0.0.1:$port/healthz" >/dev/null || { echo "frame_cost.sh: the server did not start" >&2; exit 1; }

# The framing distance, from the default view's X-View (its distance field).
framing=$(curl -sf -D - -o /dev/null -H 'Content-Type: application/json' -d "{\"model\":\"$name\"}" \
            "http://127.0.0.1:$port/render" | tr -d '\r' | sed -n 's/^X-View: .*"distance":\([0-9.e+-]*\).*/\1/Ip')
[ -n "$framing" ] || { echo "frame_cost.sh: no distance in X-View" >&2; exit 1; }
twice=$(python3 -c "print($framing * 2)")
four=$(python3 -c "print($framing * 4)")

labels=() fields=() views=()
variant() { labels+=("$1"); fields+=("$2"); views+=("${3:-}"); }
variant "defaults" ""
variant "aa none" ',"aa":"none"'
variant "aa ssaa2" ',"aa":"ssaa2"'
variant "aa msaa4" ',"aa":"msaa4"'
variant "Gouraud, aa none" ',"aa":"none","shading":"gouraud"'
variant "256x256, aa none" ',"aa":"none","width":256,"height":256'
variant "1024x1024, aa none" ',"aa":"none","width":1024,"height":1024'
variant "full detail, aa none" ',"aa":"none","lod":{"level":0}'
variant "coarsest levels, aa none" ',"aa":"none","lod":{"level":64}'
variant "2x the distance" '' ",\"distance\":$twice"
variant "2x the distance, aa none" ',"aa":"none"' ",\"distance\":$twice"
variant "4x the distance" '' ",\"distance\":$four"
variant "4x the distance, aa none" ',"aa":"none"' ",\"distance\":$four"

{
  echo "# Where a frame's time goes: $name"
  echo
  echo "Made by \`bench/frame_cost.sh${*:+ $*}\` in one run on $(lscpu | sed -n 's/^Model name: *//p' | head -1) ($(nproc) cores), llvmpipe; one request at a time."
  echo
  echo "*render ms*: Server-Timing's \`render\` (clear, draw, glFinish; resolve, readback and encode left out) over $reps renders at each of 4 views (yaw 30, 120, 210, 300; pitch 15), 512x512 unless said; *share*: the median over the defaults' median. *drew*: X-Antialiasing and X-LOD's triangles at yaw 30."
  echo
  echo "| request | render ms median | p10 | p90 | share of the defaults | drew |"
  echo "|---|---|---|---|---|---|"
} >"$out"
base=""
for i in "${!labels[@]}"; do
  samples=()
  drew=""
  for yaw in 30 120 210 300; do
    body="{\"model\":\"$name\",\"view\":{\"yaw\":$yaw,\"pitch\":15${views[$i]}}${fields[$i]}}"
    for _ in $(seq "$reps"); do
      head=$(curl -sf -D - -o /dev/null -H 'Content-Type: application/json' -d "$body" "http://127.0.0.1:$port/render" | tr -d '\r')
      samples+=("$(sed -n 's/^Server-Timing: .*render;dur=\([0-9.]*\).*/\1/Ip' <<<"$head")")
      if [ -z "$drew" ]; then
        drew="$(sed -n 's/^X-Antialiasing: //Ip' <<<"$head"), $(sed -n 's/^X-LOD: .*triangles=\([0-9]*\).*/\1/Ip' <<<"$head") triangles"
      fi
    done
  done
  line=$(printf '%s\n' "${samples[@]}" | python3 -c '
import statistics, sys
v = sorted(float(x) for x in sys.stdin if x.strip())
q = lambda p: v[min(len(v) - 1, int(p * len(v)))]
print(f"{statistics.median(v):.2f} {q(0.1):.2f} {q(0.9):.2f}")')
  read -r median p10 p90 <<<"$line"
  [ -n "$base" ] || base=$median
  share=$(python3 -c "print(f'{$median / $base:.2f}')")
  echo "| ${labels[$i]} | $median | $p10 | $p90 | $share | $drew |" | tee -a "$out"
done
echo "wrote $out" >&2
