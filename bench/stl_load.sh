#!/usr/bin/env bash
# The STL loader on a 1M-triangle binary STL (bench/stl_grid.py: a terraced
# height field, smooth slopes and steps past the crease): parseStl's time, and
# its read, weld and split steps, median of 5 runs. Writes bench/results/stl_load.md.
# Usage: bench/stl_load.sh [TRIANGLES]   (default 1000000)
set -euo pipefail
cd "$(dirname "$0")/.."
triangles="${1:-1000000}"
cmake --build build/release --target glserve-stl >/dev/null
file=build/bench/grid-$triangles.stl
mkdir -p build/bench
[ -f "$file" ] || python3 bench/stl_grid.py "$triangles" "$file"
result="$(build/release/bench/glserve-stl "$file" --runs 5)"
echo "$result"
{
  echo "# STL load time"
  echo
  echo "Made by \`bench/stl_load.sh $triangles\` on $(date -u +%Y-%m-%d), $(nproc) cores ($(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'))."
  echo "The file: \`bench/stl_grid.py $triangles\`, a terraced height field (smooth slopes, steps past the 30-degree crease)."
  echo "The time is parseStl's alone, before baking (LOD chains, BVH, feature edges come after, in loadModel)."
  echo
  echo '```'
  echo "$result"
  echo '```'
} > bench/results/stl_load.md
