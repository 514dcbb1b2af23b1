#!/usr/bin/env bash
# Throughput and latency under load, every figure from this one run:
#   ours      glserve as ./run starts it (defaults)
#   workers1  the same with --workers 1 (is the second GL worker worth it?)
#   lp2       --workers 1 --llvmpipe-threads 2: Mesa rasterizes on two threads beside the worker
#   w2lp1     --llvmpipe-threads 1 (two workers, each with a rasterizer thread)
#   naive     --workers 1 --png-level 6 --png-filter all --png-engine libpng (libpng's defaults)
#   peer      headless Chromium rendering the house with three.js (WebGL), PNG by screenshot and by toDataURL
#   ceiling   render + readback alone, in process, no encoding
# wrk posts a different view each request (bench/load.lua). Writes bench/results/load.md.
# Usage: bench/load.sh [SECONDS per run, default 10]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-10}"
scripts/setup.sh --preset release --with-browser >/dev/null
need=()
command -v wrk >/dev/null || need+=(wrk)
if ((${#need[@]})); then apt-get install -y -q --no-install-recommends "${need[@]}" >/dev/null; fi
# npm ci when bench/peer/node_modules is missing or is not the locked playwright-core (it is pinned).
want="$(node -p "require('./bench/peer/package-lock.json').packages['node_modules/playwright-core'].version")"
have="$(node -p "require('./bench/peer/node_modules/playwright-core/package.json').version" 2>/dev/null || true)"
if [ ! -d bench/peer/node_modules/three ] || [ "$have" != "$want" ]; then
  (cd bench/peer && npm ci --no-audit --no-fund --loglevel=error)
fi

bin=build/release/glserve
out=bench/results
mkdir -p "$out"
raw="$out/load.txt"
: >"$raw"
port=18471

rss_kib() { awk '/VmRSS/ {print $2}' "/proc/$1/status"; }

start_server() {  # name, flags...
  local name="$1"; shift
  mkdir -p build/load-logs
  "$bin" serve --port "$port" --queue 256 "$@" 2>"build/load-logs/$name.log" &
  server_pid=$!
  for _ in $(seq 100); do curl -sf "http://127.0.0.1:$port/healthz" >/dev/null && return; sleep 0.1; done
  echo "server $name did not start" >&2; exit 1
}

stop_server() { kill -TERM "$server_pid"; wait "$server_pid" || true; }

run_wrk() {  # name, connections, size
  local threads=$(( $2 < 2 ? 1 : 2 ))
  # Warm-up, then the measured run.
  GLSERVE_SIZE="$3" GLSERVE_AA="${aa:-}" wrk -t"$threads" -c"$2" -d2s -s bench/load.lua "http://127.0.0.1:$port" >/dev/null
  local line
  line=$(GLSERVE_SIZE="$3" GLSERVE_AA="${aa:-}" wrk -t"$threads" -c"$2" -d"${seconds}s" --timeout 10s -s bench/load.lua "http://127.0.0.1:$port" | grep GLSERVE_WRK)
  echo "config=$1 connections=$2 size=$3 $line" | tee -a "$raw"
}

echo "== ceiling" >&2
# The ceiling with Mesa's default rasterizer threads (its fastest render), and
# the whole in-process frame with the server's setting (LP_NUM_THREADS=0).
for size in 512 1024; do
  "build/release/bench/glserve-ceiling" "$size" 5 | sed 's/^/lp=default /' | tee -a "$raw"
  LP_NUM_THREADS=0 "build/release/bench/glserve-ceiling" "$size" 3 | sed 's/^/lp=0 /' | tee -a "$raw"
done

for config in ours workers1 lp2 w2lp1 naive; do
  case "$config" in
    ours) flags=() ;;
    workers1) flags=(--workers 1) ;;
    lp2) flags=(--workers 1 --llvmpipe-threads 2) ;;
    w2lp1) flags=(--llvmpipe-threads 1) ;;
    # The gate on expensive encodes would answer most of libpng's 1024 frames 503: off for the baseline.
    naive) flags=(--workers 1 --png-level 6 --png-filter all --png-engine libpng --heavy-encode-ms 600000) ;;
  esac
  echo "== $config ${flags[*]}" >&2
  start_server "$config" "${flags[@]}"
  echo "GLSERVE_RSS config=$config when=start kib=$(rss_kib "$server_pid")" | tee -a "$raw"
  for size in 512 1024; do
    for conns in 1 8 64; do
      case "$config" in workers1|lp2|w2lp1) [ "$size" = 1024 ] && continue ;; esac
      run_wrk "$config" "$conns" "$size"
    done
  done
  if [ "$config" = ours ]; then  # the default request, anti-aliased as the server chooses
    aa=default run_wrk ours-aa 8 512
  fi
  echo "GLSERVE_RSS config=$config when=end kib=$(rss_kib "$server_pid")" | tee -a "$raw"
  stop_server
done

echo "== peer (headless Chromium + three.js)" >&2
for size in 512 1024; do (cd bench/peer && node peer.mjs "../../$bin" "$size" "$seconds") | tee -a "$raw"; done

python3 bench/load_report.py "$raw" "$out/load.md" "bench/load.sh $*"
echo "wrote $out/load.md" >&2
