/* -*- c++ -*- ----------------------------------------------------------
   USER-RBC package for LAMMPS: erythrocyte membranes and suspensions.
   This software is distributed under the GNU General Public License.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(rbc/langevin,FixRBCLangevin);
// clang-format on
#else

#ifndef LMP_FIX_RBC_LANGEVIN_H
#define LMP_FIX_RBC_LANGEVIN_H

#include "fix.h"

#include <vector>

namespace LAMMPS_NS {

/* Implicit solvent for cells (doc/fix_rbc_langevin.rst):

     fix ID group rbc/langevin kBT seed gamma GAMMA [internal GAMMA_INT]

   On every atom i of cell c (one molecule ID = one cell, the group's atoms):

     F_i += -gamma v_i + sqrt(2 kBT gamma/dt) xi_i
            -gamma_int u_i + sqrt(2 kBT gamma_int/dt) (P zeta)_i

   u = P v is the atom's velocity less the rigid-body motion of its cell (the translation and rotation that
   fit the cell's velocities best, unweighted least squares about the centroid), P the orthogonal projector
   onto the cell's internal (non-rigid) velocity fields; xi, zeta standard normal, counter-based (seed,
   step, atom ID): the same numbers on any number of ranks and after a restart.  The friction matrix
   gamma I + gamma_int P is symmetric positive semi-definite and the noise has covariance 2 kBT times it,
   so the canonical distribution at kBT is stationary; a rigid motion of a cell feels gamma only: the cells
   translate and rotate with the friction gamma per atom (matched to the Stokes drag by the deck), while
   the internal modes (membrane undulations, heat released by adhesion) are damped by gamma + gamma_int.

   Global vector (intensive): 1 internal temperature (3N - 6 per cell), 2 translational temperature of the
   cells, 3 rotational temperature, each from the velocities at the last post_force (kinetic energies with
   the atoms' masses; exact for cells whose atoms have one mass). */

class FixRBCLangevin : public Fix {
 public:
  FixRBCLangevin(class LAMMPS *, int, char **);
  ~FixRBCLangevin() override;
  int setmask() override;
  void init() override;
  void setup(int) override;
  void post_force(int) override;
  double compute_vector(int) override;
  double memory_usage() override;

 protected:
  double kBT, gamma, gamma_int;
  uint32_t seed;
  class RBCCells *cells;
  std::vector<double> buf, sum, noise;
  // per cell after the reduction: centroid, rigid velocity (V, omega) and rigid noise (Xi, Omega_xi)
  std::vector<double> centroid, vel, omega, xibar, oxi;
  // temperatures of the last post_force: local internal kinetic energy, global rigid ones
  double ke_int_local, ke_trans, ke_rot, dof_int;
  bigint ke_step;
  double out[3];
  bigint out_step;
};

}    // namespace LAMMPS_NS

#endif
#endif
