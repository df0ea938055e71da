#!/usr/bin/env bash
# Pre-release check: the README's two commands on a fresh minimal Debian 12.
# Builds a bookworm root with debootstrap (--variant=minbase, what a container
# image starts from), puts a clean clone of the commit under test in it
# (`git clone`, never the work tree: uncommitted files cannot help), and runs
# `bash scripts/main.sh` and `bash scripts/test.sh` there as root via chroot,
# with an empty environment. Prints each command's exit status; exits 0 only
# if every one exited 0. docs/release.md says when to run it and what it costs.
#   scripts/fresh-root-check.sh [--root DIR] [--rev REV] [--reuse] [--keep] [--ccache DIR] [--path P]
#                               [--mirror URL] [main] [test]
#     main, test  the commands to run, in this order (default: both, README order)
#     --root DIR  where the roots and logs go (default /var/tmp/imbrt-fresh-root);
#                 DIR/base, the debootstrap result, is made once and kept: each
#                 run starts from a fresh copy of it (DIR/work), so every run
#                 still sees a machine on which nothing was installed yet
#     --rev REV   the commit to check (default HEAD of this repository)
#     --reuse     keep DIR/work from the last run (packages, build): faster while
#                 fixing something, but no longer a fresh machine
#     --keep      leave DIR/work in place after the run (default: removed)
#     --ccache DIR  compile through ccache with the cache DIR of this machine
#                 (bind-mounted; CCACHE_BASEDIR is the checkout's parent, so
#                 a cache filled by builds there hits): runs scripts/setup.sh
#                 alone first, on the fresh root, then installs ccache (the one
#                 package setup.sh does not), then the commands, with this
#                 machine's LANG. Much faster on a machine that has built the
#                 commit; what is installed is the same
#     --path P    the checkout's absolute path in the root (default /work/imbrt);
#                 with --ccache, the path of this machine's checkout whose build
#                 filled the cache (test sources hold absolute paths)
#     --mirror URL  the Debian archive (default: the one this machine's apt uses)
# Needs root, debootstrap and git on this machine, and the Debian archive.
set -euo pipefail
# Every mount below is made in a mount namespace of its own, private: none can
# reach this machine's tree (not even through shared propagation), and all go
# when the script's last process does, however it ends.
if [ -z "${IMBRT_FRESH_ROOT_NAMESPACE:-}" ] && [ "$(id -u)" -eq 0 ] && command -v unshare >/dev/null; then
  IMBRT_FRESH_ROOT_NAMESPACE=1 exec unshare --mount --propagation private bash "$0" "$@"
fi
repo=$(cd "$(dirname "$0")/.." && pwd)
dir=/var/tmp/imbrt-fresh-root rev=HEAD reuse=0 keep=0 mirror='' ccache='' path=/work/imbrt commands=()
usage() { sed -n '2,/^set -euo/p' "$0" | sed '$d; s/^# \{0,1\}//' >&2; exit 2; }
while [ $# -gt 0 ]; do
  case "$1" in
    --root) dir=${2:?--root needs a folder}; shift ;;
    --rev) rev=${2:?--rev needs a commit}; shift ;;
    --mirror) mirror=${2:?--mirror needs a URL}; shift ;;
    --path) path=${2:?--path needs an absolute path}; shift ;;
    --ccache) ccache=$(cd "${2:?--ccache needs a folder}" && pwd) || exit 2; shift ;;
    --reuse) reuse=1 ;;
    --keep) keep=1 ;;
    main | test) commands+=("$1") ;;
    -h | --help) usage ;;
    *) echo "fresh-root-check: unknown argument '$1'" >&2; usage ;;
  esac
  shift
