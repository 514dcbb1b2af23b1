#!/usr/bin/env bash
# Slow clients against the edge, with Debian's slowhttptest on loopback: slowloris (heads
# trickled in), slow body (R-U-Dead-Yet: a declared body trickled in) and slow read (answers
# read through a tiny window), 400 connections each. Beside each attack a probe makes a
# normal GET /render on a new connection every 100 ms and records its latency; after each,
# wrk measures frames/s second by second until the rate is back within 10% of the baseline
# taken before any attack. Every figure comes from this one run. Writes bench/results/slow_clients.md.
# Usage: bench/slow_clients.sh [ATTACK_SECONDS, default 30]
set -euo pipefail
cd "$(dirname "$0")/.."
attack_seconds="${1:-30}"
scripts/setup.sh --preset release >/dev/null
need=()
command -v wrk >/dev/null || need+=(wrk)
command -v slowhttptest >/dev/null || need+=(slowhttptest)
if ((${#need[@]})); then apt-get install -y -q --no-install-recommends "${need[@]}" >/dev/null; fi

bin=build/release/glserve
port=18473
url="http://127.0.0.1:$port"
out=bench/results/slow_clients.md
logs=build/slow-clients
mkdir -p "$logs"
# The frame the probe and wrk ask for: the house at 256x256, the server's defaults otherwise.
frame="/render?width=256&height=256&view.yaw=30&view.pitch=15"

"$bin" serve --port "$port" 2>"$logs/server.log" &
server_pid=$!
trap 'kill -TERM "$server_pid" 2>/dev/null || true' EXIT
for _ in $(seq 100); do curl -sf "$url/healthz" >/dev/null && break; sleep 0.1; done
curl -sf "$url/healthz" >/dev/null || { echo "slow_clients: the server did not start" >&2; exit 1; }

fps() {  # frames/s over $1 seconds, 8 connections
  wrk -t2 -c8 -d"${1}s" "$url$frame" | awk '/Requests\/sec/ {print $2}'
}

wrk -t2 -c8 -d2s "$url$frame" >/dev/null  # warm-up
baseline="$(fps 5)"
echo "baseline: $baseline frames/s"

{
  echo "# Slow clients (bench/slow_clients.sh)"
  echo
  echo "Run on $(date -u +%Y-%m-%d) by \`bench/slow_clients.sh $attack_seconds\` on $(nproc) cores, $(lscpu | awk -F: '/Model name/ {gsub(/^ +/, "", $2); print $2}'),"
  echo "glserve at its defaults (\`--read-timeout-ms 5000\`, \`--min-client-kib-s 64\`, \`--keep-alive-s 5\`,"
  echo "\`--max-connections 1024\`). Each attack: slowhttptest with 400 connections opened at 200/s"
  echo "for $attack_seconds s. The probe: a normal \`GET $frame\` on a new connection every 100 ms"
  echo "during the attack. Recovery: wrk (8 connections) in 1 s slices after slowhttptest exits, until"
  echo "frames/s are within 10% of the baseline of ${baseline} frames/s measured before the attacks."
  echo
  echo "| attack | slowhttptest | probes | failed | p50 ms | p99 ms | max ms | closed by deadline | recovered after |"
  echo "|---|---|---|---|---|---|---|---|---|"
} >"$out"

closed_by() {  # the server's count of connections it closed for a reason
  curl -sf "$url/metrics" | awk -v r="$1" -F'[{}" ]+' '$1 == "glserve_connections_closed_total" && $3 == r {print $4}' | head -n1
}

run_attack() {  # name, the path attacked, slowhttptest flags...
  local name="$1" target="$2"; shift 2
  local before_head before_body before_write
  before_head="$(closed_by head_timeout)"; before_body="$(closed_by body_timeout)"; before_write="$(closed_by write_timeout)"
  slowhttptest -c 400 -r 200 -l "$attack_seconds" -p 3 "$@" -u "$url$target" >"$logs/$name.txt" 2>&1 &
  local attack_pid=$!
  sleep 3  # let the attack reach its connections
  python3 bench/slow_probe.py "$url$frame" "$((attack_seconds - 5))" >"$logs/$name.probe"
  wait "$attack_pid" || true
  local recovered=">10 s"
  for s in $(seq 1 10); do
    local rate
    rate="$(fps 1)"
    echo "$name: after $s s $rate frames/s" >>"$logs/recovery.txt"
    if awk -v r="$rate" -v b="$baseline" 'BEGIN {exit !(r >= 0.9 * b)}'; then recovered="$s s ($rate frames/s)"; break; fi
  done
  local closed
  closed="head $(( $(closed_by head_timeout || echo 0) - ${before_head:-0} )), body $(( $(closed_by body_timeout || echo 0) - ${before_body:-0} )), write $(( $(closed_by write_timeout || echo 0) - ${before_write:-0} ))"
  read -r probes failed p50 p99 max <"$logs/$name.probe"
  echo "$name: $probes probes, $failed failed, p50 $p50 ms, p99 $p99 ms, max $max ms; closed $closed; recovered $recovered"
  echo "| $name | \`$* -u $target\` | $probes | $failed | $p50 | $p99 | $max | $closed | $recovered |" >>"$out"
}

# Slow read asks for an answer far larger than the socket buffers (1024x1024 at PNG level 0:
# 3.1 MB), so that the server must hold it while the reader crawls.
big="/render?width=1024&height=1024&png.level=0&view.yaw=30"
run_attack slowloris "$frame" -H -i 2 -x 24
run_attack "slow body" "$frame" -B -i 2 -s 8192 -x 10
run_attack "slow read" "$big" -X -k 3 -n 1 -w 16 -y 32 -z 32

{
  echo
  echo "The goals: p99 within 1000 ms during each attack, and recovery within 10 s. slowhttptest's own"
  echo "reports are in \`$logs/\` after a run. The edge reads every connection in one event loop, so a"
  echo "slow client holds no thread; its head must be whole 5 s after its first byte, its body must"
  echo "arrive at 64 KiB/s or more after its first 5 s, and an answer must be read at that pace after"
  echo "its first 5 s: past a deadline the connection is answered 408 (head, body) or closed (answer)."
  echo "The slow-read attack asks for 1024x1024 frames at PNG level 0 (3.1 MB each), so it is a render"
  echo "load too (a frame of 1024x1024 costs tens of ms here): the slowest probe most likely waited in the"
  echo "render queue behind the attack's own frames; the probe records no Server-Timing, so that is not shown."
} >>"$out"
echo "wrote $out"
