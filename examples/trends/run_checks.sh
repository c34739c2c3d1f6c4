#!/usr/bin/env bash
# The admissibility checks of the trend campaign (examples/trends/README.md, "Is it big and long enough?"),
# on the phi = 0.25 RBC gels (box and ageing: stage 1, the structure; boxk: stage 2, k):
#   box:    the phi = 0.25 RBC gels at eps = 0, 1.25, 2.5 and 4.4 kBT in a 1.5x larger box (24 um, 3.4x the
#           cells), against the campaign's 16 um gels: <l> within 5 %?  And the eps trend in the larger box.
#   boxk:   stage 2 on the 24 um gels at eps = 0 and 4.4 kBT (300 + BOXK_STEPS steps, default FLOW_STEPS): k in
#           the larger box (needs box first).
#   box36:  the phi = 0.25 RBC gels at eps = 0 and 4.4 kBT in a 36 um box (126 cells), against the 24 um
#           gels of box: is 24 um within 5 % of a 1.5x larger box? (needs box first)
#   validate: stage 2's k against the full protocol at equal age, phi = 0.25, 16 um, eps = VAL_EPS (default
#           0,4.4): the full deck for 300 + 2 x VAL_STEPS - 300 steps (default 8600 = 4.8 s) from the packings
#           that the two-stage protocol uses for VAL_STEPS of stage 1 and 300 + VAL_STEPS - 300 of stage 2
#           (compare.py full=... two-stage=...).
#   validate14: the same at the campaign's own age: the full deck for 300 + GEL_STEPS + FLOW_STEPS steps
#           (default 25 700 = 14.4 s) from the campaign's packings at eps = VAL_EPS, against the campaign's
#           stage 2 ($CAMPAIGN/flow: GEL_STEPS of stage 1, 300 + FLOW_STEPS of stage 2).
#   ageing: the phi = 0.25 RBC gels at eps = 1.25 and 2.5 kBT (the ones that arrest slowest) aged 3x longer
#           (36 s), same packings and noise as the campaign's, so they continue its 12 s trajectories:
#           does <l> still move between 12 and 36 s?
#   replicas: the central claims (k and <l> rise from eps = 0 to 4.4 kBT at phi = MORE_PHI, default 0.25 and
#           0.35) with MORE_REPLICAS (default 6) replicas: both stages exactly as the campaign
#           (campaign_args.sh) at eps = 0 and 4.4 only, into $CHECKS/replicas/{gel,flow}, and the claim table
#           there; replicas 0-2 are the campaign's own packings and noise.
#   regime: k of the campaign's phi = 0.25 gels at eps = 0 and 4.4 kBT with the cells frozen (in.suspension
#           -var frozen 1), at sed_scale 1, 4 and 16 (deck Re 0.54, 2.2, 8.7): is k converged in Re (changes
#           below 5 % when Re is divided by 4)?  And at sed_scale 16 with the WCA wall instead of bounce-back.
#           REGIME_REPLICAS (default 1) replicas.
# Usage: examples/trends/run_checks.sh [box|boxk|box36|validate|validate14|ageing|replicas|regime]...   (default box, boxk, ageing).
# Settings: CAMPAIGN=runs/trends (the campaign's OUT) CHECKS=$CAMPAIGN/checks NP=2 LMP=build/lmp_rbc REPLICAS=3
# GEL_STEPS=21400 FLOW_STEPS=4000 BOXK_STEPS=$FLOW_STEPS VAL_EPS=0,4.4 VAL_STEPS=4300 MORE_REPLICAS=6
# MORE_PHI=0.25,0.35.
# Resumable like every sweep; on an idle 2-core machine (22 Dec 2026) about 14 min (box), 22 min (boxk),
# 24 min (box36), 20 min (validate), 20 min per eps (validate14), 11 min (ageing) and 12 min (regime, 8 runs of
# 6300 steps).
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
CAMPAIGN=${CAMPAIGN:-runs/trends}
CHECKS=${CHECKS:-$CAMPAIGN/checks}
NP=${NP:-2}
LMP=${LMP:-$ROOT/build/lmp_rbc}
REPLICAS=${REPLICAS:-3}
GEL_STEPS=${GEL_STEPS:-21400}
FLOW_STEPS=${FLOW_STEPS:-4000}
BOXK_STEPS=${BOXK_STEPS:-$FLOW_STEPS}
VAL_EPS=${VAL_EPS:-0,4.4}
VAL_STEPS=${VAL_STEPS:-4300}
PY=/usr/bin/python3
export PYTHONPATH=$ROOT/python${PYTHONPATH:+:$PYTHONPATH}
export OMPI_ALLOW_RUN_AS_ROOT=${OMPI_ALLOW_RUN_AS_ROOT:-1} OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=${OMPI_ALLOW_RUN_AS_ROOT_CONFIRM:-1}
# the checks that compare with or continue the campaign's own runs need its report; validate and replicas
# run their own cases (checked before any run starts)
for c in ${@:-box boxk ageing}; do
  case "$c" in
    validate|replicas) ;;
    *) [ -f "$CAMPAIGN/gel/report/replicas.csv" ] || {
         echo "run_checks: no campaign report in $CAMPAIGN/gel (check '$c' needs it)" >&2; exit 1; } ;;
  esac
