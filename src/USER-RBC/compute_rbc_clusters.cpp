/* ----------------------------------------------------------------------
   USER-RBC package for LAMMPS: erythrocyte membranes and suspensions.
   This software is distributed under the GNU General Public License.

   Compute rbc/clusters: cell clusters by the adhesive-contact rule and the
   wrapping (percolation) of the largest through the periodic box, by the
   definitions of python/userrbc/gel/percolation.py (rbc_gel.h).
------------------------------------------------------------------------- */

#include "compute_rbc_clusters.h"

#include "comm.h"
#include "error.h"
#include "memory.h"
#include "update.h"

#include "rbc_cells.h"

#include <cstring>

using namespace LAMMPS_NS;

static const char *STYLE = "Compute rbc/clusters";

ComputeRBCClusters::ComputeRBCClusters(LAMMPS *_lmp, int narg, char **arg) :
    Compute(_lmp, narg, arg), cells(nullptr), computed_step(-1), nrows(0)
{
  bool have_rule = false;
  int iarg = 3;
  while (iarg < narg) {
    if (strcmp(arg[iarg], "contact") == 0) {
      iarg += 1 + RBCGel::parse_contact(lmp, STYLE, narg, arg, iarg + 1, rule);
      have_rule = true;
    } else {
      error->all(FLERR, "Unknown compute rbc/clusters keyword '{}' (contact)", arg[iarg]);
    }
  }
  if (!have_rule)
    error->all(FLERR,
               "{} needs the contact rule: 'contact lj <eps> <sigma> <rc>' (the adhesion potential: inside its "
               "attractive well) or 'contact <distance>'",
               STYLE);
  array_flag = 1;
  size_array_cols = NCOLS;
  size_array_rows = 0;
  size_array_rows_variable = 1;
  extarray = 0;
  vector_flag = 1;
  size_vector = NVEC;
  extvector = 0;
  array = nullptr;
  vector = new double[size_vector];
  for (int i = 0; i < size_vector; i++) vector[i] = 0.0;
  cells = new RBCCells(lmp, STYLE, groupbit);
}

ComputeRBCClusters::~ComputeRBCClusters()
{
  delete cells;
  delete[] vector;
  memory->destroy(array);
}

void ComputeRBCClusters::init()
{
  cells->init();
  computed_step = -1;
  if (cells->ncells() != nrows) {
    nrows = cells->ncells();
    memory->destroy(array);
    memory->create(array, nrows, size_array_cols, "rbc/clusters:array");
  }
  size_array_rows = nrows;
  if (comm->me == 0) utils::logmesg(lmp, "{}: contact rule {}\n", STYLE, rule.describe);
}

void ComputeRBCClusters::evaluate()
{
  if (computed_step == update->ntimestep) return;
  cells->update_reference();
  RBCGel::Frame fr;
  RBCGel::centroid_gyration(lmp, cells, groupbit, STYLE, fr);
  const int nc = nrows;
  const std::vector<RBCGel::Edge> edges = RBCGel::contacts(lmp, cells, groupbit, STYLE, fr, rule.distance);
  std::vector<std::array<int, 2>> pairs;
  for (const RBCGel::Edge &e : edges) pairs.push_back({e[0], e[1]});
  std::vector<int> sizes;
  const std::vector<int> lab = RBCGel::cluster_labels(nc, pairs, sizes);
  const auto wraps = RBCGel::wrapping(nc, edges, lab, (int) sizes.size());
  bool p[3] = {false, false, false};
  for (const auto &w : wraps[0])
    for (int k = 0; k < 3; k++) p[k] = p[k] || w[k] != 0;
  for (int c = 0; c < nc; c++) {
    array[c][0] = (double) cells->molid[c];
    array[c][1] = lab[c];
    array[c][2] = sizes[lab[c]];
  }
  vector[0] = nc;
  vector[1] = (double) sizes.size();
  vector[2] = sizes[0];
  vector[3] = (double) sizes[0] / nc;
  vector[4] = p[0];
  vector[5] = p[1];
  vector[6] = p[2];
  vector[7] = p[0] && p[1];
  vector[8] = RBCGel::rank(wraps[0]);
  vector[9] = (double) edges.size();
  vector[10] = (double) nc / (double) sizes.size();
  computed_step = update->ntimestep;
}

void ComputeRBCClusters::compute_vector()
{
  invoked_vector = update->ntimestep;
  evaluate();
}

void ComputeRBCClusters::compute_array()
{
  invoked_array = update->ntimestep;
  evaluate();
}
