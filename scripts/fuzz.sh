#!/usr/bin/env bash
# Runs each libFuzzer target for SECONDS (default 60) from the committed seed
# corpora (tests/fuzz/corpus/*), and for the model loaders also seeds copied
# from Debian's sample packages at run time (the repository ships no
# third-party model files), new inputs kept under build/fuzz/. The targets are
# built in the asan tree (build/asan/tests/fuzz/, the `fuzz` build preset). A crash
# fails the run and leaves its input in build/fuzz/artifacts/: turn it into a
# regression test (tests/fuzz/regressions/) before fixing it.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-60}"
scripts/setup.sh --preset asan --build-preset fuzz
rm -rf build/fuzz/artifacts && mkdir -p build/fuzz/artifacts
run() {  # target, seed folders...
  local target="$1"; shift
  local corpus="build/fuzz/corpus/$target"
  mkdir -p "$corpus"
  echo "fuzz: $target for ${seconds}s"
  "build/asan/tests/fuzz/$target" -max_total_time="$seconds" -rss_limit_mb=2048 -timeout=10 -print_final_stats=1 \
    -artifact_prefix=build/fuzz/artifacts/"$target"- "$corpus" "$@" 2>&1 | grep -E "^(#[0-9]+ +DONE|Done|stat::number_of_executed_units|==[0-9]+==ERROR|SUMMARY|artifact_prefix)" || true
  # libFuzzer exits non-zero on a crash; grep above hides its status, so ask again:
  ! ls build/fuzz/artifacts/"$target"-* >/dev/null 2>&1 || { echo "fuzz: $target crashed; see build/fuzz/artifacts" >&2; return 1; }
}
# Two targets at a time, one per core (libFuzzer runs one process each):
# half the wall time for the same runs. Each one's lines are printed when it ends.
status=0
pids=() logs=()
start() {  # target, seed folders... (in the background)
  local log="build/fuzz/$1.log"
  run "$@" >"$log" 2>&1 &
  pids+=($!) logs+=("$log")
  ((${#pids[@]} < ${GLSERVE_FUZZ_PARALLEL:-2})) || finish
}
finish() {
  for i in "${!pids[@]}"; do
    wait "${pids[i]}" || status=1
    cat "${logs[i]}"
  done
  pids=() logs=()
}
start fuzz_request tests/fuzz/corpus/request tests/fuzz/corpus/query
start fuzz_wire tests/fuzz/corpus/wire
start fuzz_mesh tests/fuzz/corpus/mesh
start fuzz_png tests/fuzz/corpus/png
start fuzz_fast_png tests/fuzz/corpus/fast_png
# Model seeds from assimp-testmodels and glmark2-data: small glTF/GLB files and
# OBJ files (each OBJ followed by "\n#MTL\n" and its MTL, as fuzz_obj splits them).
models=/usr/share/assimp/models
seeds=build/fuzz/seeds
rm -rf "$seeds" && mkdir -p "$seeds/gltf" "$seeds/obj"
find "$models/glTF2" -maxdepth 2 \( -name '*.gltf' -o -name '*.glb' \) -size -200k | while read -r f; do
  cp "$f" "$seeds/gltf/$(echo "${f#"$models"/}" | tr / _)"
done
for f in "$models"/OBJ/*.obj; do
  [ "$(stat -c %s "$f")" -lt 200000 ] || continue
  out="$seeds/obj/$(basename "$f")"
  mtl="$(sed -n 's/^mtllib[[:space:]]*//p' "$f" | head -n1 | tr -d '\r')"
  sed 's/^mtllib .*/mtllib fuzz.mtl/' "$f" > "$out"  # fuzz_obj writes the MTL part as fuzz.mtl
  if [ -n "$mtl" ] && [ -f "$models/OBJ/$mtl" ]; then { printf '\n#MTL\n'; cat "$models/OBJ/$mtl"; } >> "$out"; fi
done
# glTF uris resolve in BoxTextured's folder: its .bin and PNG can be reached, nothing else.
GLSERVE_FUZZ_MODEL_DIR="$models/glTF2/BoxTextured-glTF" start fuzz_gltf tests/fuzz/corpus/gltf "$seeds/gltf"
start fuzz_obj tests/fuzz/corpus/obj "$seeds/obj"
mkdir -p "$seeds/stl" && find "$models/STL" -maxdepth 1 -type f -size -200k -exec cp {} "$seeds/stl/" \;
start fuzz_stl tests/fuzz/corpus/stl "$seeds/stl"
mkdir -p "$seeds/ply" && find "$models/PLY" -maxdepth 1 -type f -size -200k -exec cp {} "$seeds/ply/" \;
start fuzz_ply tests/fuzz/corpus/ply "$seeds/ply"
mkdir -p "$seeds/3ds" && find "$models/3DS" /usr/share/glmark2/models -maxdepth 1 -type f -iname '*.3ds' -size -200k -exec cp {} "$seeds/3ds/" \;
start fuzz_3ds tests/fuzz/corpus/3ds "$seeds/3ds"
# Baked files of small samples, written by this build's own bake (they hold no third-party bytes once mutated).
mkdir -p "$seeds/baked" "$seeds/baked-parts"
for f in "$models/glTF2/BoxTextured-glTF-Binary/BoxTextured.glb" "$models/OBJ/box.obj" "$models/PLY/cube_binary.ply" \
         /usr/share/glmark2/models/cube.3ds "$models/STL/Spider_binary.stl"; do
  [ -f "$f" ] || continue
  rm -rf "$seeds/baked-parts"/* && cp "$f" "$seeds/baked-parts/"
  build/asan/glserve bake --parts "$seeds/baked-parts" --main "$(basename "$f")" --out "$seeds/baked/$(basename "$f").bake" >/dev/null 2>&1 || true
done
# A sphere of 4,500 triangles, whose coarser levels are large enough for clusters of their own (the samples' are not).
rm -rf "$seeds/baked-parts"/* && python3 bench/sphere_obj.py 4500 "$seeds/baked-parts/sphere.obj" >/dev/null
build/asan/glserve bake --parts "$seeds/baked-parts" --main sphere.obj --out "$seeds/baked/sphere.bake" >/dev/null 2>&1 || true
start fuzz_baked tests/fuzz/corpus/baked "$seeds/baked"
finish
# Every committed regression input must still pass.
for target in fuzz_request fuzz_wire fuzz_mesh fuzz_png fuzz_fast_png fuzz_gltf fuzz_obj fuzz_stl fuzz_ply fuzz_3ds fuzz_baked; do
  dir="tests/fuzz/regressions/$target"
  [ -d "$dir" ] && [ -n "$(ls -A "$dir")" ] && { "build/asan/tests/fuzz/$target" "$dir"/* >/dev/null 2>&1 || { echo "fuzz: regression in $dir" >&2; status=1; }; }
done
exit "$status"
