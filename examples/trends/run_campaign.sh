#!/usr/bin/env bash
# The trend campaign of issue 18 by the two-stage protocol (examples/trends/README.md):
#   stage 1: every gel forms without fluid (sweep run --protocol implicit, examples/trends/in.gel):
#            RBCs at phi = 0.2, 0.25, 0.35, rigid RBCs and spheres at phi = 0.25, eps = 0, 1.25, 2.5, 4.4 kBT;
#   stage 2: the fluid is inserted into the phi = 0.25 and 0.35 RBC gels and k is measured under the counter
#            force (sweep run --from-gel, examples/sweep/in.suspension);
#   then the reports of both sweeps and the claim table (gel claims: the flowing structure and k from stage 2;
#   the static structure, and phi = 0.2, rigid cells and spheres, from stage 1).
#   and the structure table of esr predict (structure.csv: k and <l> against eps).
# Resumable: re-running skips finished runs and resumes interrupted ones. Settings by environment:
#   NP=2  LMP=build/lmp_rbc, and those of campaign_args.sh (OUT BOX REPLICAS EPS GEL_STEPS FLOW_RELAX FLOW_STEPS),
#   which scripts/cluster/campaign_slurm.sh shares.  FLOW_PHI=none runs stage 1 only (one part of a campaign
#   run in parts, collected with collect.py --part).
# At the defaults (16 um box): 60 gels of about 35 s and 24 k runs of about 2.5 min on an idle 2-core
# machine, about 1.6 h (bench/trends; not yet run in full). Whether 12 s gels are old enough is what the
# drift test of the reports must show (report/table.csv: mean_l_drifting, k_drifting).
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
# shellcheck source=campaign_args.sh
source "$ROOT/examples/trends/campaign_args.sh"
NP=${NP:-2}
LMP=${LMP:-$ROOT/build/lmp_rbc}
PY=/usr/bin/python3
export PYTHONPATH=$ROOT/python${PYTHONPATH:+:$PYTHONPATH}
export OMPI_ALLOW_RUN_AS_ROOT=${OMPI_ALLOW_RUN_AS_ROOT:-1} OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=${OMPI_ALLOW_RUN_AS_ROOT_CONFIRM:-1}
t0=$SECONDS
echo "run_campaign: stage 1, gels without fluid -> $OUT/gel" >&2
$PY -m userrbc sweep run "${GEL_ARGS[@]}" --lmp "$LMP" --np "$NP"
if [ "$FLOW_PHI" = none ]; then
  # a part of a campaign run in parts (README, "A campaign in parts"): stage-1 cases only, no claim table here
  echo "run_campaign: stage 1 done in $((SECONDS - t0)) s; FLOW_PHI=none: no stage 2" >&2
  echo "run_campaign: finished in $((SECONDS - t0)) s: $OUT/gel/report" >&2
  exit 0
fi
echo "run_campaign: stage 1 done in $((SECONDS - t0)) s; stage 2, k of the phi = $FLOW_PHI gels -> $OUT/flow" >&2
$PY -m userrbc sweep run "${FLOW_ARGS[@]}" --lmp "$LMP" --np "$NP"
$PY -m userrbc gel claims "${CLAIMS_ARGS[@]}"
$PY -m userrbc.esr table "$OUT/flow/report" -o "$OUT/structure.csv" \
    --note "trend campaign $OUT: box $BOX um, $REPLICAS replicas, gels $GEL_STEPS steps, flow $FLOW_STEPS steps"
echo "run_campaign: finished in $((SECONDS - t0)) s: $OUT/claims.md, $OUT/structure.csv, $OUT/{gel,flow}/report" >&2
