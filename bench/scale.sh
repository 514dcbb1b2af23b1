#!/usr/bin/env bash
# Past one machine: two glserve replicas behind nginx on loopback, the load of
# bench/load.lua at 64 connections. Checks that every sampled answer is a valid
# PNG, that both replicas served, and that either replica answers a request
# with the same bytes. Writes bench/results/scale.md.
# Usage: bench/scale.sh [SECONDS, default 10]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-10}"
scripts/setup.sh --preset release >/dev/null
need=()
command -v wrk >/dev/null || need+=(wrk)
command -v nginx >/dev/null || [ -x /usr/sbin/nginx ] || need+=(nginx-light)
if ((${#need[@]})); then apt-get install -y -q --no-install-recommends "${need[@]}" >/dev/null; fi
nginx=$(command -v nginx || echo /usr/sbin/nginx)

bin=build/release/glserve
work=build/scale
rm -rf "$work" && mkdir -p "$work/frames"
a=18481 b=18482 front=18480
pids=()
cleanup() { for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null || true; done; wait 2>/dev/null || true; }
trap cleanup EXIT

for port in $a $b; do
  # 64 connections split over two replicas: a queue of 64 each sheds nothing.
  "$bin" serve --port "$port" --queue 64 2>"$work/replica-$port.log" &
  pids+=($!)
done
sed -e "s/127.0.0.1:8081/127.0.0.1:$a/; s/127.0.0.1:8082/127.0.0.1:$b/; s/listen 127.0.0.1:8080/listen 127.0.0.1:$front/" \
    docs/nginx-replicas.conf >"$work/nginx.conf"
"$nginx" -c "$PWD/$work/nginx.conf" -p "$PWD/$work/" -g "daemon off;" 2>"$work/nginx.log" &
pids+=($!)
for port in $a $b $front; do
  for _ in $(seq 100); do curl -sf "http://127.0.0.1:$port/healthz" >/dev/null && break; sleep 0.1; done
done

wrk_line=$(GLSERVE_SIZE=512 wrk -t2 -c64 -d"${seconds}s" --timeout 10s -s bench/load.lua "http://127.0.0.1:$front" | grep GLSERVE_WRK)

# Valid PNGs through the balancer, 40 views.
for i in $(seq 0 39); do
  curl -sf -o "$work/frames/f$i.png" "http://127.0.0.1:$front/render?width=256&height=256&view.yaw=$((i * 9))&view.pitch=20"
done
png_line=$(python3 bench/png_check.py "$work"/frames/*.png | tail -1)

# The same request, straight to each replica: the same bytes.
q="width=320&height=240&view.yaw=33&view.pitch=-12&texture=wood&msaa=4"
curl -sf -o "$work/a.png" "http://127.0.0.1:$a/render?$q"
curl -sf -o "$work/b.png" "http://127.0.0.1:$b/render?$q"
same=$(cmp -s "$work/a.png" "$work/b.png" && echo yes || echo NO)

frames() { curl -sf "http://127.0.0.1:$1/metrics" | awk '/^glserve_frames_rendered_total/ {print $2}'; }
fa=$(frames $a) fb=$(frames $b)

mkdir -p bench/results
{
  echo "# Two replicas behind nginx"
  echo
  echo "Made by \`bench/scale.sh $*\` on $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), $(nproc) cores."
  echo "nginx config: docs/nginx-replicas.conf (least_conn, keep-alive upstream, retry another replica on 503)."
  echo
  echo "- Load through nginx, 64 connections, 512x512, ${seconds} s: \`$wrk_line\`"
  echo "- Frames rendered: replica A $fa, replica B $fb (both serve)."
  echo "- 40 frames through nginx checked by bench/png_check.py: $png_line."
  echo "- The same request to replica A and to replica B: identical bytes: **$same** ($(stat -c %s "$work/a.png") bytes)."
  echo
  echo "One machine has two cores: two replicas share them, so this shows that replicas serve alike,"
  echo "not that they add throughput here; on N machines each replica brings its own cores."
} >bench/results/scale.md
cat bench/results/scale.md
[ "$same" = yes ] && [ "${fa:-0}" -gt 0 ] && [ "${fb:-0}" -gt 0 ]
