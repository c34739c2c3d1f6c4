#!/usr/bin/env bash
# Build USER-RBC in one or more flavours.
#   scripts/build.sh system      against Debian's LAMMPS 29Sep2021: build/lmp_rbc, build/rbcplugin.so, tests
#   scripts/build.sh 29Sep2021   in-tree: LAMMPS 29Sep2021 from source with USER-RBC + MOLECULE PLUGIN DPD-SMOOTH SPH DPD-BASIC RIGID EXTRA-FIX
#   scripts/build.sh 4Feb2025    the same against LAMMPS 4Feb2025 (Debian trixie source)
#   scripts/build.sh all         all three
# In-tree builds live in $RBC_CACHE/build/intree-<version> (default ~/.cache/user-rbc), outside the clone,
# so later runs only recompile what changed.  Prints the build directory of each flavour.
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
CACHE=${RBC_CACHE:-$HOME/.cache/user-rbc}
JOBS=${RBC_JOBS:-$(nproc)}
die() { echo "build.sh: ERROR: $*" >&2; exit 1; }

gen=()
command -v ninja >/dev/null && gen=(-G Ninja)
launcher=()
if command -v ccache >/dev/null; then
  export CCACHE_DIR=${CCACHE_DIR:-$CACHE/ccache}
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
fi

build_dir() {
  case $1 in
    system) echo "$ROOT/build" ;;
    29Sep2021|4Feb2025) echo "$CACHE/build/intree-$1" ;;
    *) die "unknown flavour '$1' (system, 29Sep2021, 4Feb2025, all)" ;;
  esac
}

build_one() {
  local flavour=$1 dir; dir=$(build_dir "$flavour")
  local opts=()
  if [ "$flavour" = system ]; then
    [ -f "$CACHE/src/lammps-29Sep2021/src/lammps.h" ] || die "LAMMPS 29Sep2021 headers missing in $CACHE/src: run scripts/setup.sh"
    opts=(-DRBC_LAMMPS=system -DRBC_LAMMPS_SOURCE="$CACHE/src/lammps-29Sep2021")
  else
    [ -f "$CACHE/src/lammps-$flavour/src/lammps.h" ] || die "LAMMPS $flavour source missing in $CACHE/src: run scripts/setup.sh"
    opts=(-DRBC_LAMMPS=source -DRBC_LAMMPS_SOURCE="$CACHE/src/lammps-$flavour")
  fi
  echo "build.sh: [$flavour] configuring in $dir" >&2
  mkdir -p "$(dirname "$dir")"   # a fresh machine has no cache directory yet
  local t0=$SECONDS
  if [ -f "$dir/CMakeCache.txt" ] && ! grep -q "CMAKE_HOME_DIRECTORY:INTERNAL=$ROOT\$" "$dir/CMakeCache.txt"; then
    rm -f "$dir/CMakeCache.txt"   # a cache from another clone: reconfigure, keep the objects
  fi
  cmake -S "$ROOT" -B "$dir" "${gen[@]}" "${launcher[@]}" -DCMAKE_BUILD_TYPE=RelWithDebInfo "${opts[@]}" ${RBC_CMAKE_ARGS:-} >"$dir.configure.log" 2>&1 \
    || { tail -30 "$dir.configure.log" >&2; die "[$flavour] cmake configure failed (log: $dir.configure.log)"; }
  echo "build.sh: [$flavour] building with $JOBS jobs (progress in $dir.build.log)" >&2
  cmake --build "$dir" -j "$JOBS" >"$dir.build.log" 2>&1 &
  local pid=$!
  while kill -0 $pid 2>/dev/null; do
    sleep 20
    kill -0 $pid 2>/dev/null && echo "build.sh: [$flavour] $(grep -oE '^\[[0-9]+/[0-9]+\]|^\[ *[0-9]+%\]' "$dir.build.log" | tail -1) $((SECONDS - t0)) s" >&2
  done
  wait $pid || { grep -B2 -A12 -m3 "error" "$dir.build.log" | head -60 >&2; die "[$flavour] build failed (log: $dir.build.log)"; }
  echo "build.sh: [$flavour] done in $((SECONDS - t0)) s" >&2
  echo "$dir"
}

[ $# -ge 1 ] || set -- system
for f in "$@"; do
  if [ "$f" = all ]; then for g in system 29Sep2021 4Feb2025; do build_one $g; done
  else build_one "$f"; fi
done