done
full() {  # out nsteps: the full protocol (in.suspension) from the packings, phi = 0.25, 16 um, eps = VAL_EPS
  $PY -m userrbc sweep run --out "$1" --box 16 --phi 0.25 --eps "$VAL_EPS" --extras none --replicas "$REPLICAS" \
      --nrelax 300 --nsteps "$2" --ndump $(($2 / 10)) --lmp "$LMP" --np "$NP"
}
gel() {  # out box eps nsteps
  $PY -m userrbc sweep run --protocol implicit --out "$1" --box "$2" --phi 0.25 --eps "$3" --extras none \
      --replicas "$REPLICAS" --nsteps "$4" --ndump $(($4 / 10)) --lmp "$LMP" --np "$NP"
}
for check in "${@:-box boxk ageing}"; do
  for c in $check; do
    case "$c" in
      box)
        gel "$CHECKS/box24" 24 0,1.25,2.5,4.4 "$GEL_STEPS"
        $PY "$ROOT/examples/trends/compare.py" --out "$CHECKS/box" --group "rbc phi=0.25" \
            "box16=$CAMPAIGN/gel" "box24=$CHECKS/box24"
        ;;
      boxk)
        $PY -m userrbc sweep run --from-gel "$CHECKS/box24" --out "$CHECKS/box24flow" --box 24 --phi 0.25 \
            --eps 0,4.4 --extras none --replicas "$REPLICAS" --nrelax 300 --nsteps "$BOXK_STEPS" \
            --ndump $((BOXK_STEPS / 10)) \
            --lmp "$LMP" --np "$NP"
        $PY -m userrbc gel claims "$CHECKS/box24flow/report" --static "$CHECKS/box24/report" \
            --also "$CHECKS/box24/report" -o "$CHECKS/box24flow"
        ;;
      box36)
        [ -f "$CHECKS/box24/report/replicas.csv" ] || { echo "run_checks: box36 needs box first" >&2; exit 1; }
        gel "$CHECKS/box36" 36 0,4.4 "$GEL_STEPS"
        $PY "$ROOT/examples/trends/compare.py" --out "$CHECKS/box2436" --group "rbc phi=0.25" \
            "box24=$CHECKS/box24" "box36=$CHECKS/box36"
        ;;
      validate)
        V=$CHECKS/validate
        common=(--box 16 --phi 0.25 --eps "$VAL_EPS" --extras none --replicas "$REPLICAS" --lmp "$LMP" --np "$NP")
        full "$V/full" $((2 * VAL_STEPS - 300))
        $PY -m userrbc sweep run --protocol implicit --out "$V/gel" --nsteps "$VAL_STEPS" \
            --ndump $((VAL_STEPS / 10)) "${common[@]}"
        $PY -m userrbc sweep run --from-gel "$V/gel" --out "$V/flow" --nrelax 300 --nsteps $((VAL_STEPS - 300)) \
            --ndump $(((VAL_STEPS - 300) / 10)) "${common[@]}"
        $PY "$ROOT/examples/trends/compare.py" --out "$V" --group "rbc phi=0.25" \
            "full=$V/full" "two-stage=$V/flow"
        ;;
      validate14)
        V=$CHECKS/validate14
        full "$V/full" $((GEL_STEPS + FLOW_STEPS))
        $PY "$ROOT/examples/trends/compare.py" --out "$V" --group "rbc phi=0.25" \
            "full=$V/full" "two-stage=$CAMPAIGN/flow"
        ;;
      ageing)
        gel "$CHECKS/age36" 16 1.25,2.5 $((3 * GEL_STEPS))
        $PY "$ROOT/examples/trends/compare.py" --out "$CHECKS/ageing" --group "rbc phi=0.25" \
            "12s=$CAMPAIGN/gel" "36s=$CHECKS/age36"
        ;;
      replicas)
        (
          OUT=$CHECKS/replicas BOX=16 REPLICAS=${MORE_REPLICAS:-6} EPS=0,4.4 GEL_PHI=${MORE_PHI:-0.25,0.35}
          FLOW_PHI=$GEL_PHI
          EXTRAS=none
          # shellcheck source=campaign_args.sh
          source "$ROOT/examples/trends/campaign_args.sh"
          $PY -m userrbc sweep run "${GEL_ARGS[@]}" --lmp "$LMP" --np "$NP"
          $PY -m userrbc sweep run "${FLOW_ARGS[@]}" --lmp "$LMP" --np "$NP"
          $PY -m userrbc gel claims "${CLAIMS_ARGS[@]}"
        )
        ;;
      regime)
        for run in "s1 1 bounce" "s4 4 bounce" "s16 16 bounce" "s16wca 16 wca"; do
          set -- $run
          $PY -m userrbc sweep run --from-gel "$CAMPAIGN/gel" --out "$CHECKS/frozen_$1" --box 16 --phi 0.25 \
              --eps 0,4.4 --extras none --replicas "${REGIME_REPLICAS:-1}" --nrelax 300 --nsteps 6000 --ndump 6000 \
              --sed-scale "$2" --var frozen=1 --var wall="$3" --lmp "$LMP" --np "$NP"
        done
        $PY "$ROOT/examples/trends/compare.py" --out "$CHECKS/regime" --group "rbc phi=0.25" \
            "Re8.7=$CHECKS/frozen_s16" "Re2.2=$CHECKS/frozen_s4" "Re0.54=$CHECKS/frozen_s1" \
            "Re8.7-wca=$CHECKS/frozen_s16wca"
        ;;
      *) echo "run_checks: unknown check '$c' (box, boxk, box36, validate, validate14, ageing, replicas, regime)" >&2
         exit 2 ;;
    esac
  done
done
