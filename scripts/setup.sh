#!/usr/bin/env bash
# USER-RBC set-up: install Debian packages and fetch the LAMMPS sources of the
# versions the package is built against.  Idempotent; only Debian's archive is used.
#
#   scripts/setup.sh            # packages + LAMMPS 29Sep2021 (bookworm) + 4Feb2025 (trixie) sources
#   RBC_CACHE=/path scripts/setup.sh
#
# Sources are unpacked under $RBC_CACHE (default ~/.cache/user-rbc), outside the clone.
set -euo pipefail

CACHE=${RBC_CACHE:-$HOME/.cache/user-rbc}
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"

die() { echo "setup.sh: ERROR: $*" >&2; exit 1; }
say() { echo "setup.sh: $*"; }

command -v apt-get >/dev/null || die "apt-get not found: USER-RBC set-up needs a Debian 12 (bookworm) system"
. /etc/os-release
[ "${VERSION_CODENAME:-}" = bookworm ] || say "warning: tested on Debian bookworm, this is ${PRETTY_NAME:-unknown}"

PKGS=(build-essential cmake ninja-build pkg-config git dpkg-dev
      lammps liblammps-dev openmpi-bin libopenmpi-dev
      libeigen3-dev libfftw3-dev libgtest-dev libgmock-dev librandom123-dev
      python3-numpy python3-scipy python3-matplotlib python3-skimage python3-pytest python3-pil
      python3-venv python3-setuptools python3-wheel
      ffmpeg valgrind ccache libpng-dev libjpeg-dev zlib1g-dev)

# --- deb-src entries, derived from the system's own apt sources (no host written here) ---
SRCFILE=/etc/apt/sources.list.d/user-rbc-src.sources
derive_src() {
  local main=/etc/apt/sources.list.d/debian.sources
  if [ -f "$main" ]; then
    # first stanza whose Suites line lists the release itself (not -security)
    local uri
    uri=$(awk '/^URIs:/{u=$2} /^Suites:/{ if ($0 ~ /(^| )bookworm( |$)/ && u!="") {print u; exit} }' "$main")
    [ -n "$uri" ] || die "cannot find the bookworm URI in $main"
  elif [ -f /etc/apt/sources.list ]; then
    uri=$(awk '$1=="deb" && $3=="bookworm"{print $2; exit}' /etc/apt/sources.list)
    [ -n "$uri" ] || die "cannot find a 'deb ... bookworm' line in /etc/apt/sources.list"
  else
    die "no apt sources found (/etc/apt/sources.list.d/debian.sources or /etc/apt/sources.list)"
  fi
  local tmp; tmp=$(mktemp)
  cat >"$tmp" <<SRC
# written by USER-RBC scripts/setup.sh: source packages only, same mirror as the system
Types: deb-src
URIs: $uri
Suites: bookworm trixie
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg
SRC
  if ! cmp -s "$tmp" "$SRCFILE" 2>/dev/null; then
    $SUDO cp "$tmp" "$SRCFILE"; NEED_UPDATE=1
  fi
  rm -f "$tmp"
}

NEED_UPDATE=0
derive_src
missing=()
for p in "${PKGS[@]}"; do dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p"); done
stamp=/var/lib/apt/periodic/user-rbc-update
if [ "$NEED_UPDATE" = 1 ] || [ ${#missing[@]} -gt 0 ] || ! ls /var/lib/apt/lists/*trixie*Sources* >/dev/null 2>&1; then
  say "apt-get update"
  $SUDO apt-get update -q >/dev/null || die "apt-get update failed (is Debian's archive reachable?)"
fi
if [ ${#missing[@]} -gt 0 ]; then
  say "installing: ${missing[*]}"
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}" >/dev/null \
    || die "apt-get install failed for: ${missing[*]}"
fi
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || die "package $p is still missing after install"
done

# --- LAMMPS sources ---------------------------------------------------------------------
mkdir -p "$CACHE/src"
fetch_src() { # $1 = tag (29Sep2021|4Feb2025), $2 = apt source spec
  local tag=$1 spec=$2 dest="$CACHE/src/lammps-$1"
  if [ -f "$dest/src/lammps.h" ]; then say "LAMMPS $tag source present: $dest"; return; fi
  local work; work=$(mktemp -d "$CACHE/src/fetch.XXXX")
  say "fetching LAMMPS $tag source ($spec) with apt-get source"
  if (cd "$work" && apt-get source -q --download-only "$spec" >/dev/null 2>&1); then
    (cd "$work" && dpkg-source --no-check -x ./*.dsc unpacked >/dev/null) || die "dpkg-source could not unpack $spec"
  else
    # some mirrors lack the .dsc of a superseded revision but keep the upstream tarball
    say "full source package of $spec unavailable, taking its upstream tarball (--tar-only)"
    (cd "$work" && apt-get source -q --tar-only --download-only "$spec" >/dev/null 2>&1) \
      || die "apt-get source $spec failed (is deb-src for its release reachable?)"
    mkdir "$work/unpacked"
    tar -xf "$work"/*.orig.tar.* -C "$work/unpacked" --strip-components=1 || die "cannot unpack the $spec tarball"
  fi
  [ -f "$work/unpacked/src/lammps.h" ] || die "unpacked $spec has no src/lammps.h"
  local v; v=$(sed -n 's/.*LAMMPS_VERSION "\(.*\)".*/\1/p' "$work/unpacked/src/version.h" | tr -d ' ')
  [ "$v" = "$tag" ] || die "$spec unpacked LAMMPS version '$v', expected $tag"
  rm -rf "$dest"; mv "$work/unpacked" "$dest"; rm -rf "$work"
  say "LAMMPS $tag source in $dest"
}
inst=$(dpkg-query -W -f='${Version}' liblammps-dev)
fetch_src 29Sep2021 "lammps=${inst%+b[0-9]*}"   # source version = binary version without binNMU suffix
if [ "${RBC_SKIP_TRIXIE:-0}" != 1 ]; then
  tv=$(apt-cache showsrc lammps | awk '/^Version:/{print $2}' | grep '^2025' | sort -V | tail -1)
  [ -n "$tv" ] || die "no LAMMPS 2025 source package in the trixie deb-src index"
  fetch_src 4Feb2025 "lammps=$tv"
fi

say "ok: packages installed, sources in $CACHE/src"
