#!/usr/bin/env bash
# Uploads and the store, measured against the real server on loopback
# (bench/upload_bench.py says what each part does): the bunny's upload to its
# first frame, a cold stored model's first frame, a second start with the four
# samples against a first, the memory one 64 MiB upload holds while it streams,
# SIGKILLs at random moments, and 200 uploads cycled through a budget of four.
# Writes bench/results/upload.md. Usage: bench/upload.sh [RUNS] [KILLS] [MODELS]
set -euo pipefail
cd "$(dirname "$0")/.."
runs="${1:-5}" kills="${2:-30}" models="${3:-200}"
cmake --build build/release --target glserve glserve-bake >/dev/null
bake="$(build/release/bench/glserve-bake /usr/share/glmark2/models/bunny.obj \
  /usr/share/assimp/models/glTF2/2CylinderEngine-glTF-Binary/2CylinderEngine.glb \
  /usr/share/assimp/models/glTF2/BoxTextured-glTF-Binary/BoxTextured.glb /usr/share/assimp/models/OBJ/spider.obj --runs "$runs")"
echo "$bake"
http="$(python3 bench/upload_bench.py build/release/glserve --runs "$runs" --kills "$kills" --models "$models")"
echo "$http"
{
  echo "# Uploads, the store and the bake"
  echo
  echo "Made by \`bench/upload.sh $runs $kills $models\` on $(date -u +%Y-%m-%d), $(nproc) cores ($(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')), llvmpipe."
  echo
  echo "## A baked file against the bake (\`glserve-bake\`, median of $runs)"
  echo
  echo "The full load (parse, LOD chains, normal maps, clusters, BVH, feature edges) against reading the"
  echo "baked file (mapped, SHA-256 checked, decoded), and against the bake cache's whole answer"
  echo "(the source's SHA-256 too). ratio: the bake's time over the cache's."
  echo
  echo '```'
  echo "$bake"
  echo '```'
  echo
  echo "## Over HTTP (\`bench/upload_bench.py\`)"
  echo
  echo '```'
  echo "$http"
  echo '```'
} > bench/results/upload.md
