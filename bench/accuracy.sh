#!/usr/bin/env bash
# Speed against error: builds, installs gnuplot for the plot if missing (root),
# runs glserve-accuracy over every setting, writes bench/results/speed_vs_error.*.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh --preset release
if ! command -v gnuplot >/dev/null && [ "$(id -u)" -eq 0 ]; then
  DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends gnuplot-nox >/dev/null
fi
build/release/bench/glserve-accuracy "$@"
