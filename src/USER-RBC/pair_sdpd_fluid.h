/* -*- c++ -*- ----------------------------------------------------------
   USER-RBC package for LAMMPS: erythrocyte membranes and suspensions.
   This software is distributed under the GNU General Public License.
------------------------------------------------------------------------- */

#ifdef PAIR_CLASS
// clang-format off
PairStyle(sdpd/fluid,PairSDPDFluid);
// clang-format on
#else

#ifndef LMP_PAIR_SDPD_FLUID_H
#define LMP_PAIR_SDPD_FLUID_H

#include "pair.h"

#include <cstdint>
#include <vector>

namespace LAMMPS_NS {

/* Smoothed dissipative particle dynamics (Espanol & Revenga, Phys Rev E 67
   (2003) 026705), isothermal, with the Lucy kernel, summation number
   density and the equation of state p = p0 (d/d0)^alpha - b.

     pair_style sdpd/fluid kBT seed [viscosity total|dissipative]
     pair_coeff I J eta zeta h [eos p0 d0 alpha b]

   With "viscosity total" (the default) eta of a pair of fluid types (both
   with an eos) is the fluid's total shear viscosity: the pair friction is set
   from the dissipative viscosity eta_D that, with the particles' kinetic
   momentum transport, gives eta (shear_viscosity_parts(), calibrated against
   periodic shear flow; pair_sdpd_fluid.cpp).  "viscosity dissipative" uses eta
   as eta_D directly.

   The same class also runs the angular-momentum-conserving variant
   (pair_style sdpd/spin, Mueller, Fedosov & Gompper, J Comp Phys 281 (2015)
   301): spin_flag selects, at compile time of the inner loop, whether the
   relative velocity includes the spin terms and torques are applied.
   Formulas, units and the derivation of the pair friction coefficients:
   pair_sdpd_fluid.cpp and doc/pair_sdpd.rst. */

class PairSDPDFluid : public Pair {
 public:
  PairSDPDFluid(class LAMMPS *);
  ~PairSDPDFluid() override;
  void compute(int, int) override;
  void settings(int, char **) override;
  void coeff(int, char **) override;
  void init_style() override;
  double init_one(int, int) override;
  void write_restart(FILE *) override;
  void read_restart(FILE *) override;
  void write_restart_settings(FILE *) override;
  void read_restart_settings(FILE *) override;
  void write_data(FILE *) override;
  void write_data_all(FILE *) override;
  void *extract(const char *, int &) override;
  double memory_usage() override;

  int pack_forward_comm(int, int *, double *, int, int *) override;
  void unpack_forward_comm(int, int, double *) override;
  int pack_reverse_comm(int, int, double *) override;
  void unpack_reverse_comm(int, int *, double *) override;

  // equation of state of atom type t: pressure p(d) and energy per particle
  // psi(d) = int_{d0}^{d} p(s)/s^2 ds (so that the conservative force is -grad sum_i psi(d_i))
  double pressure(int t, double d) const;
  double eos_energy(int t, double d) const;
  // summation number density of local atoms (valid after a force evaluation)
  const double *number_density() const { return dens; }

  // The viscosity model (file header of pair_sdpd_fluid.cpp): for the effective friction rate
  // B Gamma(eta_D) = s1 eta_D + s0 of a particle and the rate Gamma_C of its conservative
  // collisions, eta = eta_D + n kBT/(s1 eta_D + s0 + Gamma_C).
  struct ViscosityModel {
    double n, m, h, kBT, zeta;    // number density, particle mass, kernel cutoff, thermal energy, bulk viscosity
    double s1, s0;                // B Gamma(eta_D) = s1 eta_D + s0 (effective friction rate of a particle)
    double gamma_c;               // rate of the conservative collisions
    double kinetic(double eta_d) const;                  // eta - eta_D at dissipative viscosity eta_d
    double dissipative(double eta_total) const;          // eta_D for a total eta; < 0 if unreachable
    double minimum() const;                              // smallest total eta over eta_D >= 3 zeta/5
  };
  ViscosityModel viscosity_model(int i, int j) const;    // for the pair types i, j (both with an eos)
  // dissipative viscosity the friction of pair i j uses (valid after init)
  double dissipative_viscosity(int i, int j) const { return eta_d[i][j]; }

 protected:
  const char *style_name;    // "sdpd/fluid" or "sdpd/spin", for messages
  int spin_flag;             // 1: Mueller et al. 2015 spin variant

  double kBT;
  uint32_t seed;
  int visc_total;    // 1: eta of fluid pairs is the total shear viscosity (default), 0: the dissipative one

  // per type pair: input, then derived
  double **eta, **zeta, **cut;
  double **eta_d;    // the dissipative viscosity of the friction (eta itself unless visc_total)
  double **coefW, **coefF, **sqcoefF, **hinv;    // 105/(16 pi h^3), 315/(4 pi h^5), sqrt of it, 1/h
  double **fric_a, **fric_b, **noise_a, **noise_b;
  // per type: equation of state
  int *eos_set;
  double *p0, *d0, *alpha, *bgp;
  int *alpha_int;    // alpha if it is a small positive integer (fast power), else 0

  // per atom: d, and (one 32-byte record per atom, so the force pass touches one cache
  // line per neighbour) pdat[4i..4i+2] = 1/d, sqrt(1/d), p/d^2; only d is communicated,
  // ghosts derive the rest from it
  int nmax;
  double *dens, *pdat;
  int comm_stage;    // what pack/unpack_forward_comm send
  int neigh_check;   // 1 after init: the next compute (the run's setup) measures the neighbours inside h

  // pairs inside the kernel cutoff found by the density pass, reused by the
  // force pass (no second distance test): for list entry ii, pairs
  // pair_first[ii] .. pair_first[ii+1]-1 with neighbour pair_j, distance pair_r
  // and its inverse pair_rinv
  std::vector<int> pair_first, pair_j;
  std::vector<double> pair_r, pair_rinv;
  std::vector<uint32_t> rng_buf;    // Philox counters (min, max tag) and output words of one atom's pairs

  void allocate();
  double type_mass(int t) const;    // mass of type t (per-type, or the mean per-atom mass of its atoms)
  virtual void friction_from_viscosity(double eta_one, double zeta_one, double &a, double &b) const;
  double eos_power(int t, double d) const;
  template <int NEWTON> void density_pass();
  void derive(int i);    // pdat of atom i from dens[i]
  void check_neighbours();    // warn when the mean number of neighbours inside h is below NEIGH_MIN
  template <int SPIN, int NEWTON, int EVFLAG> void force_pass();
};

}    // namespace LAMMPS_NS

#endif
#endif
