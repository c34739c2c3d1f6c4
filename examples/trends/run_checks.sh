#!/usr/bin/env bash
# The admissibility checks of the trend campaign (examples/trends/README.md, "Is it big and long enough?"),
# stage 1 only (the structure; k is not checked here):
#   box:    the phi = 0.25 RBC gels at eps = 0 and 4.4 kBT in a 1.5x larger box (24 um, 3.4x the cells),
#           against the campaign's 16 um gels: <l> within 5 %?
#   ageing: the phi = 0.25 RBC gels at eps = 1.25 and 2.5 kBT (the ones that arrest slowest) aged 3x longer
#           (36 s), same packings and noise as the campaign's, so they continue its 12 s trajectories:
#           does <l> still move between 12 and 36 s?
# Usage: examples/trends/run_checks.sh [box|ageing]...   (default both).  Settings: CAMPAIGN=runs/trends
# (the campaign's OUT) CHECKS=$CAMPAIGN/checks NP=2 LMP=build/lmp_rbc REPLICAS=3 GEL_STEPS=21400.
# Resumable like every sweep; about 12 min (box) and 11 min (ageing) on an idle 2-core machine.
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
CAMPAIGN=${CAMPAIGN:-runs/trends}
CHECKS=${CHECKS:-$CAMPAIGN/checks}
NP=${NP:-2}
LMP=${LMP:-$ROOT/build/lmp_rbc}
REPLICAS=${REPLICAS:-3}
GEL_STEPS=${GEL_STEPS:-21400}
PY=/usr/bin/python3
export PYTHONPATH=$ROOT/python${PYTHONPATH:+:$PYTHONPATH}
export OMPI_ALLOW_RUN_AS_ROOT=${OMPI_ALLOW_RUN_AS_ROOT:-1} OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=${OMPI_ALLOW_RUN_AS_ROOT_CONFIRM:-1}
[ -f "$CAMPAIGN/gel/report/replicas.csv" ] || { echo "run_checks: no campaign report in $CAMPAIGN/gel" >&2; exit 1; }
gel() {  # out box eps nsteps
  $PY -m userrbc sweep run --protocol implicit --out "$1" --box "$2" --phi 0.25 --eps "$3" --extras none \
      --replicas "$REPLICAS" --nsteps "$4" --ndump $(($4 / 10)) --lmp "$LMP" --np "$NP"
}
for check in "${@:-box ageing}"; do
  for c in $check; do
    case "$c" in
      box)
        gel "$CHECKS/box24" 24 0,4.4 "$GEL_STEPS"
        $PY "$ROOT/examples/trends/compare.py" --out "$CHECKS/box" --group "rbc phi=0.25" \
            "box16=$CAMPAIGN/gel" "box24=$CHECKS/box24"
        ;;
      ageing)
        gel "$CHECKS/age36" 16 1.25,2.5 $((3 * GEL_STEPS))
        $PY "$ROOT/examples/trends/compare.py" --out "$CHECKS/ageing" --group "rbc phi=0.25" \
            "12s=$CAMPAIGN/gel" "36s=$CHECKS/age36"
        ;;
      *) echo "run_checks: unknown check '$c' (box, ageing)" >&2; exit 2 ;;
    esac
  done
done
