# The trend campaign's two sweeps (examples/trends/README.md), sourced by run_campaign.sh (this machine) and
# scripts/cluster/campaign_slurm.sh (Slurm), so that both run the same cases.  Settings by environment
# (defaults: the workstation campaign):
#   OUT=runs/trends  BOX=16  REPLICAS=3  EPS=0,1.25,2.5,4.4
#   GEL_PHI=0.2,0.25,0.35  EXTRAS=rigid,sphere (stage 1, at phi 0.25)  FLOW_PHI=0.25,0.35
#   GEL_STEPS=21400  (stage-1 steps: 12 s of physical time at the deck's dt 0.002 and vertex mass 1)
#   FLOW_RELAX=300 FLOW_STEPS=4000  (stage 2: fluid relaxation, then 2.2 s of sedimentation)
# Defines GEL_ARGS (stage 1: RBCs at GEL_PHI; rigid RBCs and spheres at 0.25; every eps) and FLOW_ARGS
# (stage 2: the fluid inserted into the RBC gels at FLOW_PHI, a subset of GEL_PHI; k under the counter force).
OUT=${OUT:-runs/trends}
BOX=${BOX:-16}
REPLICAS=${REPLICAS:-3}
EPS=${EPS:-0,1.25,2.5,4.4}
GEL_STEPS=${GEL_STEPS:-21400}
FLOW_RELAX=${FLOW_RELAX:-300}
FLOW_STEPS=${FLOW_STEPS:-4000}
GEL_PHI=${GEL_PHI:-0.2,0.25,0.35}
FLOW_PHI=${FLOW_PHI:-0.25,0.35}
EXTRAS=${EXTRAS:-rigid,sphere}
GEL_NDUMP=$((GEL_STEPS >= 10 ? GEL_STEPS / 10 : 1))
FLOW_NDUMP=$((FLOW_STEPS >= 10 ? FLOW_STEPS / 10 : 1))
GEL_ARGS=(--protocol implicit --out "$OUT/gel" --box "$BOX" --phi "$GEL_PHI" --eps "$EPS"
          --extras "$EXTRAS" --replicas "$REPLICAS" --nsteps "$GEL_STEPS" --ndump "$GEL_NDUMP")
FLOW_ARGS=(--from-gel "$OUT/gel" --out "$OUT/flow" --box "$BOX" --phi "$FLOW_PHI" --eps "$EPS"
           --extras none --replicas "$REPLICAS" --nrelax "$FLOW_RELAX" --nsteps "$FLOW_STEPS"
           --ndump "$FLOW_NDUMP")
# k and the flowing structure from stage 2; the static structure, and phi = 0.2, rigid cells and spheres
# (which have no stage 2), from stage 1
CLAIMS_ARGS=("$OUT/flow/report" --static "$OUT/gel/report" --also "$OUT/gel/report" -o "$OUT")
