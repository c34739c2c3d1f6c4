/* -*- c++ -*- ----------------------------------------------------------
   USER-RBC package for LAMMPS: erythrocyte membranes and suspensions.
   This software is distributed under the GNU General Public License.
------------------------------------------------------------------------- */

#ifdef COMPUTE_CLASS
// clang-format off
ComputeStyle(rbc/shape,ComputeRBCShape);
// clang-format on
#else

#ifndef LMP_COMPUTE_RBC_SHAPE_H
#define LMP_COMPUTE_RBC_SHAPE_H

#include "compute.h"

#include "rbc_gel.h"

namespace LAMMPS_NS {

/* Per-cell shape (gyration tensor by Eigen: eigenvalues, radius of
   gyration, asphericity, acylindricity, relative shape anisotropy, disc
   axis) and rouleau order (face-to-face neighbours among contacting cells,
   rouleau sizes, nematic order), as python/userrbc/gel/shape.py.
   Global array, one row per cell (sorted by molecule ID): molecule ID,
   lambda1..3, Rg, b, c, kappa2, axis x y z, centroid x y z (in the box),
   face-to-face neighbours, rouleau size.  Global vector: see the doc page. */

class ComputeRBCShape : public Compute {
 public:
  ComputeRBCShape(class LAMMPS *, int, char **);
  ~ComputeRBCShape() override;
  void init() override;
  void compute_vector() override;
  void compute_array() override;
  int lock_length() override { return nrows; }

  static constexpr int NCOLS = 16, NVEC = 13;

 protected:
  class RBCCells *cells;
  RBCGel::ContactRule rule;
  double max_angle;    // degrees
  bigint computed_step;
  int nrows;

  void evaluate();
};

}    // namespace LAMMPS_NS

#endif
#endif
