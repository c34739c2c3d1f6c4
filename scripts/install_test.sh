#!/usr/bin/env bash
# Install checks (issue 21): USER-RBC installed into a clean prefix, as a plugin of a stock LAMMPS 4Feb2025,
# as a pip package and as a .deb.  One progress line per step; exit code non-zero at the first failure.
#   1 set-up            scripts/setup.sh (Debian packages, LAMMPS sources)
#   2 stock LAMMPS      LAMMPS 4Feb2025 with PLUGIN + MOLECULE only (no USER-RBC), built from source and installed
#                       into a prefix ($RBC_STOCK_LAMMPS, default $RBC_CACHE/build/stock-4Feb2025; kept between runs)
#   3 prefix            scripts/build.sh system, cmake --install into a clean prefix; the prefix must not refer to
#                       the checkout or the build tree, which are hidden (unshare -m + tmpfs) while steps 4 and 6 run
#   4 installed         lmp_rbc -h, the installed single-cell deck with -var rbc_root <prefix>/share/user-rbc,
#                       the installed userrbc --help
#   5 plugin build      USER-RBC against the stock LAMMPS (CMAKE_PREFIX_PATH + RBC_LAMMPS_SOURCE), installed
#   6 plugin path       stock lmp + LAMMPS_PLUGIN_PATH=<prefix>/lib/lammps/plugins: plugin list shows every style,
#                       the single-cell deck passes; without LAMMPS_PLUGIN_PATH the deck must fail
#   7 pip               pip install ./python into a --system-site-packages venv (offline), userrbc --help, pytest
#                       of tests/python from outside the tree against the installed copy
#   8 deb               cpack -G DEB, apt-get install ./user-rbc_*.deb, lmp_rbc -h, single-cell deck, userrbc
#                       --help, apt-get purge
# The checkout must be unchanged at the end (git status).  Work files in $RBC_INSTALL_WORK (default
# $RBC_CACHE/build/install-test).
set -uo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
CACHE=${RBC_CACHE:-$HOME/.cache/user-rbc}
WORK=${RBC_INSTALL_WORK:-$CACHE/build/install-test}
STOCK=${RBC_STOCK_LAMMPS:-$CACHE/build/stock-4Feb2025}
JOBS=${RBC_JOBS:-$(nproc)}
NSTEPS=${RBC_INSTALL_NSTEPS:-1000}
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1 OMPI_MCA_mpi_yield_when_idle=1
unset LAMMPS_PLUGIN_PATH USER_RBC_ROOT PYTHONPATH
SUDO=""; [ "$(id -u)" -eq 0 ] || SUDO="sudo"
T0=$SECONDS; TS=$SECONDS; STEP=""
step() { [ -n "$STEP" ] && echo "install_test.sh: [$STEP] ok ($((SECONDS - TS)) s)"; STEP=$1; TS=$SECONDS; echo "install_test.sh: [$STEP] $2"; }
fail() { echo "install_test.sh: [$STEP] FAILED: $*" >&2; exit 1; }
gen=(); command -v ninja >/dev/null && gen=(-G Ninja)
launcher=()
if command -v ccache >/dev/null; then
  export CCACHE_DIR=${CCACHE_DIR:-$CACHE/ccache}
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
fi
# build in the background with a progress line every 30 s: $1 = log, rest = command
build_logged() {
  local log=$1; shift
  "$@" >"$log" 2>&1 &
  local pid=$! t=$SECONDS next=$((SECONDS + 30))
  while kill -0 $pid 2>/dev/null; do
    sleep 5
    if [ $SECONDS -ge $next ] && kill -0 $pid 2>/dev/null; then
      echo "install_test.sh: [$STEP] $(grep -oE '^\[[0-9]+/[0-9]+\]' "$log" | tail -1) $((SECONDS - t)) s"; next=$((SECONDS + 30))
    fi
  done
  wait $pid || { grep -B2 -A10 -m3 -E "error|Error" "$log" | head -40 >&2; return 1; }
}
# USER-RBC styles as category:name, from the package headers (as the top-level CMakeLists.txt does)
STYLES=$(sed -nE 's/^(Pair|Bond|Angle|Dihedral|Improper|Fix|Compute)Style\(([^,]+),.*/\1:\2/p' "$ROOT"/src/USER-RBC/*.h \
         | awk -F: '{printf "%s:%s ", tolower($1), $2}')
[ -n "$STYLES" ] || { echo "install_test.sh: no style macros in src/USER-RBC" >&2; exit 1; }
DECK_OK='single-cell check: .*: PASS'
git_state() { git -C "$ROOT" status --porcelain --untracked-files=all 2>/dev/null; }
GIT_BEFORE=$(git_state)

# ---------------------------------------------------------------------------------------------------
step setup "scripts/setup.sh"
"$ROOT/scripts/setup.sh" || fail "scripts/setup.sh failed"
SRC25=$CACHE/src/lammps-4Feb2025
[ -f "$SRC25/src/lammps.h" ] || fail "no LAMMPS 4Feb2025 source in $SRC25"
rm -rf "$WORK"; mkdir -p "$WORK" || fail "cannot create $WORK"

# ---------------------------------------------------------------------------------------------------
step stock-lammps "LAMMPS 4Feb2025 (PLUGIN, MOLECULE; no USER-RBC) into $STOCK/prefix"
if [ -x "$STOCK/prefix/bin/lmp" ] && [ -f "$STOCK/prefix/lib/cmake/LAMMPS/LAMMPSConfig.cmake" ] && [ -f "$STOCK/ok" ]; then
  echo "install_test.sh: [$STEP] present (delete $STOCK to rebuild)"
else
  rm -rf "$STOCK"; mkdir -p "$STOCK"
  cmake -S "$SRC25/cmake" -B "$STOCK/build" "${gen[@]}" "${launcher[@]}" -DCMAKE_BUILD_TYPE=Release \
        -DCMAKE_CXX_FLAGS_RELEASE=-O1 -DCMAKE_INSTALL_PREFIX="$STOCK/prefix" -DCMAKE_INSTALL_RPATH="$STOCK/prefix/lib" \
        -DBUILD_SHARED_LIBS=on -DBUILD_MPI=on -DBUILD_OMP=off -DPKG_PLUGIN=on -DPKG_MOLECULE=on \
        -DWITH_JPEG=off -DWITH_PNG=off -DWITH_GZIP=off -DWITH_FFMPEG=off -DWITH_CURL=off >"$STOCK/configure.log" 2>&1 \
    || { tail -20 "$STOCK/configure.log" >&2; fail "configure of the stock LAMMPS failed ($STOCK/configure.log)"; }
  build_logged "$STOCK/build.log" cmake --build "$STOCK/build" -j "$JOBS" || fail "stock LAMMPS build failed ($STOCK/build.log)"
  cmake --install "$STOCK/build" >"$STOCK/install.log" 2>&1 || fail "stock LAMMPS install failed ($STOCK/install.log)"
  touch "$STOCK/ok"
fi
LMP25=$STOCK/prefix/bin/lmp
h=$("$LMP25" -h 2>&1) || fail "$LMP25 -h failed"
grep -A2 "Installed packages" <<<"$h" | grep -w "PLUGIN" >/dev/null || fail "$LMP25 -h does not list the PLUGIN package"
if grep -q "wlc/pow" <<<"$h"; then fail "$LMP25 already has the USER-RBC styles: not a stock LAMMPS"; fi

# ---------------------------------------------------------------------------------------------------
P=$WORK/prefix
step prefix "scripts/build.sh system, cmake --install into a clean prefix $P"
SYS=$("$ROOT/scripts/build.sh" system) || fail "scripts/build.sh system failed"
cmake --install "$SYS" --prefix "$P" >"$WORK/install-system.log" 2>&1 || fail "cmake --install $SYS failed ($WORK/install-system.log)"
for f in bin/lmp_rbc bin/userrbc lib/lammps/plugins/rbcplugin.so share/user-rbc/potentials/rbc_params.in \
         share/user-rbc/potentials/rbc_500.mol share/user-rbc/examples/single-cell/in.single-cell \
         share/user-rbc/src/USER-RBC/bond_wlc_pow.h share/doc/user-rbc/bond_wlc_pow.rst \
         lib/python3/dist-packages/userrbc/cli.py; do
  [ -e "$P/$f" ] || fail "not installed: $P/$f"
done
# text files must not name the checkout or the build tree, nor may the binaries' RUNPATH (their debug info does)
# (committed LAMMPS logs, log.*, are records of runs and name the directories they ran in: left out)
if grep -rlIF --exclude='log.*' -e "$ROOT" -e "$SYS" "$P" >"$WORK/refs.txt" 2>/dev/null; then
  fail "installed files refer to the checkout or the build tree: $(head -3 "$WORK/refs.txt" | tr '\n' ' ')"
fi
for f in "$P/bin/lmp_rbc" "$P/lib/lammps/plugins/rbcplugin.so"; do
  if readelf -d "$f" | grep -E "RPATH|RUNPATH" | grep -F -e "$ROOT" -e "$SYS" >/dev/null; then fail "$f has an RPATH into the build tree"; fi
done

# run $1 (a script file outside the checkout) with the checkout and the build tree hidden, if unshare can
HIDE=( "$ROOT" ); case $SYS in "$ROOT"/*) ;; *) HIDE+=( "$SYS" ) ;; esac
hidden() {
  local inside=0; case "$WORK/" in "$ROOT"/*) inside=1 ;; esac; case "$STOCK/" in "$ROOT"/*) inside=1 ;; esac
  if [ $inside = 0 ] && [ "$(id -u)" -eq 0 ] && unshare -m true 2>/dev/null; then
    local m=""; for d in "${HIDE[@]}"; do m+="mount -t tmpfs none '$d' && "; done
    (cd / && unshare -m --propagation private sh -c "${m}bash '$1'")   # cd /: a cwd inside would still see them
  else
    echo "install_test.sh: [$STEP] (no unshare: checkout not hidden)"; (cd / && bash "$1")
  fi
}

# ---------------------------------------------------------------------------------------------------
step installed "lmp_rbc -h, single-cell deck, userrbc --help from $P (checkout and build tree hidden)"
cat >"$WORK/installed.sh" <<EOF
set -uo pipefail
fail() { echo "install_test.sh: [installed] FAILED: \$*" >&2; exit 1; }
[ ! -e '$ROOT/scripts/install_test.sh' ] || echo "install_test.sh: [installed] (checkout still visible)"
/usr/bin/python3 - '$P/bin/lmp_rbc' $STYLES <<'PY' || fail "$P/bin/lmp_rbc -h does not list every style"
$(sed -n '/^import/,$p' "$ROOT/tests/integration/check_help.py")
PY
mkdir -p '$WORK/run-prefix' && cd '$WORK/run-prefix'
'$P/bin/lmp_rbc' -in '$P/share/user-rbc/examples/single-cell/in.single-cell' -var rbc_root '$P/share/user-rbc' \
   -var nsteps $NSTEPS -log none >out.txt 2>&1 || { tail -5 out.txt; fail "installed single-cell deck failed"; }
grep -q '$DECK_OK' out.txt || fail "installed single-cell deck did not print PASS"
grep 'single-cell check' out.txt
'$P/bin/lmp_rbc' -in '$P/share/user-rbc/examples/single-cell/in.single-cell' -var rbc_root /nonexistent \
   -var nsteps 10 -log none >bad.txt 2>&1 && fail "the deck ran with rbc_root /nonexistent (the check cannot fail)"
cd /
'$P/bin/userrbc' --help >'$WORK/userrbc-help.txt' 2>&1 || fail "installed userrbc --help failed"
grep -q 'usage: userrbc' '$WORK/userrbc-help.txt' || fail "installed userrbc --help printed no usage"
'$P/bin/userrbc' units --nv 162 --quiet >'$WORK/userrbc-units.txt' 2>&1 || fail "installed userrbc units failed"
r=\$(/usr/bin/python3 -c "import sys; sys.path.insert(0, '$P/lib/python3/dist-packages'); import userrbc.paths as p, userrbc; print(userrbc.__file__, p.data_root())")
[ "\$r" = "$P/lib/python3/dist-packages/userrbc/__init__.py $P/share/user-rbc" ] || fail "installed userrbc resolves to: \$r"
EOF
hidden "$WORK/installed.sh" || fail "see above"

# ---------------------------------------------------------------------------------------------------
P2=$WORK/prefix-4Feb2025
B2=$WORK/build-4Feb2025
step plugin-build "USER-RBC against the installed stock LAMMPS 4Feb2025, installed into $P2"
cmake -S "$ROOT" -B "$B2" "${gen[@]}" "${launcher[@]}" -DRBC_LAMMPS=system -DCMAKE_PREFIX_PATH="$STOCK/prefix" \
      -DRBC_LAMMPS_SOURCE="$SRC25" -DRBC_BUILD_TESTS=OFF >"$WORK/configure-4Feb2025.log" 2>&1 \
  || { tail -20 "$WORK/configure-4Feb2025.log" >&2; fail "configure against $STOCK/prefix failed"; }
grep -q "installed LAMMPS library version.*2025" "$WORK/configure-4Feb2025.log" \
  || fail "configure did not pick the stock LAMMPS 4Feb2025 ($WORK/configure-4Feb2025.log)"
build_logged "$WORK/build-4Feb2025.log" cmake --build "$B2" -j "$JOBS" || fail "build against $STOCK/prefix failed"
cmake --install "$B2" --prefix "$P2" >"$WORK/install-4Feb2025.log" 2>&1 || fail "cmake --install $B2 failed"
HIDE+=( "$B2" )

# ---------------------------------------------------------------------------------------------------
step plugin-path "stock lmp 4Feb2025 + LAMMPS_PLUGIN_PATH=$P2/lib/lammps/plugins (no plugin load line)"
cat >"$WORK/plugin.sh" <<EOF
set -uo pipefail
fail() { echo "install_test.sh: [plugin-path] FAILED: \$*" >&2; exit 1; }
mkdir -p '$WORK/run-plugin' && cd '$WORK/run-plugin'
echo "plugin list" >in.list
LAMMPS_PLUGIN_PATH='$P2/lib/lammps/plugins' '$LMP25' -in in.list -log none >list.txt 2>&1 || { tail -5 list.txt; fail "lmp -in in.list failed"; }
grep -q "Loaded 1 plugins from $P2/lib/lammps/plugins" list.txt || { cat list.txt; fail "lmp did not auto-load rbcplugin.so"; }
for s in $STYLES; do
  grep -q "\${s%%:*} style plugin \${s#*:}\\\$" list.txt || { cat list.txt; fail "plugin list does not show \$s"; }
done
echo "install_test.sh: [plugin-path] plugin list shows all $(echo $STYLES | wc -w) USER-RBC styles"
LAMMPS_PLUGIN_PATH='$P2/lib/lammps/plugins' '$LMP25' -in '$P2/share/user-rbc/examples/single-cell/in.single-cell' \
   -var rbc_root '$P2/share/user-rbc' -var nsteps $NSTEPS -log none >deck.txt 2>&1 || { tail -5 deck.txt; fail "single-cell deck with the auto-loaded plugin failed"; }
grep -q '$DECK_OK' deck.txt || fail "single-cell deck with the auto-loaded plugin did not print PASS"
grep 'single-cell check' deck.txt
# negative control: the same run without the plugin path must fail on the first USER-RBC style
'$LMP25' -in '$P2/share/user-rbc/examples/single-cell/in.single-cell' -var rbc_root '$P2/share/user-rbc' \
   -var nsteps 10 -log none >nopath.txt 2>&1 && fail "the deck ran without LAMMPS_PLUGIN_PATH: the styles did not come from the plugin"
grep -qi "unrecognized bond style 'wlc/pow'" nopath.txt || { tail -3 nopath.txt; fail "without LAMMPS_PLUGIN_PATH the deck failed for another reason"; }
'$P2/bin/lmp_rbc' -h >lmp_rbc-h.txt 2>&1 && grep -q "LAMMPS version: 4 Feb 2025" lmp_rbc-h.txt || fail "$P2/bin/lmp_rbc is not linked to the stock LAMMPS 4Feb2025"
EOF
hidden "$WORK/plugin.sh" || fail "see above"

# ---------------------------------------------------------------------------------------------------
V=$WORK/venv
step pip "pip install ./python into a --system-site-packages venv (offline); pytest against the installed copy"
/usr/bin/python3 -m venv --system-site-packages "$V" || fail "python3 -m venv failed (python3-venv)"
cp -r "$ROOT/python" "$WORK/python-src"    # pip builds in the source folder: keep the checkout clean
"$V/bin/pip" install -q --no-build-isolation --no-index "$WORK/python-src" >"$WORK/pip.log" 2>&1 \
  || { tail -20 "$WORK/pip.log" >&2; fail "pip install ./python failed ($WORK/pip.log)"; }
rm -rf "$WORK/python-src"
subs() { sed -nE 's/^    ([a-z][a-z-]*)( .*)?$/\1/p' | tr '\n' ' '; }   # the <command> names of --help
a=$(cd / && "$V/bin/userrbc" --help | subs); b=$(cd "$ROOT" && PYTHONPATH=python /usr/bin/python3 -m userrbc --help | subs)
[ -n "$a" ] && [ "$a" = "$b" ] || fail "userrbc --help subcommands '$a' differ from python -m userrbc's '$b'"
echo "install_test.sh: [$STEP] userrbc subcommands: $a"
(cd "$WORK" && USERRBC_TEST_INSTALLED=1 USER_RBC_ROOT="$P/share/user-rbc" USERRBC_LMP="$P/bin/lmp_rbc" MPLBACKEND=Agg \
   "$V/bin/python" - "$V" "$ROOT/tests/python" <<'PY') || fail "pytest against the installed userrbc failed"
import os, sys
venv, tests = sys.argv[1], sys.argv[2]
import userrbc                         # imported first: the tests get this module
where = os.path.realpath(userrbc.__file__)
if not where.startswith(os.path.realpath(venv) + os.sep):
    sys.exit(f"userrbc imported from {where}, not from the venv {venv}")
import pytest
rc = pytest.main(["-q", "-p", "no:cacheprovider", tests])
now = os.path.realpath(sys.modules["userrbc"].__file__)
if now != where:
    sys.exit(f"after the tests userrbc is {now}, not {where}")
print(f"pytest ran against {where}")
sys.exit(int(rc))
PY

# ---------------------------------------------------------------------------------------------------
step deb "cpack -G DEB, apt-get install, lmp_rbc -h, single-cell deck, userrbc --help, apt-get purge"
dpkg-query -W -f='${Status}' user-rbc 2>/dev/null | grep "install ok installed" >/dev/null \
  && fail "a user-rbc package is already installed: remove it first (apt-get purge user-rbc)"
(cd "$WORK" && cpack -G DEB --config "$SYS/CPackConfig.cmake" -B "$WORK/deb" >"$WORK/cpack.log" 2>&1) \
  || { tail -20 "$WORK/cpack.log" >&2; fail "cpack -G DEB failed ($WORK/cpack.log)"; }
rm -rf "$WORK/deb/_CPack_Packages"
DEB=$(ls "$WORK"/deb/user-rbc_*.deb 2>/dev/null | head -1)
[ -n "$DEB" ] || fail "cpack made no user-rbc_*.deb"
echo "install_test.sh: [$STEP] $(basename "$DEB"): Depends: $(dpkg-deb -f "$DEB" Depends)"
trap '$SUDO apt-get purge -y -q user-rbc >/dev/null 2>&1' EXIT
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q "$DEB" >"$WORK/apt.log" 2>&1 \
  || { tail -20 "$WORK/apt.log" >&2; fail "apt-get install $DEB failed"; }
cat >"$WORK/deb.sh" <<EOF
set -uo pipefail
fail() { echo "install_test.sh: [deb] FAILED: \$*" >&2; exit 1; }
mkdir -p '$WORK/run-deb' && cd '$WORK/run-deb'
/usr/bin/lmp_rbc -h >lmp_rbc-h.txt 2>&1 && grep -q "USER-RBC styles:" lmp_rbc-h.txt || fail "/usr/bin/lmp_rbc -h lists no USER-RBC styles"
/usr/bin/lmp_rbc -in /usr/share/user-rbc/examples/single-cell/in.single-cell -var rbc_root /usr/share/user-rbc \
   -var nsteps $NSTEPS -log none >deck.txt 2>&1 || { tail -5 deck.txt; fail "single-cell deck of the .deb failed"; }
grep -q '$DECK_OK' deck.txt || fail "single-cell deck of the .deb did not print PASS"
grep 'single-cell check' deck.txt
/usr/bin/userrbc --help >userrbc-help.txt 2>&1 && grep -q 'usage: userrbc' userrbc-help.txt || fail "/usr/bin/userrbc --help failed"
[ -f /usr/lib/lammps/plugins/rbcplugin.so ] || fail "the .deb has no /usr/lib/lammps/plugins/rbcplugin.so"
EOF
hidden "$WORK/deb.sh" || fail "see above"
DEBIAN_FRONTEND=noninteractive $SUDO apt-get purge -y -q user-rbc >>"$WORK/apt.log" 2>&1 || fail "apt-get purge user-rbc failed"
trap - EXIT
for f in /usr/bin/lmp_rbc /usr/bin/userrbc /usr/share/user-rbc /usr/lib/python3/dist-packages/userrbc; do
  [ ! -e "$f" ] || fail "$f is still there after apt-get purge user-rbc"
done

# ---------------------------------------------------------------------------------------------------
step checkout "the checkout is unchanged"
[ "$(git_state)" = "$GIT_BEFORE" ] || fail "git status changed: $(diff <(echo "$GIT_BEFORE") <(git_state) | head -5 | tr '\n' ' ')"
step done "all install checks passed in $((SECONDS - T0)) s"
