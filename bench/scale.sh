#!/usr/bin/env bash
# Past one machine: two glserve replicas behind nginx on loopback, the load of
# bench/load.lua at 64 connections. Checks that every sampled answer is a valid
# PNG, that both replicas served, and that either replica answers a request
# with the same bytes. Then a turntable replay (bench/turntable.py: 36 views,
# ROUNDS rounds, 8 clients, GET and POST) through nginx with its frame cache
# (docs/nginx-replicas.conf) and through the same nginx without it, in one run:
# hit ratio and frames/s. Writes bench/results/scale.md.
# Usage: bench/scale.sh [SECONDS, default 10] [ROUNDS, default 10]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-10}"
rounds="${2:-10}"
scripts/setup.sh --preset release >/dev/null
need=()
command -v wrk >/dev/null || need+=(wrk)
command -v nginx >/dev/null || [ -x /usr/sbin/nginx ] || need+=(nginx-light)
command -v python3 >/dev/null || need+=(python3)
if ((${#need[@]})); then apt-get install -y -q --no-install-recommends -o DPkg::Lock::Timeout=900 "${need[@]}" >/dev/null; fi
nginx=$(command -v nginx || echo /usr/sbin/nginx)

bin=build/release/glserve
work=build/scale
rm -rf "$work" && mkdir -p "$work/frames"
a=18481 b=18482 front=18480 plain=18479  # front: nginx with the cache; plain: the same without it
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
# Without the cache: the cache's directives deleted, all else the same.
mkdir -p "$work/plain"
sed -e "s/listen 127.0.0.1:$front/listen 127.0.0.1:$plain/" \
    -e '/^[[:space:]]*\(proxy_cache\|proxy_no_cache\|proxy_ignore_headers\)/d' "$work/nginx.conf" >"$work/nginx-plain.conf"
if grep -v '^[[:space:]]*#' "$work/nginx-plain.conf" | grep -q 'proxy_cache'; then
  echo "scale.sh: a cache directive is left in $work/nginx-plain.conf" >&2; exit 1
fi
start_nginx() {  # CONF PREFIX LOG
  "$nginx" -t -q -c "$PWD/$1" -p "$PWD/$2/" 2>"$3" || { cat "$3" >&2; exit 1; }
  "$nginx" -c "$PWD/$1" -p "$PWD/$2/" -g "daemon off;" 2>"$3" &
  pids+=($!)
}
start_nginx "$work/nginx.conf" "$work" "$work/nginx.log"
start_nginx "$work/nginx-plain.conf" "$work/plain" "$work/nginx-plain.log"
for port in $a $b $front $plain; do
  for _ in $(seq 100); do curl -sf "http://127.0.0.1:$port/healthz" >/dev/null && break; sleep 0.1; done
done

# Every request a new view: a cache could only cost here, so this load goes through the front without one.
wrk_line=$(GLSERVE_SIZE=512 wrk -t2 -c64 -d"${seconds}s" --timeout 10s -s bench/load.lua "http://127.0.0.1:$plain" | grep GLSERVE_WRK)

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

# The turntable replay, without the cache and then with it (emptied first), GET then POST.
replay_rows=""
cache_ok=yes
for method in GET POST; do
  for via in plain cache; do
    port=$plain
    [ "$via" = cache ] && port=$front
    before=$(( $(frames $a) + $(frames $b) ))
    line=$(python3 bench/turntable.py "http://127.0.0.1:$port" "$method" --views 36 --rounds "$rounds" --concurrency 8)
    rendered=$(( $(frames $a) + $(frames $b) - before ))
    echo "$via $method: $line (rendered $rendered)" >&2
    # With the cache, every round after the first must be served by it (nearly: 90% of those).
    if [ "$via" = cache ] && ((rounds > 1)) && ! python3 -c '
import json, sys
r = json.loads(sys.argv[1])
sys.exit(0 if r["hit_ratio"] >= 0.9 * (r["rounds"] - 1) / r["rounds"] else 1)' "$line"; then
      cache_ok=NO
    fi
    replay_rows+=$(python3 -c '
import json, sys
r = json.loads(sys.argv[1])
print("| %s | %s | %d | %d | %.1f%% | %.1f | %.1f | %.1f | %s |" % (sys.argv[3], r["method"], r["requests"], int(sys.argv[2]),
      100 * r["hit_ratio"], r["frames_per_s"], r["p50_ms"], r["p95_ms"], ", ".join("%s %d" % kv for kv in sorted(r["status"].items()))))
' "$line" "$rendered" "$([ "$via" = cache ] && echo "nginx + cache" || echo "nginx, no cache")")$'\n'
  done
done
# A frame the cache answers is the replica's frame, byte for byte.
tq="width=512&height=512&view.yaw=10&view.pitch=15"
curl -sf -D "$work/hit.h" -o "$work/hit.png" "http://127.0.0.1:$front/render?$tq"
curl -sf -o "$work/direct.png" "http://127.0.0.1:$a/render?$tq"
hit_status=$(awk 'tolower($1) == "x-cache-status:" {print $2}' "$work/hit.h" | tr -d '\r')
hit_same=$(cmp -s "$work/hit.png" "$work/direct.png" && echo yes || echo NO)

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
  echo "## Turntable replay: nginx's frame cache"
  echo
  echo "bench/turntable.py: 36 views (yaw every 10 degrees, pitch 15), 512x512, the default request (gpaa, PNG),"
  echo "$rounds rounds in order, 8 clients on keep-alive connections; GET as a query, POST as a JSON body."
  echo "Hit ratio: answers nginx marked X-Cache-Status HIT; rendered: frames the replicas drew during the replay."
  echo "The cache is nginx's \`proxy_cache\` of docs/nginx-replicas.conf; \"no cache\" is the same config without it."
  echo
  echo "| front | method | requests | rendered | hit ratio | frames/s | p50 ms | p95 ms | status |"
  echo "|---|---|---|---|---|---|---|---|---|"
  printf '%s' "$replay_rows"
  echo
  echo "- A frame served from the cache (X-Cache-Status **${hit_status:-none}**) against the same request straight to replica A: identical bytes: **$hit_same**."
  echo "- Every round after the first served by the cache (at least 90% of those answers HIT, GET and POST): **$cache_ok**."
  echo
  echo "One machine has two cores: two replicas share them, so this shows that replicas serve alike,"
  echo "not that they add throughput here; on N machines each replica brings its own cores."
} >bench/results/scale.md
cat bench/results/scale.md
[ "$same" = yes ] && [ "$hit_same" = yes ] && [ "$cache_ok" = yes ] && [ "${fa:-0}" -gt 0 ] && [ "${fb:-0}" -gt 0 ]