done
[ ${#commands[@]} -gt 0 ] || commands=(main test)
case "$path" in /?*) ;; *) echo "fresh-root-check: --path must be absolute, not '$path'" >&2; exit 2 ;; esac
[ "$(id -u)" -eq 0 ] || { echo "fresh-root-check: needs root (debootstrap, chroot, mounts)" >&2; exit 2; }
for tool in debootstrap git chroot mount; do
  command -v "$tool" >/dev/null || { echo "fresh-root-check: $tool is missing (apt-get install $tool)" >&2; exit 2; }
done
commit=$(git -C "$repo" rev-parse --verify "$rev^{commit}") ||
  { echo "fresh-root-check: '$rev' is not a commit of $repo" >&2; exit 2; }

# debian_uri SUITE: the first archive URI this machine's apt lists for SUITE
# (one-line sources.list or deb822 .sources), e.g. http://deb.debian.org/debian.
debian_uri() {
  local suite=$1 f
  for f in /etc/apt/sources.list /etc/apt/sources.list.d/*.list /etc/apt/sources.list.d/*.sources; do
    [ -f "$f" ] || continue
    awk -v s="$suite" '
      /^[ \t]*#/ { next }
      $1 == "deb" { i = 2; if ($2 ~ /^\[/) while (i <= NF && $i !~ /\]$/) i++; if ($2 ~ /^\[/) i++
                    if ($(i + 1) == s) { print $i; exit } next }
      /^URIs:/ { uri = $2 } /^Suites:/ { for (j = 2; j <= NF; j++) if ($j == s) found = 1 }
      /^[ \t]*$/ { if (found && uri != "") { print uri; exit } uri = ""; found = 0 }
      END { if (found && uri != "") print uri }' "$f" | head -n 1
  done | head -n 1
}
[ -n "$mirror" ] || mirror=$(debian_uri bookworm)
[ -n "$mirror" ] || { echo "fresh-root-check: no bookworm archive in /etc/apt; give --mirror URL" >&2; exit 2; }
security=$(debian_uri bookworm-security)

base=$dir/base work=$dir/work logs=$dir/logs
mkdir -p "$dir" "$logs"
if [ ! -e "$base/.imbrt-base-complete" ]; then
  echo "== debootstrap bookworm (minbase) from $mirror into $base"
  rm -rf "$base"
  debootstrap --variant=minbase bookworm "$base" "$mirror" >"$logs/debootstrap.log" 2>&1 ||
    { tail -n 20 "$logs/debootstrap.log" >&2; echo "fresh-root-check: debootstrap failed ($logs/debootstrap.log)" >&2; exit 1; }
  touch "$base/.imbrt-base-complete"
fi

# remove_work: rm -rf of the work root, never while anything is mounted in it
# (a bind mount is on the same file system: --one-file-system would not stop rm).
remove_work() {
  [ -d "$work" ] || return 0
  if awk -v w="$work/" 'index($2, w) == 1 { found = 1 } END { exit !found }' /proc/mounts; then
    echo "fresh-root-check: something is still mounted under $work; not removing it" >&2
    return 1
  fi
  rm -rf --one-file-system "$work"
}

mounted=()
cleanup() {
  local m pid
  # Whatever still runs inside the root was started by the commands above (a QEMU, a build).
  for pid in $(ls /proc | grep -E '^[0-9]+$'); do
    [ "$(readlink "/proc/$pid/root" 2>/dev/null)" = "$work" ] || continue
    echo "fresh-root-check: stopping process $pid left in the root" >&2
    kill -9 "$pid" 2>/dev/null || true
  done
  for ((m = ${#mounted[@]} - 1; m >= 0; m--)); do
    umount "${mounted[m]}" 2>/dev/null || umount -l "${mounted[m]}" || true
  done
  mounted=()
  if [ $keep = 0 ]; then remove_work || true; fi
}
trap cleanup EXIT
trap 'exit 130' INT TERM

if [ $reuse = 0 ] || [ ! -e "$work/.imbrt-base-complete" ]; then
  echo "== a fresh copy of the base root: $work"
  remove_work
  cp -a "$base" "$work"
fi
{
  echo "deb $mirror bookworm main"
  echo "deb $mirror bookworm-updates main"
  [ -z "$security" ] || echo "deb $security bookworm-security main"
} >"$work/etc/apt/sources.list"
cp -L /etc/resolv.conf "$work/etc/resolv.conf"
# No package's service may start: the root shares this machine's processes and ports.
printf '#!/bin/sh\nexit 101\n' >"$work/usr/sbin/policy-rc.d"
chmod 755 "$work/usr/sbin/policy-rc.d"

mount_in() {  # mount_in TARGET MOUNT-ARGS...
  mkdir -p "$work/$1"
  mount "${@:2}" "$work/$1"
  mounted+=("$work/$1")
}
mount_in proc -t proc proc
mount_in sys -t sysfs sysfs
mount_in dev --bind /dev
mount_in dev/pts --bind /dev/pts
mount_in dev/shm -t tmpfs tmpfs
mount_in tmp -t tmpfs tmpfs
[ -z "$ccache" ] || mount_in ccache --bind "$ccache"

checkout=$work$path
if [ ! -d "$checkout/.git" ]; then
  git clone --quiet --no-hardlinks "$repo" "$checkout"
elif ! git -C "$checkout" cat-file -e "$commit^{commit}" 2>/dev/null; then  # --reuse, a newer commit
  git -C "$checkout" fetch --quiet "$repo" "+refs/heads/*:refs/remotes/origin/*"
fi
git -C "$checkout" checkout --quiet --detach "$commit"
git -C "$checkout" clean -q -fdx -e build/ -e runs/  # --reuse keeps the build, nothing else
echo "== commit $(git -C "$checkout" log -1 --format='%h %s' | cut -c 1-100)"

environment=(HOME=/root PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin)
if [ -n "$ccache" ]; then
  # ccache hashes LANG into every key: this machine's, or no object would hit.
  environment+=(CMAKE_CXX_COMPILER_LAUNCHER=ccache CMAKE_C_COMPILER_LAUNCHER=ccache CCACHE_DIR=/ccache
                "CCACHE_BASEDIR=$(dirname "$path")" CCACHE_NOHASHDIR=1 ${LANG:+LANG=$LANG})
fi
rows=() failed=0
# run_in_root NAME SCRIPT: bash scripts/SCRIPT.sh in the root's checkout, as root, in an empty environment.
run_in_root() {
  local name=$1 log=$logs/$1.log start rc=0
  echo "== [$(date +%H:%M:%S)] bash scripts/$2.sh in the fresh root (log $log)"
  start=$(date +%s)
  chroot "$work" /usr/bin/env -i "${environment[@]}" \
    /bin/bash -c 'cd "$1" && exec bash "scripts/$2.sh"' bash "$path" "$2" >"$log" 2>&1 || rc=$?
  rows+=("$(printf '%-32s exit %3d  %5d s' "bash scripts/$2.sh" "$rc" "$(($(date +%s) - start))")")
  if [ $rc != 0 ]; then
    failed=1
    echo "-- bash scripts/$2.sh exited $rc; its last lines:"
    tail -n 30 "$log"
  fi
  return $rc
}
if [ -n "$ccache" ]; then
  if run_in_root setup setup; then
    chroot "$work" /usr/bin/env -i "${environment[@]}" DEBIAN_FRONTEND=noninteractive \
      apt-get install -y -qq --no-install-recommends ccache >"$logs/ccache-install.log" 2>&1 ||
      { echo "fresh-root-check: cannot install ccache in the root ($logs/ccache-install.log)" >&2; exit 1; }
  fi
fi
for name in "${commands[@]}"; do
  [ $failed = 0 ] || [ -z "$ccache" ] || break  # setup.sh failed: nothing below can pass
  run_in_root "$name" "$name" || true
done
echo
echo "Fresh Debian 12 (minbase) root, commit ${commit:0:12}:"
printf '  %s\n' "${rows[@]}"
exit $failed
