/* -*- c++ -*- ----------------------------------------------------------
   USER-RBC package for LAMMPS: erythrocyte membranes and suspensions.
   This software is distributed under the GNU General Public License.
------------------------------------------------------------------------- */

#ifdef COMPUTE_CLASS
// clang-format off
ComputeStyle(rbc/pores,ComputeRBCPores);
// clang-format on
#else

#ifndef LMP_COMPUTE_RBC_PORES_H
#define LMP_COMPUTE_RBC_PORES_H

#include "compute.h"

#include "rbc_gel.h"

namespace LAMMPS_NS {

/* Pore sizes of the suspension: chords of straight lines along x and y in
   xy slices, outside every cell and outside the contact gaps between two
   different cells (python/userrbc/gel/pores.py).  Global vector (NVEC
   values, doc/compute_rbc_pores.rst): mean chord length, chords, lines
   that meet no cell, ...  Global array, one row per histogram bin: bin
   centre, probability density, count. */

class ComputeRBCPores : public Compute {
 public:
  ComputeRBCPores(class LAMMPS *, int, char **);
  ~ComputeRBCPores() override;
  void init() override;
  void compute_vector() override;
  void compute_array() override;
  double memory_usage() override;

  static constexpr int NCOLS = 3, NVEC = 18;

 protected:
  class RBCCells *cells;
  int nslices, nlines, nbins;
  double gap, gap_spacing, gap_resolution, hmax;
  int checked;
  bigint computed_step;
  RBCGel::Mesh mesh;
  double mem;

  void evaluate();
};

}    // namespace LAMMPS_NS

#endif
#endif
