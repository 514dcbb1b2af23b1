#!/usr/bin/env bash
# Three replicas on one store behind nginx (deploy/nginx/glserve.conf) on
# loopback, wrk at 8 connections over four models (the house and three
# samples), 256x256 frames at their defaults, a new URL on every request (no
# frame from nginx's cache):
#   steady    SECONDS before anything happens
#   kill      SECONDS in which one replica is killed (SIGKILL) a second in and
#             started again at once: non-2xx answers, frames/s, the restarted
#             replica's time to healthy and its first frame (its models from
#             their baked files: no re-bake)
#   after     SECONDS once it is back
#   rolling   each replica in turn gets SIGTERM and starts again, under load
# Writes bench/results/replicas.md. Usage: bench/replicas.sh [SECONDS, default 8]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-8}"
scripts/setup.sh --preset release >/dev/null
nginx=/usr/sbin/nginx
bin=build/release/glserve
work=build/replicas
rm -rf "$work" && mkdir -p "$work/nginx" "$work/store"
ports=(18581 18582 18583) front=18580
samples=(--models /usr/share/glmark2/models/bunny.obj
         --models /usr/share/assimp/models/glTF2/BoxTextured-glTF-Binary/BoxTextured.glb
         --models /usr/share/assimp/models/OBJ/spider.obj)
models=house,bunny,BoxTextured,spider
declare -A pid
nginx_pid=
cleanup() {
  for p in "${pid[@]}"; do kill -TERM "$p" 2>/dev/null || true; done
  [ -n "$nginx_pid" ] && kill -TERM "$nginx_pid" 2>/dev/null || true
  wait 2>/dev/null || true
}
trap cleanup EXIT
now_ms() { date +%s%3N; }
healthy() { curl -sf "http://127.0.0.1:$1/healthz" >/dev/null; }
started_ms=0
start_replica() {  # PORT: starts it and waits until healthy; started_ms: how long that took
  local t0; t0=$(now_ms)
  "$bin" serve --port "$1" --store "$work/store" "${samples[@]}" >>"$work/replica-$1.log" 2>&1 &
  pid[$1]=$!
  until healthy "$1"; do sleep 0.01; done
  started_ms=$(($(now_ms) - t0))
}
for p in "${ports[@]}"; do start_replica "$p"; done  # the first start bakes into the store
sed -e "s/127.0.0.1:8081/127.0.0.1:${ports[0]}/g; s/127.0.0.1:8082/127.0.0.1:${ports[1]}/g; s/127.0.0.1:8083/127.0.0.1:${ports[2]}/g" \
    -e "s/listen 127.0.0.1:8080;/listen 127.0.0.1:$front;/" deploy/nginx/glserve.conf >"$work/nginx.conf"
# nginx's workers (user nobody) keep their cache and temporary files where they can reach them.
prefix=$(mktemp -d /tmp/glserve-replicas-nginx-XXXXXX)
chmod 755 "$prefix"
"$nginx" -c "$PWD/$work/nginx.conf" -p "$prefix/" -g "daemon off;" 2>"$work/nginx.log" &
nginx_pid=$!
until healthy "$front"; do sleep 0.05; done
load() {  # RUN SECONDS: wrk through nginx, its summary line (RUN: each phase its own URLs)
  GLSERVE_RUN=$1 GLSERVE_MODELS=$models wrk -t2 -c8 -d"$2s" --timeout 10s -s bench/replicas.lua "http://127.0.0.1:$front" | grep GLSERVE_WRK
}
load_in_background() {  # RUN SECONDS FILE: the same, its line into FILE; loader: its pid
  load "$1" "$2" >"$3" &
  loader=$!
}
field() { echo "$1" | tr ' ' '\n' | sed -n "s/^$2=//p"; }
load 1 2 >/dev/null  # warm: every replica has drawn its share of the models

steady=$(load 2 "$seconds")
victim=${ports[1]}
load_in_background 3 "$seconds" "$work/during.txt"
sleep 1
kill -KILL "${pid[$victim]}"; wait "${pid[$victim]}" 2>/dev/null || true
start_replica "$victim"
restart_ms=$started_ms
t0=$(now_ms)
curl -sf -o /dev/null "http://127.0.0.1:$victim/render?model=bunny&width=256&height=256&view.yaw=1"
first_frame_ms=$(($(now_ms) - t0))
wait "$loader"
during=$(cat "$work/during.txt")
# Its models came from the store's baked files: the second start's log lines say so.
cached=$(grep -c "read from its baked file" "$work/replica-$victim.log" || true)
after=$(load 4 "$seconds")

# Rolling restart: each replica in turn SIGTERM, then started again, under load.
load_in_background 5 $((3 * 4)) "$work/rolling.txt"
for p in "${ports[@]}"; do
  sleep 1
  kill -TERM "${pid[$p]}"; wait "${pid[$p]}" 2>/dev/null || true
  start_replica "$p"
done
wait "$loader"
rolling=$(cat "$work/rolling.txt")

row() {  # NAME LINE
  printf "| %s | %s | %s | %s | %s | %s | %s |\n" "$1" "$(field "$2" requests)" "$(field "$2" non2xx)" \
    "$(field "$2" socket_errors)" "$(field "$2" rps)" "$(field "$2" p50_ms)" "$(field "$2" p99_ms)"
}
table="| phase | requests | non-2xx | socket errors | frames/s | p50 ms | p99 ms |
|---|---|---|---|---|---|---|
$(row "steady, 3 replicas" "$steady")
$(row "one killed (SIGKILL at 1 s) and restarted" "$during")
$(row "after, 3 replicas" "$after")
$(row "rolling restart (SIGTERM each in turn)" "$rolling")"
summary="The killed replica was healthy again ${restart_ms} ms after its start (its log: ${cached} model(s) read from their baked files over its two starts, the first of which found them baked by the replica that started first), and drew its first bunny frame in ${first_frame_ms} ms."
echo "$table"
echo "$summary"
{
  echo "# Replicas behind nginx: a kill and a rolling restart"
  echo
  echo "Made by \`bench/replicas.sh $seconds\` on $(date -u +%Y-%m-%d), $(nproc) cores ($(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')), llvmpipe:"
  echo "three replicas on one store behind Debian's nginx with \`deploy/nginx/glserve.conf\`, wrk -t2 -c8 through it,"
  echo "GET /render of the house, the bunny, BoxTextured and the spider in turn at 256x256 and their defaults,"
  echo "a new view each request (\`bench/replicas.lua\`). The three replicas share this machine's 2 cores, so"
  echo "frames/s here say nothing of scaling (see bench/results/scale.md); what the run shows is what a client sees"
  echo "when a replica dies or restarts."
  echo
  echo "$table"
  echo
  echo "$summary"
} >bench/results/replicas.md
