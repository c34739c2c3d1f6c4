/* -*- c++ -*- ----------------------------------------------------------
   USER-RBC package for LAMMPS: erythrocyte membranes and suspensions.
   This software is distributed under the GNU General Public License.
------------------------------------------------------------------------- */

#ifdef COMPUTE_CLASS
// clang-format off
ComputeStyle(rbc/structure,ComputeRBCStructure);
// clang-format on
#else

#ifndef LMP_COMPUTE_RBC_STRUCTURE_H
#define LMP_COMPUTE_RBC_STRUCTURE_H

#include "compute.h"

#include <vector>

namespace LAMMPS_NS {

/* Spherically averaged structure factor S(q) of the group's atom (membrane
   vertex) density on an nx x ny x nz grid, by FFTW3 (real-to-complex 3d
   transform on rank 0).  Global array, one row per |q| shell: q, S(q),
   number of modes.  Global vector: q of the peak (q > 0), 2 pi / q_peak,
   number of atoms, number of shells. */

class ComputeRBCStructure : public Compute {
 public:
  ComputeRBCStructure(class LAMMPS *, int, char **);
  ~ComputeRBCStructure() override;
  void init() override;
  void compute_vector() override;
  void compute_array() override;
  double memory_usage() override;

 protected:
  int n[3];
  int nbins;
  bigint computed_step;
  std::vector<double> grid, total;    // vertex counts per grid cell: this rank's, the sum (rank 0)
  double *fft_in;
  void *fft_out;    // fftw_complex *
  void *plan;       // fftw_plan
  void evaluate();
  void shells(double &width, double &qmax) const;
};

}    // namespace LAMMPS_NS

#endif
#endif
