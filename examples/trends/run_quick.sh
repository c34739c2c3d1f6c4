#!/usr/bin/env bash
# The quick trend campaign: run_campaign.sh cut to what fits in about 11 minutes on 2 cores (the main job of
# scripts/quickstart.sh).  Stage 1: RBCs, rigid RBCs and spheres at phi = 0.25, eps = 0 and 4.4 kBT, 3 replicas,
# 12 s gels; stage 2: k of the RBC gels over 1.1 s of sedimentation.  examples/trends/README.md says which of the
# paper's trends it resolves at this size; the full campaign is run_campaign.sh.  Settings as run_campaign.sh.
set -euo pipefail
export OUT=${OUT:-runs/trends-quick} EPS=${EPS:-0,4.4} GEL_PHI=${GEL_PHI:-0.25} FLOW_PHI=${FLOW_PHI:-0.25}
export FLOW_STEPS=${FLOW_STEPS:-2000}
exec "$(dirname "$0")/run_campaign.sh"
