#!/usr/bin/env bash
# USER-RBC quick start: install, build lmp_rbc, and run the main job on this machine.
# The main job is the quick trend campaign (examples/trends/run_quick.sh), a shortened version of the trend
# campaign of examples/trends: RBCs, rigid RBCs and spheres at hematocrit 0.25, adhesion eps = 0 and 4.4 kBT,
# 3 replicas each, (16 um)^3 boxes; the gels form under fix rbc/langevin (stage 1), then SDPD plasma is inserted
# and k is measured under fix rbc/sediment (stage 2); then the reports, the claim table and the esr structure
# table.  It leaves runs/trends-quick/ (claims.md, structure.csv, gel/report and flow/report with their tables
# and figures).  11 minutes on 2 cores (21 Dec 2026; examples/trends/README.md says which trends
# it resolves); re-running it skips the finished runs.
#   scripts/quickstart.sh --sweep [np]         (the reduced full-hydrodynamics sweep, examples/sweep/run_reduced.sh)
#   scripts/quickstart.sh [np]                 (np MPI ranks, default 2)
#   scripts/quickstart.sh --single-cell [np]   (the one-cell job: a relaxed RBC in a thermal bath)
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
job=trends
if [ "${1:-}" = "--single-cell" ]; then job=single-cell; shift; fi
if [ "${1:-}" = "--sweep" ]; then job=sweep; shift; fi
NP=${1:-2}
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1 OMPI_MCA_mpi_yield_when_idle=1
"$ROOT/scripts/setup.sh"
build=$("$ROOT/scripts/build.sh" system)
t0=$SECONDS
if [ "$job" = trends ]; then
  out="$ROOT/runs/trends-quick"
  echo "quickstart: quick trend campaign on $NP ranks in $out"
  LMP="$build/lmp_rbc" OUT="$out" NP="$NP" "$ROOT/examples/trends/run_quick.sh"
  echo "quickstart: done in $((SECONDS - t0)) s; claim table $out/claims.md, reports in $out/{gel,flow}/report"
elif [ "$job" = sweep ]; then
  out="$ROOT/runs/sweep-reduced"
  echo "quickstart: reduced sweep on $NP ranks in $out"
  RBC_LMP="$build/lmp_rbc" OUT="$out" NP="$NP" "$ROOT/examples/sweep/run_reduced.sh"
  echo "quickstart: done in $((SECONDS - t0)) s; tables and figures in $out/report:"
  ls "$out/report"
else
  run="$ROOT/runs/single-cell"
  mkdir -p "$run"
  cp "$ROOT"/examples/single-cell/in.* "$run/"
  echo "quickstart: running examples/single-cell on $NP ranks in $run"
  cd "$run"
  mpirun -np "$NP" "$build/lmp_rbc" -in in.single-cell -var rbc_root "$ROOT" -log log.lammps | tee screen.txt \
    | grep -E "^ +[0-9]+ |Step|cell|area|volume|Loop" || true
  echo "quickstart: done in $((SECONDS - t0)) s; log in $run/log.lammps"
fi
