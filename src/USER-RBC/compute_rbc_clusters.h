/* -*- c++ -*- ----------------------------------------------------------
   USER-RBC package for LAMMPS: erythrocyte membranes and suspensions.
   This software is distributed under the GNU General Public License.
------------------------------------------------------------------------- */

#ifdef COMPUTE_CLASS
// clang-format off
ComputeStyle(rbc/clusters,ComputeRBCClusters);
// clang-format on
#else

#ifndef LMP_COMPUTE_RBC_CLUSTERS_H
#define LMP_COMPUTE_RBC_CLUSTERS_H

#include "compute.h"

#include "rbc_gel.h"

namespace LAMMPS_NS {

/* Cell clusters by contact and whether the largest wraps the periodic box
   along x, y, z (python/userrbc/gel/percolation.py).  Global vector:
   cells, clusters, largest size, largest fraction, percolates x, y, z, xy,
   wrap dimension, contacts, mean cluster size.  Global array, one row per
   cell: molecule ID, cluster label (0 = largest), its cluster's size. */

class ComputeRBCClusters : public Compute {
 public:
  ComputeRBCClusters(class LAMMPS *, int, char **);
  ~ComputeRBCClusters() override;
  void init() override;
  void compute_vector() override;
  void compute_array() override;
  int lock_length() override { return nrows; }

  static constexpr int NCOLS = 3, NVEC = 11;

 protected:
  class RBCCells *cells;
  RBCGel::ContactRule rule;
  bigint computed_step;
  int nrows;

  void evaluate();
};

}    // namespace LAMMPS_NS

#endif
#endif
