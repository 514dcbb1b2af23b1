#!/usr/bin/env bash
# Shader mutation test: removes each guard of the shipped shaders in turn,
# rebuilds the GL tests against the mutated copy and runs them; fails if any
# mutant survives (every GL test still passes), or if a mutant's pattern is
# not found (the script would otherwise test nothing).
#   scripts/shader-mutants.sh            prints each mutant, the first test that killed it
#                                        (GLSERVE_MUTANT_FIRST's suites run first: HardCasesGLTest), and
#                                        "mutants: K killed, S survived"
# Builds in build/mutants (GLSERVE_MUTANT_BUILD), whose GLSERVE_SHADER_DIR points
# at a copy of shaders/: per mutant only embedded_shaders.h, shading_program.cpp
# and gl_tests rebuild.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
build=${GLSERVE_MUTANT_BUILD:-$root/build/mutants}
copy=$build/shaders-under-test
start=$SECONDS

# Each mutant: a name, the shader file, the exact text and its replacement
# (\n for newlines). One guard each: no normalize of a zero vector, no pow(0, 0), specular only where N.L > 0,
# the alpha test, white where there is no texture, a final clamp.
names=() files=() patterns=() replacements=()
mutant() { names+=("$1"); files+=("$2"); patterns+=("$3"); replacements+=("$4"); }
mutant "zero-vector fallback of safeNormalize" lighting.glsl \
  '    if (!(m > 0.0) || isinf(m)) return fallback;\n' ''
mutant "pow(0, 0) guard" lighting.glsl \
  '    if (shininess == 0.0) return 1.0;\n' ''
mutant "specular only where N.L > 0" lighting.glsl \
  '        vec3 r = reflect(-l, n);\n        color += u_lightSpecular * u_materialSpecular * specularWeight(dot(r, v), u_shininess);\n    }\n' \
  '    }\n    vec3 r = reflect(-l, n);\n    color += u_lightSpecular * u_materialSpecular * specularWeight(dot(r, v), u_shininess);\n'
mutant "zero-normal fallback to the face normal" phong.frag \
  '    n = safeNormalize(n, face);' '    n = safeNormalize(n, vec3(0.0, 0.0, 1.0));'
mutant "back-face flip" phong.frag \
  '    vec3 n = gl_FrontFacing ? normal : -normal;' '    vec3 n = normal;'
mutant "normal map decoded from [0, 1] to [-1, 1]" phong.frag \
  'texture(u_normalMap, v_normalCoord).xyz * 2.0 - 1.0' 'texture(u_normalMap, v_normalCoord).xyz'
mutant "normal map in model space, turned by the normal matrix (not its inverse)" phong.frag \
  'vec3 normal = u_normalMatrix * (texture' 'vec3 normal = transpose(u_normalMatrix) * (texture'
mutant "alpha test (Phong)" phong.frag \
  '    if (texel.a * u_baseAlpha < u_alphaCutoff) discard;' '    if (texel.a * u_baseAlpha < -u_alphaCutoff) discard;'
mutant "alpha test (Gouraud)" gouraud.frag \
  '    if (texel.a * u_baseAlpha < u_alphaCutoff) discard;' '    if (texel.a * u_baseAlpha < -u_alphaCutoff) discard;'
mutant "an untextured primitive is white, exactly 1 (Phong)" phong.frag \
  '    vec4 texel = vec4(1.0);\n' '    vec4 texel = vec4(0.999);\n'
mutant "an untextured primitive is white, exactly 1 (Gouraud)" gouraud.frag \
  '    vec4 texel = vec4(1.0);  // white' '    vec4 texel = vec4(0.999);  // white'
mutant "final clamp" phong.frag \
  '    o_color = vec4(clamp(lit, 0.0, 1.0), 1.0);' '    o_color = vec4(lit, 1.0);'

fresh_copy() {
  rm -rf "$copy"
  mkdir -p "$copy"
  cp shaders/* "$copy/"
}

# mutate FILE PATTERN REPLACEMENT: exactly one occurrence, or fail loudly.
mutate() {
  local path=$copy/$1 pattern replacement text rest count
  printf -v pattern '%b' "$2"
  printf -v replacement '%b' "$3"
  text=$(cat "$path"; printf x) && text=${text%x}  # keeps trailing newlines
  rest=${text//"$pattern"/}
  count=$(((${#text} - ${#rest}) / ${#pattern}))
  if ((count != 1)); then
    echo "shader-mutants.sh: the pattern occurs $count times in shaders/$1, not once; update the mutant: $2" >&2
    exit 1
  fi
  printf '%s' "${text/"$pattern"/"$replacement"}" >"$path"
}

# Builds gl_tests on the copy and runs it; sets `failed` to the failed tests (or
# the exit status). Extra arguments go to gl_tests: a mutant's run passes
# --gtest_fail_fast, as the first test that kills it is all it needs.
run_gl_tests() {
  nice cmake --build "$build" --target gl_tests >"$build/mutant-build.log" 2>&1 ||
    { echo "shader-mutants.sh: build failed, see $build/mutant-build.log" >&2; exit 1; }
  local out=$build/mutant-run.log status=0
  # GLSERVE_MUTANT_FILTER (a --gtest_filter) shows which tests a mutant needs.
  timeout 300 "$build/tests/gl_tests" --gtest_filter="${GLSERVE_MUTANT_FILTER:-*}" "$@" >"$out" 2>&1 || status=$?
  failed=$(grep -E '^\[  FAILED  \] [A-Za-z]' "$out" | sed -E 's/^\[  FAILED  \] ([^ ]+).*/\1/' | sort -u | paste -sd' ' || true)
  if ((status != 0)) && [ -z "$failed" ]; then failed="(gl_tests exited with status $status)"; fi
  return 0
}

echo "== shader mutants (build: $build)"
fresh_copy
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DGLSERVE_SHADER_DIR="$copy" \
  -DGLSERVE_BUILD_BENCH=OFF -DGLSERVE_BROWSER_TESTS=OFF >"$build.configure.log" 2>&1 ||
  { echo "shader-mutants.sh: configure failed, see $build.configure.log" >&2; exit 1; }

run_gl_tests
if [ -n "$failed" ]; then
  echo "shader-mutants.sh: the GL tests fail on the unmutated shaders: $failed" >&2
  exit 1
fi

killed=0 survived=0
first=${GLSERVE_MUTANT_FIRST:-HardCasesGLTest.*}
for i in "${!names[@]}"; do
  name=${names[i]} file=${files[i]}
  fresh_copy
  mutate "$file" "${patterns[i]}" "${replacements[i]}"
  if [ -n "${GLSERVE_MUTANT_FILTER:-}" ]; then
    run_gl_tests --gtest_fail_fast  # only the tests asked for: does this subset kill every mutant?
  else
    # The hard cases first (they kill every mutant today), the rest only if they did not.
    GLSERVE_MUTANT_FILTER="$first" run_gl_tests --gtest_fail_fast
    [ -n "$failed" ] || GLSERVE_MUTANT_FILTER="-$first" run_gl_tests --gtest_fail_fast
  fi
  if [ -n "$failed" ]; then
    killed=$((killed + 1))
    echo "mutant '$name' ($file): killed by $failed"
  else
    survived=$((survived + 1))
    echo "mutant '$name' ($file): SURVIVED, every GL test run passed"
  fi
done
fresh_copy  # leave the build on the real shaders
echo "mutants: $killed killed, $survived survived ($((SECONDS - start)) s)"
((survived == 0))
