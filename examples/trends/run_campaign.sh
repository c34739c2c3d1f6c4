#!/usr/bin/env bash
# The trend campaign of issue 18 by the two-stage protocol (examples/trends/README.md):
#   stage 1: every gel forms without fluid (sweep run --protocol implicit, examples/trends/in.gel):
#            RBCs at phi = 0.2, 0.25, 0.35, rigid RBCs and spheres at phi = 0.25, eps = 0, 1.25, 2.5, 4.4 kBT;
#   stage 2: the fluid is inserted into the phi = 0.25 and 0.35 RBC gels and k is measured under the counter
#            force (sweep run --from-gel, examples/sweep/in.suspension);
#   then the reports of both sweeps and the claim table (gel claims: the flowing structure and k from stage 2;
#   the static structure, and phi = 0.2, rigid cells and spheres, from stage 1).
# Resumable: re-running skips finished runs and resumes interrupted ones. Settings by environment:
#   OUT=runs/trends  BOX=16  REPLICAS=3  EPS=0,1.25,2.5,4.4  NP=2  LMP=build/lmp_rbc
#   GEL_STEPS=21400  (stage-1 steps: 12 s of physical time at the deck's dt 0.002 and vertex mass 1)
#   FLOW_RELAX=300 FLOW_STEPS=4000  (stage 2: fluid relaxation, then 2.2 s of sedimentation)
# At the defaults (16 um box): 60 gels of about 35 s and 24 k runs of about 2.5 min on an idle 2-core
# machine, about 1.6 h (bench/trends; not yet run in full). Whether 12 s gels are old enough is what the
# drift test of the reports must show (report/table.csv: mean_l_drifting, k_drifting).
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
OUT=${OUT:-runs/trends}
BOX=${BOX:-16}
REPLICAS=${REPLICAS:-3}
EPS=${EPS:-0,1.25,2.5,4.4}
NP=${NP:-2}
LMP=${LMP:-$ROOT/build/lmp_rbc}
GEL_STEPS=${GEL_STEPS:-21400}
FLOW_RELAX=${FLOW_RELAX:-300}
FLOW_STEPS=${FLOW_STEPS:-4000}
PY=/usr/bin/python3
export PYTHONPATH=$ROOT/python${PYTHONPATH:+:$PYTHONPATH}
export OMPI_ALLOW_RUN_AS_ROOT=${OMPI_ALLOW_RUN_AS_ROOT:-1} OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=${OMPI_ALLOW_RUN_AS_ROOT_CONFIRM:-1}
t0=$SECONDS
echo "run_campaign: stage 1, gels without fluid -> $OUT/gel" >&2
$PY -m userrbc sweep run --protocol implicit --out "$OUT/gel" --box "$BOX" --phi 0.2,0.25,0.35 --eps "$EPS" \
    --extras rigid,sphere --replicas "$REPLICAS" --nsteps "$GEL_STEPS" --ndump $((GEL_STEPS / 10)) \
    --lmp "$LMP" --np "$NP"
echo "run_campaign: stage 1 done in $((SECONDS - t0)) s; stage 2, k of the phi = 0.25 and 0.35 gels -> $OUT/flow" >&2
$PY -m userrbc sweep run --from-gel "$OUT/gel" --out "$OUT/flow" --box "$BOX" --phi 0.25,0.35 --eps "$EPS" \
    --extras none --replicas "$REPLICAS" --nrelax "$FLOW_RELAX" --nsteps "$FLOW_STEPS" \
    --ndump $((FLOW_STEPS / 10)) --lmp "$LMP" --np "$NP"
# k and the flowing structure from stage 2; the static structure, and phi = 0.2, rigid cells and spheres
# (which have no stage 2), from stage 1
$PY -m userrbc gel claims "$OUT/flow/report" --static "$OUT/gel/report" --also "$OUT/gel/report" -o "$OUT"
echo "run_campaign: finished in $((SECONDS - t0)) s: $OUT/claims.md, $OUT/gel/report, $OUT/flow/report" >&2
