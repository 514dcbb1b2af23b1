#!/usr/bin/env bash
# Runs ./test on a fresh machine: a minimal Debian 12 root (debootstrap
# --variant=minbase bookworm), a clean clone of the committed HEAD in it, and
# ./test run there by chroot as root with an empty environment, as CI does.
# What a fresh machine lacks (a package scripts/setup.sh forgot, a Node too
# old for the pinned playwright-core) fails here instead of on CI.
set -euo pipefail

usage() {
  cat <<'EOF'
Usage: scripts/fresh-machine-test.sh [OPTIONS] [-- ARGS FOR ./test]

Bootstraps a minimal Debian 12 (bookworm, debootstrap --variant=minbase) root,
clones the repository's committed HEAD into /root/glserve there, mounts /proc,
/sys, /dev (with /dev/pts and /dev/shm) and runs
  chroot ROOT env -i HOME=/root PATH=/usr/sbin:/usr/bin:/sbin:/bin TERM=dumb ./test ARGS
as root. Exits with ./test's status. The mounts are undone on exit, failure
included. Needs root (debootstrap, mount, chroot) and the Debian mirror.

Options:
  --root DIR      where the root goes (default /var/tmp/glserve-fresh/root);
                  it is deleted and made again on each run
  --cache FILE    tarball of the bare bootstrapped root (default
                  /var/tmp/glserve-fresh/bookworm-minbase.tar.gz): unpacked
                  when present, written after a debootstrap when not
  --no-cache      debootstrap anew (and rewrite the cache)
  --mirror URL    Debian mirror (default: the host's bookworm mirror from
                  /etc/apt/sources.list[.d], else http://deb.debian.org/debian)
  --env NAME=VAL  add a variable to the clean environment (repeatable); the
                  host's GLSERVE_* variables and proxy variables pass through
  --clean         delete the root after the run (default: kept to inspect)
  -h, --help      this text

Examples:
  GLSERVE_TEST_QUICK=1 scripts/fresh-machine-test.sh    # release suites only, ~30 min on 2 cores
  scripts/fresh-machine-test.sh                         # everything ./test does (ASan, fuzzing too)
  scripts/fresh-machine-test.sh -- -R browser           # ctest arguments for step 1
EOF
}

say() { echo "fresh-machine: $*" >&2; }
die() { echo "fresh-machine: error: $*" >&2; exit 2; }

repo="$(cd "$(dirname "$0")/.." && pwd)"
base=/var/tmp/glserve-fresh
root="$base/root"
cache="$base/bookworm-minbase.tar.gz"
use_cache=1
mirror=""
clean=0
extra_env=()
while (($#)); do
  case "$1" in
    --root) root="${2:?--root needs a directory}"; shift 2 ;;
    --cache) cache="${2:?--cache needs a file}"; shift 2 ;;
    --no-cache) use_cache=0; shift ;;
    --mirror) mirror="${2:?--mirror needs a URL}"; shift 2 ;;
    --env) [[ "${2:-}" == [A-Za-z_]*=* ]] || die "--env needs NAME=VALUE"; extra_env+=("$2"); shift 2 ;;
    --clean) clean=1; shift ;;
    -h|--help) usage; exit 0 ;;
    --) shift; break ;;
    *) echo "fresh-machine: unknown argument $1 (see --help)" >&2; exit 2 ;;
  esac
done
test_args=("$@")

[ "$(id -u)" -eq 0 ] || die "must run as root (debootstrap, mount and chroot need it): sudo $0"
root="$(realpath -m "$root")"
case "$root" in /|/bin|/boot|/dev|/etc|/home|/lib|/lib64|/proc|/root|/run|/sbin|/sys|/tmp|/usr|/var|/var/tmp) die "refusing --root $root" ;; esac

for cmd in chroot mount umount tar git findmnt; do
  command -v "$cmd" >/dev/null || die "$cmd not found"
done
if ! command -v debootstrap >/dev/null; then
  say "installing debootstrap (apt-get)"
  DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends debootstrap >/dev/null \
    || die "cannot install debootstrap: apt-get install debootstrap"
fi

