#!/bin/bash
# The trend campaign of examples/trends (two-stage protocol) on a Slurm cluster, from one command:
#
#   BOX=50 REPLICAS=3 scripts/cluster/campaign_slurm.sh submit
#
# It submits, each step after the one before:
#   1. build   one task: builds every stage-1 case (their packings are shared across eps, so not in parallel)
#   2. gel     an array, one task per gel (sweep run --protocol implicit, examples/trends/in.gel)
#   3. stage2  one task: analyses the gels, builds every stage-2 case from the gels' last frames, and submits
#   4. flow    an array, one task per k run (sweep run --from-gel, examples/sweep/in.suspension)
#   5. report  one task: the flow report, the claim table (OUT/claims.md) and the esr structure table
#              (OUT/structure.csv)
# The cases are those of examples/trends/campaign_args.sh, the file run_campaign.sh uses on a workstation; its
# settings (OUT BOX REPLICAS EPS GEL_STEPS FLOW_RELAX FLOW_STEPS) come from the environment, which Slurm
# passes on to every job.  Finished runs are never rerun and interrupted ones resume: "submit" again after a
# failure.  Edit the #SBATCH lines (partition, account, time, ranks) for your site; SBATCH_ARGS adds options
# to every sbatch call.  Environment: RBC_ROOT (repository), RBC_LMP (lmp_rbc), PYTHON, MPIRUN.
#
#SBATCH --job-name=rbc-campaign
#SBATCH --ntasks=32
#SBATCH --cpus-per-task=1
#SBATCH --time=24:00:00
#SBATCH --output=rbc-campaign-%A_%a.out
##SBATCH --partition=compute
##SBATCH --account=myproject

set -euo pipefail
ROOT=${RBC_ROOT:-$(cd "$(dirname "$0")/../.." && pwd)}
export RBC_ROOT=$ROOT           # the jobs run a spooled copy of this script: they find the repository here
SELF=$ROOT/scripts/cluster/campaign_slurm.sh
LMP=${RBC_LMP:-$ROOT/build/lmp_rbc}
PYTHON=${PYTHON:-/usr/bin/python3}
MPIRUN=${MPIRUN:-mpirun}
SBATCH=${SBATCH:-sbatch}
read -r -a EXTRA <<< "${SBATCH_ARGS:-}"
export PYTHONPATH=$ROOT/python${PYTHONPATH:+:$PYTHONPATH}
cd "$ROOT"
# shellcheck source=../../examples/trends/campaign_args.sh
source "$ROOT/examples/trends/campaign_args.sh"

stage_args() {
  case "$1" in
    gel) STAGE=("${GEL_ARGS[@]}") ;;
    flow) STAGE=("${FLOW_ARGS[@]}") ;;
    *) echo "campaign_slurm: unknown stage '$1' (gel or flow)" >&2; exit 2 ;;
  esac
}
ncases() { "$PYTHON" -m userrbc sweep list "${STAGE[@]}" | awk 'NF' | wc -l; }
one() { "$SBATCH" --parsable "${EXTRA[@]}" --ntasks=1 "$@"; }

mode=${1:-}
case "$mode" in
  submit)
    jb=$(one --job-name=rbc-build --output=rbc-build-%j.out --wrap="bash $SELF build gel")
    stage_args gel
    n=$(ncases)
    [ "$n" -gt 0 ] || { echo "campaign_slurm: no stage-1 cases" >&2; exit 1; }
    jg=$("$SBATCH" --parsable "${EXTRA[@]}" --dependency=afterok:"$jb" --array=0-$((n - 1)) "$SELF" case gel)
    js=$(one --dependency=afterany:"$jg" --job-name=rbc-stage2 --output=rbc-stage2-%j.out \
         --wrap="bash $SELF stage2")
    echo "campaign_slurm: $OUT: build $jb, $n gels as array $jg, stage 2 $js (submits the k runs and the report)"
    ;;
  build)
    stage_args "${2:-gel}"
    "$PYTHON" -m userrbc sweep run --dry-run "${STAGE[@]}"
    ;;
  case)
    stage_args "${2:-}"
    name=$("$PYTHON" -m userrbc sweep list "${STAGE[@]}" | awk 'NF {print $1}' | sed -n "$((${SLURM_ARRAY_TASK_ID:-0} + 1))p")
    [ -n "$name" ] || { echo "campaign_slurm: no $2 case for task ${SLURM_ARRAY_TASK_ID:-0}" >&2; exit 1; }
    echo "campaign_slurm: $2 case $name on ${SLURM_NTASKS:-1} ranks"
    "$PYTHON" -m userrbc sweep run "${STAGE[@]}" --only "$name" --lmp "$LMP" --np "${SLURM_NTASKS:-1}" \
      --mpirun "$MPIRUN" --no-analysis
    ;;
  stage2)
    "$PYTHON" -m userrbc sweep report --out "$OUT/gel"
    stage_args flow
    "$PYTHON" -m userrbc sweep run --dry-run "${STAGE[@]}"
    n=$(ncases)
    [ "$n" -gt 0 ] || { echo "campaign_slurm: no stage-2 cases" >&2; exit 1; }
    jf=$("$SBATCH" --parsable "${EXTRA[@]}" --array=0-$((n - 1)) "$SELF" case flow)
    jr=$(one --dependency=afterany:"$jf" --job-name=rbc-report --output=rbc-report-%j.out \
         --wrap="bash $SELF report")
    echo "campaign_slurm: $n k runs as array $jf, report $jr"
    ;;
  report)
    "$PYTHON" -m userrbc sweep report --out "$OUT/flow"
    "$PYTHON" -m userrbc gel claims "${CLAIMS_ARGS[@]}"
    "$PYTHON" -m userrbc.esr table "$OUT/flow/report" -o "$OUT/structure.csv" \
      --note "trend campaign $OUT (Slurm): box $BOX um, $REPLICAS replicas, gels $GEL_STEPS steps, flow $FLOW_STEPS steps"
    ;;
  *)
    echo "usage: $0 submit | build gel|flow | case gel|flow | stage2 | report   (settings: campaign_args.sh)" >&2
    exit 2
    ;;
esac
