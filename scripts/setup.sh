#!/usr/bin/env bash
# Installs what glserve needs from Debian (apt-get when root, else prints the
# one line to run), then configures and builds a CMake preset.
# Usage: scripts/setup.sh [--preset NAME] [--build-preset NAME] [--with-browser] [--with-fuzzers]
# (--build-preset: what to build of the configured tree, the `fuzz` build preset
# builds only the fuzz targets of build/asan; default the configure preset's name)
set -euo pipefail
cd "$(dirname "$0")/.."

preset=release
build_preset=
browser=0
fuzzers=0
while (($#)); do
  case "$1" in
    --preset) preset="$2"; shift 2 ;;
    --build-preset) build_preset="$2"; shift 2 ;;
    --with-browser) browser=1; shift ;;
    --with-fuzzers) fuzzers=1; shift ;;
    *) echo "setup.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done

# The one package list (scripts/packages.txt): what this tree needs to build
# and test, by role; the Containerfile's runtime stage takes its runtime role.
roles() { awk -v want=" $* " '!/^#/ && NF >= 2 && index(want, " " $2 " ") { print $1 }' scripts/packages.txt; }
mapfile -t packages < <(roles build runtime test)
if ((browser)); then
  mapfile -t -O "${#packages[@]}" packages < <(roles browser)
  command -v node >/dev/null 2>&1 || packages+=(nodejs)
  command -v npm >/dev/null 2>&1 || packages+=(npm)
fi

# The asan preset builds with clang 14 (its tree holds the fuzz targets too).
[ "$preset" = asan ] && fuzzers=1
((fuzzers)) && mapfile -t -O "${#packages[@]}" packages < <(roles fuzz)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  if [ "$(id -u)" -eq 0 ]; then
    echo "setup: installing ${missing[*]}"
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -q || echo "setup: apt-get update failed; trying the install with the lists we have" >&2
    apt-get install -y -q --no-install-recommends "${missing[@]}"
  else
    echo "setup: missing Debian packages. Run, then try again:" >&2
    echo "  sudo apt-get install -y ${missing[*]}" >&2
    exit 1
  fi
fi

if ((browser)); then
  # playwright-core is pinned (tests/browser/package-lock.json, the same in
  # bench/peer) to a version whose `engines` accept Debian 12's nodejs (18.x).
  # Check node against the pin before npm or the test fails obscurely.
  read -r pw_version pw_node < <(node -e '
    const p = require("./tests/browser/package-lock.json").packages["node_modules/playwright-core"];
    console.log(p.version, (p.engines && p.engines.node) || "");')
  node_version="$(node --version)"; node_version="${node_version#v}"
  case "$pw_node" in
    ">="[0-9]*)
      need="${pw_node#>=}"
      if [ "$(printf '%s\n%s\n' "$need" "$node_version" | sort -V | head -n1)" != "$need" ]; then
        echo "setup: node $node_version is too old for playwright-core $pw_version (needs $pw_node): apt-get install nodejs from Debian 12 or newer" >&2
        exit 1
      fi ;;
    *) echo "setup: warning: cannot check node $node_version against playwright-core $pw_version's engines \"$pw_node\"" >&2 ;;
  esac
  installed="$(node -p 'require("./tests/browser/node_modules/playwright-core/package.json").version' 2>/dev/null || true)"
  if [ "$installed" != "$pw_version" ]; then
    echo "setup: installing playwright-core $pw_version for the browser tests (npm ci${installed:+, replacing $installed})"
    (cd tests/browser && npm ci --no-audit --no-fund --loglevel=error)
  fi
  # npm packages pinned in DIR's package-lock.json, installed (npm ci) unless those versions are there.
  npm_pinned() {  # DIR WHAT PACKAGE...
    local dir="$1" what="$2"; shift 2
    local pinned installed
    pinned="$(cd "$dir" && node -p 'const l = require("./package-lock.json").packages;
      process.argv.slice(1).map(p => l["node_modules/" + p].version).join(" ")' "$@")"
    installed="$(cd "$dir" && node -p 'process.argv.slice(1).map(p =>
      require("./node_modules/" + p + "/package.json").version).join(" ")' "$@" 2>/dev/null || true)"
    if [ "$installed" != "$pinned" ]; then
      echo "setup: installing $* ($pinned) for $what (npm ci${installed:+, replacing $installed})"
      (cd "$dir" && npm ci --no-audit --no-fund --loglevel=error)
    fi
  }
  # The contract's tools: @redocly/cli lints docs/openapi.yaml, @stoplight/prism-cli
  # validates the server's answers against it.
  npm_pinned tests/contract "the contract's tests" @redocly/cli @stoplight/prism-cli
  # The Kubernetes schemas the manifests of deploy/kubernetes/ are checked against.
  npm_pinned tests/deploy "the deployment's tests" kubernetes-models yaml
  # gltfpack writes the quantized and meshopt-compressed glTF copies ModelReferenceGLTest draws.
  npm_pinned tests/gltfpack "the packed glTF copies" gltfpack
fi

cmake --preset "$preset" >/dev/null
cmake --build --preset "${build_preset:-$preset}"