# The host's Debian mirror: the first bookworm URI that is not the security archive.
if [ -z "$mirror" ]; then
  mirror="$(cat /etc/apt/sources.list.d/*.sources 2>/dev/null | awk '
      /^URIs:/ { uri = $2 } /^Suites:/ { if ($0 ~ /bookworm([ \t]|$)/ && uri !~ /security/) { print uri; exit } }')"
  [ -n "$mirror" ] || mirror="$(cat /etc/apt/sources.list /etc/apt/sources.list.d/*.list 2>/dev/null | awk '
      $1 == "deb" && $0 ~ / bookworm / && $0 !~ /security/ { for (i = 2; i <= NF; i++) if ($i ~ /^[a-z]+:\/\//) { print $i; exit } }')"
  mirror="${mirror:-http://deb.debian.org/debian}"
fi
security="$(cat /etc/apt/sources.list.d/*.sources 2>/dev/null | awk '
    /^URIs:/ { uri = $2 } /^Suites:/ { if ($0 ~ /bookworm-security/) { print uri; exit } }')"
security="${security:-http://deb.debian.org/debian-security}"

mounted_under() { findmnt -rn -o TARGET | awk -v r="$1" 'index($0, r "/") == 1 || $0 == r'; }

mounts=()
cleanup() {
  local status=$? m i
  for ((i = ${#mounts[@]} - 1; i >= 0; i--)); do
    m="${mounts[i]}"
    umount -R "$m" 2>/dev/null || umount -R -l "$m" 2>/dev/null || say "warning: could not unmount $m"
  done
  if [ -n "$(mounted_under "$root")" ]; then
    say "warning: still mounted under $root:"; mounted_under "$root" >&2
  elif ((clean)) && [ -d "$root" ]; then
    say "removing $root"; rm -rf --one-file-system "$root"
  fi
  exit "$status"
}
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

# 1. A bare root: from the cache, or debootstrap (then cached).
if [ -e "$root" ]; then
  [ -z "$(mounted_under "$root")" ] || die "something is mounted under $root (a run still going?): $(mounted_under "$root" | tr '\n' ' ')"
  say "removing the previous root $root"
  rm -rf --one-file-system "$root"
fi
mkdir -p "$root"
start=$SECONDS
if ((use_cache)) && [ -f "$cache" ]; then
  say "unpacking the cached bare root $cache into $root"
  tar -xzpf "$cache" -C "$root" --numeric-owner
else
  say "debootstrap --variant=minbase bookworm $root $mirror (a few minutes)"
  log="$root.debootstrap.log"
  if ! debootstrap --variant=minbase bookworm "$root" "$mirror" >"$log" 2>&1; then
    tail -n 20 "$log" >&2
    die "debootstrap failed; its log: $log"
  fi
  mkdir -p "$(dirname "$cache")"
  say "caching the bare root as $cache"
  tar -czpf "$cache.tmp" -C "$root" --numeric-owner . && mv "$cache.tmp" "$cache"
fi
say "bare root ready in $((SECONDS - start)) s"

# 2. What the host's network needs: DNS, apt sources and proxy settings, extra CAs.
cp -L /etc/resolv.conf "$root/etc/resolv.conf"
cp -L /etc/hosts "$root/etc/hosts"
cat >"$root/etc/apt/sources.list" <<EOF
deb $mirror bookworm main
deb $mirror bookworm-updates main
deb $security bookworm-security main
EOF
say "apt sources: $mirror bookworm bookworm-updates, $security bookworm-security"
for f in /etc/apt/apt.conf /etc/apt/apt.conf.d/*; do
  [ -f "$f" ] || continue
  if grep -Eqi '^[^/#]*Acquire::([a-z]+::)?(Proxy|Check-Valid-Until|Check-Date)' "$f"; then
    say "copying the host's apt setting $f"
    mkdir -p "$root$(dirname "$f")" && cp "$f" "$root$f"
  fi
done
# Services must not start in a chroot.
printf '#!/bin/sh\nexit 101\n' >"$root/usr/sbin/policy-rc.d" && chmod +x "$root/usr/sbin/policy-rc.d"
env_vars=(HOME=/root PATH=/usr/sbin:/usr/bin:/sbin:/bin TERM=dumb)
if compgen -G "/usr/local/share/ca-certificates/*" >/dev/null; then
  # The host trusts extra CAs (a TLS-inspecting proxy): so must the fresh
  # machine. update-ca-certificates takes them in when setup.sh installs
  # ca-certificates; node reads its own store unless told.
  say "copying the host's extra CA certificates ($(ls /usr/local/share/ca-certificates | tr '\n' ' '))"
  mkdir -p "$root/usr/local/share/ca-certificates"
  cp -r /usr/local/share/ca-certificates/. "$root/usr/local/share/ca-certificates/"
  env_vars+=(NODE_EXTRA_CA_CERTS=/etc/ssl/certs/ca-certificates.crt)
fi
for v in http_proxy https_proxy no_proxy HTTP_PROXY HTTPS_PROXY NO_PROXY $(compgen -v GLSERVE_ || true); do
  [ -n "${!v:-}" ] && env_vars+=("$v=${!v}")
done
env_vars+=("${extra_env[@]}")

# 3. A clean clone of the committed HEAD (uncommitted changes do not travel).
head="$(git -C "$repo" rev-parse HEAD)"
if [ -n "$(git -C "$repo" status --porcelain --untracked-files=no)" ]; then
  say "warning: $repo has uncommitted changes; they are NOT tested (only HEAD $head is)"
fi
say "cloning $repo at $(git -C "$repo" log -1 --format='%h %s' | cut -c1-70) into /root/glserve"
git clone -q --no-checkout "$repo" "$root/root/glserve"
git -C "$root/root/glserve" -c advice.detachedHead=false checkout -q --detach "$head"

# 4. Mounts, undone by the trap.
mount -t proc proc "$root/proc"; mounts+=("$root/proc")
mount --rbind /sys "$root/sys"; mount --make-rslave "$root/sys"; mounts+=("$root/sys")
mount --rbind /dev "$root/dev"; mount --make-rslave "$root/dev"; mounts+=("$root/dev")
mountpoint -q "$root/dev/pts" || { mount --bind /dev/pts "$root/dev/pts"; mounts+=("$root/dev/pts"); }
say "mounted /proc, /sys, /dev (/dev/pts, /dev/shm) in $root"

# 5. ./test, as root, in a clean environment.
say "running: chroot $root env -i ${env_vars[*]} ./test ${test_args[*]:-}"
start=$SECONDS
set +e
chroot "$root" /usr/bin/env -i "${env_vars[@]}" /bin/bash -c 'cd /root/glserve && exec ./test "$@"' ./test "${test_args[@]}"
status=$?
set -e
took=$((SECONDS - start))
say "./test exited $status after $((took / 60)) min $((took % 60)) s (root: $root)"
exit "$status"
