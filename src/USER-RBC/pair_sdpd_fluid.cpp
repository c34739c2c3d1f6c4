/* ----------------------------------------------------------------------
   USER-RBC package for LAMMPS: erythrocyte membranes and suspensions.
   This software is distributed under the GNU General Public License.

   Pair styles sdpd/fluid and sdpd/spin: isothermal smoothed dissipative
   particle dynamics.

   References followed (equation numbers of the published versions):
   [ER03] P. Espanol and M. Revenga, Phys. Rev. E 67 (2003) 026705, Sec. IV:
          isothermal SDPD momentum equation
            m dv_i = sum_j (P_i/d_i^2 + P_j/d_j^2) F_ij r_ij dt
                     - sum_j F_ij/(d_i d_j) [a v_ij + b e_ij (e_ij . v_ij)] dt
                     + sum_j (A_ij dW~S_ij + B_ij (1/3) tr(dW_ij) 1) . e_ij
          with a = 5 eta/3 - zeta, b = 5 (zeta + eta/3), F(r) = -W'(r)/r > 0,
          dW~S the symmetric traceless part of an independent 3x3 Wiener
          matrix per pair (dW_ij = dW_ji) and A, B fixed by the
          fluctuation-dissipation theorem (FDT).  Same form as LAMMPS's
          pair sdpd/taitwater/isothermal (DPD-SMOOTH), which has zeta = 0.
   [MFG15] K. Mueller, D. A. Fedosov and G. Gompper, J. Comput. Phys. 281
          (2015) 301 ("SDPD+a"): particle spins w_i; the friction acts on
          u_ij = v_ij + (r_ij/2) x (w_i + w_j), i.e. on the relative velocity
          of the two particles at their midpoint, and each particle receives
          the torque -(1/2) r_ij x F^(non-central)_ij, so that
          sum_i (r_i x F_i + T_i) = 0 pair by pair.
   [SPEC] USER-RBC specification section 4: Lucy kernel, summation density,
          p = p0 (d/d0)^alpha - b.

   Kernel (3d Lucy, cutoff h): W(r) = 105/(16 pi h^3) (1 + 3r/h)(1 - r/h)^3,
   F(r) = -W'(r)/r = 315/(4 pi h^5) (1 - r/h)^2;  d_i = sum_j W(r_ij), j = i
   included.

   Friction coefficients.  Both styles use the pair friction tensor
       gamma_ij = F_ij/(d_i d_j) (a 1 + b e_ij e_ij),
   force on i  = -gamma_ij . u_ij + random,  u_ij = v_ij (sdpd/fluid) or the
   midpoint relative velocity above (sdpd/spin).  The continuum limit
   (sum_j -> d int d^3r, int F r^2 d^3r = 3 int W d^3r = 3) gives
     sdpd/fluid: force density (a/2 + b/10) lap v + (b/5) grad div v
                 => eta = a/2 + b/10, zeta + eta/3 = b/5           [ER03]
                 => a = 5 eta/3 - zeta,  b = 5 zeta + 5 eta/3
     sdpd/spin:  with w = curl(v)/2 the friction sees only the strain rate
                 E, the stress is symmetric, sigma = (a/2 + b/5) E + (b/10) tr E
                 => eta = a/4 + b/10, zeta = (a + b)/6
                 => a = 20 eta/3 - 4 zeta, b = 10 zeta - 20 eta/3   [MFG15]
                 (for b = a this is the 20 eta/7 friction used by the
                 Fedosov group's SDPD codes, with zeta = 20 eta/21).
   gamma_ij is positive semi-definite iff a >= 0 and a + b >= 0, i.e.
   zeta <= 5 eta/3 for both styles (checked in pair_coeff).

   Random force and the number of Gaussians.  [ER03] draw a full 3x3 Wiener
   matrix per pair (9 normals, or 6 for its symmetric part as DPD-SMOOTH
   does) but the force only ever uses the vector X = (A dW~S + B tr(dW)/3 1).e.
   For dW with <dW_ab dW_cd> = d_ac d_bd dt one finds
       <(dW~S e)(dW~S e)^T> = (1/2 1 + 1/6 ee) dt,  <(tr dW/3)^2> = dt/3,
   and the two parts are uncorrelated, so X is a Gaussian vector with
   covariance (A^2/2) 1 + (A^2/6 + B^2/3) ee.  The FDT requires exactly
   2 kBT gamma_ij dt, i.e. A^2 = 4 kBT a F/(d_i d_j), B^2 = 2 kBT (3b - a) F/(d_i d_j)
   (for zeta = 0 this is A = B, the amplitude of DPD-SMOOTH).  A Gaussian
   vector is determined by its covariance, so the same X is produced from
   THREE independent standard normals xi:
       X = sqrt(2 kBT F/(d_i d_j) dt) [ sqrt(a) xi + (sqrt(a+b) - sqrt(a)) (e.xi) e ],
   since (sqrt(a) 1 + c ee)^2 = a 1 + (2 sqrt(a) c + c^2) ee = a 1 + b ee for
   c = sqrt(a+b) - sqrt(a).  The distribution of the random force (and of the
   torques built from it) is identical to that of the 9-normal construction;
   the pair draws one Philox4x32-10 block keyed by (seed, step, min tag,
   max tag) and turns it into the three normals with the ziggurat method
   (RBCRandom::gaussian3_fast), the force on the lower tag gets +X, the other
   -X, so every rank and newton setting applies the same numbers.

   Total shear viscosity ("viscosity total", the default).  The viscosity of
   the pair friction above, eta_D, is the continuum limit of the dissipative
   stress.  Particles also carry momentum by their own motion: the kinetic
   stress sum m dv dv relaxes by the friction with the neighbours, at the rate
   Gamma(eta_D) = (a + b/3) int F d^3r /(n m) = (a + b/3) 10.5/(h^2 n m) of a
   particle moving through resting neighbours (isotropic average of the
   friction tensor; a, b from friction_from_viscosity(eta_D, zeta)), reduced
   by a factor B < 1 because neighbours move with the particle, and by the
   conservative (pressure) forces, at a rate Gamma_C.  A relaxation-time
   (Maxwell) estimate of the kinetic viscosity, rates adding, is
       eta_K = n kBT / (B Gamma(eta_D) + Gamma_C),  eta = eta_D + eta_K,
   with Gamma_C = C_C c_T/h, c_T = sqrt((kBT + dp/dn)/m) the isothermal sound
   speed of the equation of state at n = d0.  B = 0.62 and C_C = 0.293 are
   calibrated against the measured viscosity of periodic (Kolmogorov) shear
   flow at m = 1 and m = 0.1 (n = 3, h = 1.5; examples/sdpd-viscosity), where
   the kinetic part is 37 % and 9 % of eta, and validated within 3 % at that
   resolution (tests/cpp/test_sdpd_viscosity.cpp).  At other resolutions it
   is not: the measured total viscosity is 6.5 % low at n = 4 and 4 % low at
   h = 2 (the friction's structure factor and the kinetic part both depend on
   n h^3), so the style warns when n h^3 differs from 3 x 1.5^3 by > 5 %.  Where the kinetic
   part dominates it underestimates it (m = 1, eta_D = 0.5: 1.24 against the
   measured 1.35), so the style refuses an eta whose kinetic part would be
   more than 40 % of it (KINETIC_FRACTION_MAX).  For a total eta the
   style solves this for eta_D (the larger root of a quadratic) and refuses an
   eta below the model's minimum over eta_D >= 3 zeta/5.  It applies to pairs
   of two types with an equation of state (fluids), with n, m and c_T the
   means of the two types; other pairs (e.g. fluid-membrane friction) use eta
   as eta_D.

   Energy.  The conservative force is -grad U with U = sum_i psi(d_i),
   psi(d) = int_{d0}^{d} p(s)/s^2 ds (p = d^2 dpsi/dd is the EOS), i.e.
   psi = p0/((alpha-1) d0) ((d/d0)^(alpha-1) - 1) + b (1/d - 1/d0)
   (alpha = 1: (p0/d0) ln(d/d0) + b (1/d - 1/d0)).  pe reports U; the
   dissipative and random forces do no conservative work.
------------------------------------------------------------------------- */

#include "pair_sdpd_fluid.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "memory.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "update.h"

#include "rbc_args.h"
#include "rbc_compat.h"
#include "rbc_random.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

using namespace LAMMPS_NS;

static const double MY_PI_ = 3.14159265358979323846;
// the viscosity model's two calibrated constants (file header): B, the friction rate's correlation factor,
// and C_C, the rate of the conservative collisions in units of c_T/h
static const double FRICTION_CORRELATION = 0.62;
static const double CONSERVATIVE_RATE = 0.293;
// the largest kinetic fraction eta_K/eta the model is used at (calibrated at fractions up to 0.37)
static const double KINETIC_FRACTION_MAX = 0.4;
// the resolution the constants are calibrated at: n h^3 of n = 3, h = 1.5
static const double CALIBRATED_NH3 = 3.0 * 1.5 * 1.5 * 1.5;
// fewest neighbours inside h, on average, for which the run goes on without a warning: the decks' fluid
// (n = 3, h = 1.5) has 4/3 pi n h^3 = 42; with fewer than 20 the Lucy-kernel density sum is under-resolved
// (and with h below the particle spacing, about 0, the run blows up within steps)
static const double NEIGH_MIN = 20.0;

/* ---------------------------------------------------------------------- */

PairSDPDFluid::PairSDPDFluid(LAMMPS *_lmp) :
    Pair(_lmp), style_name("sdpd/fluid"), spin_flag(0), kBT(0.0), seed(0), visc_total(1), eta(nullptr),
    zeta(nullptr), cut(nullptr), eta_d(nullptr), coefW(nullptr), coefF(nullptr), sqcoefF(nullptr), hinv(nullptr),
    fric_a(nullptr), fric_b(nullptr), noise_a(nullptr), noise_b(nullptr), eos_set(nullptr),
    p0(nullptr), d0(nullptr), alpha(nullptr), bgp(nullptr), alpha_int(nullptr), nmax(0),
    dens(nullptr), pdat(nullptr), comm_stage(0), neigh_check(0)
{
  single_enable = 0;
  restartinfo = 1;
  writedata = 1;
  manybody_flag = 1;    // energy and pressure depend on the neighbourhood of each atom
  comm_forward = 1;
  comm_reverse = 1;
}

/* ---------------------------------------------------------------------- */

PairSDPDFluid::~PairSDPDFluid()
{
  if (copymode) return;
  memory->destroy(dens);
  memory->destroy(pdat);
  if (allocated) {
    memory->destroy(setflag);
    memory->destroy(cutsq);
    memory->destroy(eta);
    memory->destroy(zeta);
    memory->destroy(cut);
    memory->destroy(eta_d);
    memory->destroy(coefW);
    memory->destroy(coefF);
    memory->destroy(sqcoefF);
    memory->destroy(hinv);
    memory->destroy(fric_a);
    memory->destroy(fric_b);
    memory->destroy(noise_a);
    memory->destroy(noise_b);
    memory->destroy(eos_set);
    memory->destroy(p0);
    memory->destroy(d0);
    memory->destroy(alpha);
    memory->destroy(bgp);
    memory->destroy(alpha_int);
  }
}

/* ---------------------------------------------------------------------- */

void PairSDPDFluid::allocate()
{
  allocated = 1;
  const int n = atom->ntypes + 1;
  memory->create(setflag, n, n, "pair:setflag");
  memory->create(cutsq, n, n, "pair:cutsq");
  memory->create(eta, n, n, "pair:eta");
  memory->create(zeta, n, n, "pair:zeta");
  memory->create(cut, n, n, "pair:cut");
  memory->create(eta_d, n, n, "pair:eta_d");
  memory->create(coefW, n, n, "pair:coefW");
  memory->create(coefF, n, n, "pair:coefF");
  memory->create(sqcoefF, n, n, "pair:sqcoefF");
  memory->create(hinv, n, n, "pair:hinv");
  memory->create(fric_a, n, n, "pair:fric_a");
  memory->create(fric_b, n, n, "pair:fric_b");
  memory->create(noise_a, n, n, "pair:noise_a");
  memory->create(noise_b, n, n, "pair:noise_b");
  memory->create(eos_set, n, "pair:eos_set");
  memory->create(p0, n, "pair:p0");
  memory->create(d0, n, "pair:d0");
  memory->create(alpha, n, "pair:alpha");
  memory->create(bgp, n, "pair:b");
  memory->create(alpha_int, n, "pair:alpha_int");
  for (int i = 0; i < n; i++) {
    eos_set[i] = alpha_int[i] = 0;
    p0[i] = bgp[i] = 0.0;
    d0[i] = alpha[i] = 1.0;
    for (int j = 0; j < n; j++) {
      setflag[i][j] = 0;
      eta[i][j] = zeta[i][j] = cut[i][j] = cutsq[i][j] = eta_d[i][j] = 0.0;
      coefW[i][j] = coefF[i][j] = sqcoefF[i][j] = hinv[i][j] = 0.0;
      fric_a[i][j] = fric_b[i][j] = noise_a[i][j] = noise_b[i][j] = 0.0;
    }
  }
}

/* ----------------------------------------------------------------------
   pair_style sdpd/fluid kBT seed [viscosity total|dissipative]
------------------------------------------------------------------------- */

void PairSDPDFluid::settings(int narg, char **arg)
{
  if (narg != 2 && narg != 4)
    error->all(FLERR,
               "Incorrect number of args for pair_style {}: got {}, expected 2 or 4 (pair_style {} <kBT> <seed> "
               "[viscosity total|dissipative])",
               style_name, narg, style_name);
  visc_total = 1;
  if (narg == 4) {
    if (strcmp(arg[2], "viscosity") != 0)
      error->all(FLERR, "Unknown pair_style {} keyword '{}' (only 'viscosity total|dissipative')", style_name,
                 arg[2]);
    if (strcmp(arg[3], "total") == 0) visc_total = 1;
    else if (strcmp(arg[3], "dissipative") == 0) visc_total = 0;
    else
      error->all(FLERR, "Pair style {}: viscosity must be 'total' or 'dissipative', got '{}'", style_name, arg[3]);
  }
  const std::string ss = std::string("Pair style ") + style_name;
  kBT = RBCArgs::number(FLERR, lmp, ss, "kBT", arg[0], RBCArgs::nonneg());
  seed = (uint32_t) RBCArgs::integer(FLERR, lmp, ss, "seed", arg[1], 1, 4294967295LL);
}

/* ----------------------------------------------------------------------
   pair_coeff I J eta zeta h [eos p0 d0 alpha b]
   eos sets the equation of state of every type T with (T,T) in the range
------------------------------------------------------------------------- */

void PairSDPDFluid::coeff(int narg, char **arg)
{
  const std::string usage = "pair_coeff I J <eta> <zeta> <h> [eos <p0> <d0> <alpha> <b>]";
  if (narg != 5 && narg != 10)
    error->all(FLERR, "Incorrect number of args for pair_style {} coefficients: got {}, expected 5 or 10 ({})",
               style_name, narg, usage);
  if (narg == 10 && strcmp(arg[5], "eos") != 0)
    error->all(FLERR, "Unknown pair_coeff keyword '{}' for pair_style {} (only 'eos' is allowed)", arg[5],
               style_name);
  if (!allocated) allocate();

  int ilo, ihi, jlo, jhi;
  utils::bounds(FLERR, arg[0], 1, atom->ntypes, ilo, ihi, error);
  utils::bounds(FLERR, arg[1], 1, atom->ntypes, jlo, jhi, error);

  const std::string ps = std::string("Pair ") + style_name;
  const double eta_one = RBCArgs::number(FLERR, lmp, ps, "shear viscosity eta", arg[2], RBCArgs::nonneg());
  const double zeta_one = RBCArgs::number(FLERR, lmp, ps, "bulk viscosity zeta", arg[3], RBCArgs::nonneg());
  const double h_one = RBCArgs::number(FLERR, lmp, ps, "kernel cutoff h", arg[4], RBCArgs::positive());
  if (zeta_one > 5.0 / 3.0 * eta_one * (1.0 + 1e-12))
    error->all(FLERR,
               "Pair {}: bulk viscosity zeta = {} exceeds 5/3 eta = {}: the pair friction tensor would not be "
               "positive definite (SDPD requires zeta <= 5 eta/3)",
               style_name, zeta_one, 5.0 / 3.0 * eta_one);

  double p0_one = 0.0, d0_one = 1.0, alpha_one = 1.0, b_one = 0.0;
  const bool with_eos = (narg == 10);
  if (with_eos) {
    p0_one = RBCArgs::number(FLERR, lmp, ps, "eos p0", arg[6], RBCArgs::nonneg());
    d0_one = RBCArgs::number(FLERR, lmp, ps, "eos reference density d0", arg[7], RBCArgs::positive());
    alpha_one = RBCArgs::number(FLERR, lmp, ps, "eos exponent alpha", arg[8], RBCArgs::positive());
    // p(d0) = p0 - b: a negative pressure at the reference density makes the fluid clump
    b_one = RBCArgs::number(FLERR, lmp, ps, fmt::format("eos background pressure b (p(d0) = p0 - b >= 0, p0 = {})", p0_one),
                            arg[9], RBCArgs::interval(0.0, p0_one, false, false));
  }

  int count = 0, eos_count = 0;
  for (int i = ilo; i <= ihi; i++) {
    for (int j = MAX(jlo, i); j <= jhi; j++) {
      eta[i][j] = eta_one;
      zeta[i][j] = zeta_one;
      cut[i][j] = h_one;
      setflag[i][j] = 1;
      count++;
      if (with_eos && i == j) {
        eos_set[i] = 1;
        p0[i] = p0_one;
        d0[i] = d0_one;
        alpha[i] = alpha_one;
        bgp[i] = b_one;
        alpha_int[i] = (alpha_one == std::floor(alpha_one) && alpha_one <= 16.0) ? (int) alpha_one : 0;
        eos_count++;
      }
    }
  }
  if (count == 0) error->all(FLERR, "Incorrect type range '{} {}' for pair_style {} coefficients", arg[0], arg[1], style_name);
  if (with_eos && eos_count == 0)
    error->all(FLERR,
               "Pair {}: 'eos' sets the equation of state of a type and needs a like pair (I I) in the range, "
               "got types {} {}",
               style_name, arg[0], arg[1]);
}

/* ----------------------------------------------------------------------
   viscosities -> pair friction coefficients a, b (see file header)
------------------------------------------------------------------------- */

void PairSDPDFluid::friction_from_viscosity(double eta_one, double zeta_one, double &a, double &b) const
{
  a = 5.0 * eta_one / 3.0 - zeta_one;        // [ER03]
  b = 5.0 * (zeta_one + eta_one / 3.0);
}

/* ----------------------------------------------------------------------
   the viscosity model (file header)
------------------------------------------------------------------------- */

double PairSDPDFluid::ViscosityModel::kinetic(double eta_dis) const
{
  return n * kBT / (s1 * eta_dis + s0 + gamma_c);
}

// the smallest eta_D the model is used at: the friction needs eta_D >= 3 zeta/5, the kinetic part must stay
// below KINETIC_FRACTION_MAX of eta (x >= x_v: f x (s1 x + c1) >= (1 - f) K), and eta(x) = x + K/(s1 x + c1)
// rises only beyond its minimum at s1 x + c1 = sqrt(K s1)
static double smallest_dissipative(double K, double s1, double c1, double zeta)
{
  const double r = KINETIC_FRACTION_MAX / (1.0 - KINETIC_FRACTION_MAX);
  const double xv = (-r * c1 + std::sqrt(r * r * c1 * c1 + 4.0 * r * s1 * K)) / (2.0 * r * s1);
  const double xs = (std::sqrt(K * s1) - c1) / s1;
  return std::max(std::max(xv, xs), 0.6 * zeta);
}

double PairSDPDFluid::ViscosityModel::dissipative(double eta_total) const
{
  // (eta - x)(s1 x + c1) = K  <=>  s1 x^2 + (c1 - eta s1) x + (K - eta c1) = 0, larger root
  const double K = n * kBT, c1 = s0 + gamma_c;
  const double disc = (eta_total * s1 + c1) * (eta_total * s1 + c1) - 4.0 * s1 * K;
  if (disc < 0.0) return -1.0;
  const double x = ((eta_total * s1 - c1) + std::sqrt(disc)) / (2.0 * s1);
  return (x >= smallest_dissipative(K, s1, c1, zeta)) ? x : -1.0;
}

double PairSDPDFluid::ViscosityModel::minimum() const
{
  const double x = smallest_dissipative(n * kBT, s1, s0 + gamma_c, zeta);
  return x + kinetic(x);
}

double PairSDPDFluid::type_mass(int t) const
{
  if (!atom->rmass_flag) return atom->mass ? atom->mass[t] : 1.0;
  double sum[2] = {0.0, 0.0}, all[2];
  for (int k = 0; k < atom->nlocal; k++)
    if (atom->type[k] == t) {
      sum[0] += atom->rmass[k];
      sum[1] += 1.0;
    }
  MPI_Allreduce(sum, all, 2, MPI_DOUBLE, MPI_SUM, world);
  return all[1] > 0.0 ? all[0] / all[1] : 1.0;
}

PairSDPDFluid::ViscosityModel PairSDPDFluid::viscosity_model(int i, int j) const
{
  ViscosityModel vm;
  vm.n = 0.5 * (d0[i] + d0[j]);
  vm.m = 0.5 * (type_mass(i) + type_mass(j));
  vm.h = cut[i][j];
  vm.kBT = kBT;
  vm.zeta = zeta[i][j];
  // friction rate (a + b/3) int F d^3r/(n m), int F d^3r = 4 pi int_0^h F r^2 dr = 10.5/h^2; linear in eta_D
  const double g = 10.5 / (vm.h * vm.h * vm.n * vm.m);
  double a0, b0, a1, b1;
  friction_from_viscosity(0.0, vm.zeta, a0, b0);
  friction_from_viscosity(1.0, vm.zeta, a1, b1);
  vm.s0 = FRICTION_CORRELATION * g * (a0 + b0 / 3.0);
  vm.s1 = FRICTION_CORRELATION * g * (a1 + b1 / 3.0) - vm.s0;
  // isothermal sound speed of the equation of state at n = d0 (mean of the two types)
  auto dpdn = [&](int t) { return alpha[t] * p0[t] / d0[t]; };
  const double cT = std::sqrt((kBT + 0.5 * (dpdn(i) + dpdn(j))) / vm.m);
  vm.gamma_c = CONSERVATIVE_RATE * cT / vm.h;
  return vm;
}

/* ---------------------------------------------------------------------- */

void PairSDPDFluid::init_style()
{
  if (domain->dimension != 3)
    error->all(FLERR, "Pair style {} requires a 3d simulation (3d Lucy kernel)", style_name);
  if (!atom->tag_enable)
    error->all(FLERR, "Pair style {} requires atom IDs: its noise is keyed by them", style_name);
  if (!comm->ghost_velocity)
    error->all(FLERR,
               "Pair style {} requires ghost atoms to carry velocities: add 'comm_modify vel yes' to the input",
               style_name);
  if (spin_flag && (!atom->omega_flag || !atom->torque_flag))
    error->all(FLERR,
               "Pair style {} requires per-atom omega and torque (e.g. atom_style sphere, integrated with fix "
               "nve/sphere)",
               style_name);
  RBCCompat::request_neighbors(neighbor, this, instance_me, false);
  neigh_check = 1;
}

/* ---------------------------------------------------------------------- */

double PairSDPDFluid::init_one(int i, int j)
{
  if (setflag[i][j] == 0)
    error->all(FLERR, "Pair {} coefficients for type pair {} {} are not set (no mixing: give 'pair_coeff {} {} ...')",
               style_name, i, j, i, j);
  const double h = cut[i][j];
  RBCArgs::cutoff_fits_box(FLERR, lmp, std::string("Pair ") + style_name, i, j, h);
  double ed = eta[i][j];
  if (visc_total && eos_set[i] && eos_set[j] && eta[i][j] > 0.0) {
    const ViscosityModel vm = viscosity_model(i, j);
    ed = vm.dissipative(eta[i][j]);
    if (!(ed >= 0.0))
      error->all(FLERR,
                 "Pair {}: shear viscosity eta = {} of types {} {} is below the smallest total viscosity this fluid "
                 "can be given, {:.4g}: {} (number density {:.4g}, "
                 "particle mass {:.4g}, h = {:.4g}, kBT = {:.4g}). Lower the particle mass or kBT, raise the number "
                 "density or h, or give the friction's own viscosity with 'pair_style {} ... viscosity dissipative'",
                 style_name, eta[i][j], i, j, vm.minimum(),
                 zeta[i][j] > 0.0 && vm.minimum() <= 0.6 * zeta[i][j] + vm.kinetic(0.6 * zeta[i][j]) * (1 + 1e-12)
                     ? fmt::format("the smallest friction that zeta = {} allows (eta_D >= 3 zeta/5 = "
                                   "{:.4g}) plus the particles' kinetic momentum transport exceed it",
                                   zeta[i][j], 0.6 * zeta[i][j])
                                  : fmt::format("its particles' kinetic momentum transport would be more than {:g} % "
                                                "of it, beyond the calibration of the viscosity model",
                                                100 * KINETIC_FRACTION_MAX),
                 vm.n, vm.m, vm.h, vm.kBT, style_name);
    // the model's constants are calibrated at n h^3 = 3 x 1.5^3 (the suspension decks' resolution)
    const double nh3 = vm.n * vm.h * vm.h * vm.h;
    if (comm->me == 0 && ed != eta_d[i][j] && spin_flag)
      error->warning(FLERR,
                     "Pair {} types {} {}: the total-viscosity model is calibrated with pair sdpd/fluid, not with the "
                     "spin friction of sdpd/spin: measure the viscosity (examples/sdpd-viscosity), or give the "
                     "friction's own with 'viscosity dissipative'",
                     style_name, i, j);
    if (comm->me == 0 && ed != eta_d[i][j] && std::fabs(nh3 / CALIBRATED_NH3 - 1.0) > 0.05)
      error->warning(FLERR,
                     "Pair {} types {} {}: the total-viscosity model is calibrated at n h^3 = {:.4g} (n = 3, h = 1.5); "
                     "here n h^3 = {:.4g}, where the total viscosity can be off by several % (measured: -6.5 % at "
                     "n = 4, -4 % at h = 2; examples/sdpd-viscosity/README.md): measure it",
                     style_name, i, j, CALIBRATED_NH3, nh3);
    if (comm->me == 0 && ed != eta_d[i][j])
      utils::logmesg(lmp,
                     "Pair {} types {} {}: total shear viscosity {} = dissipative {:.6g} + kinetic {:.4g} (n = {:.4g}, "
                     "m = {:.4g}, h = {:.4g}, kBT = {:.4g}; smallest reachable {:.4g})\n",
                     style_name, i, j, eta[i][j], ed, eta[i][j] - ed, vm.n, vm.m, vm.h, vm.kBT, vm.minimum());
  }
  eta_d[i][j] = eta_d[j][i] = ed;
  double a, b;
  friction_from_viscosity(ed, zeta[i][j], a, b);
  if (a < 0.0) a = 0.0;    // zeta = 5/3 eta up to round-off
  const double apb = (a + b > 0.0) ? a + b : 0.0;
  const double val[11] = {eta[i][j],
                          zeta[i][j],
                          h,
                          105.0 / (16.0 * MY_PI_ * h * h * h),
                          315.0 / (4.0 * MY_PI_ * h * h * h * h * h),
                          std::sqrt(315.0 / (4.0 * MY_PI_ * h * h * h * h * h)),
                          1.0 / h,
                          a,
                          b,
                          std::sqrt(a),
                          std::sqrt(apb) - std::sqrt(a)};
  double **arr[11] = {eta, zeta, cut, coefW, coefF, sqcoefF, hinv, fric_a, fric_b, noise_a, noise_b};
  for (int k = 0; k < 11; k++) arr[k][i][j] = arr[k][j][i] = val[k];
  return h;
}

/* ---------------------------------------------------------------------- */

double PairSDPDFluid::eos_power(int t, double d) const
{
  const double x = d / d0[t];
  const int n = alpha_int[t];
  if (n > 0) {
    double y = x;
    for (int k = 1; k < n; k++) y *= x;
    return y;
  }
  return std::pow(x, alpha[t]);
}

double PairSDPDFluid::pressure(int t, double d) const
{
  if (!eos_set[t]) return 0.0;
  return p0[t] * eos_power(t, d) - bgp[t];
}

double PairSDPDFluid::eos_energy(int t, double d) const
{
  if (!eos_set[t]) return 0.0;
  const double back = bgp[t] * (1.0 / d - 1.0 / d0[t]);
  if (alpha[t] == 1.0) return p0[t] / d0[t] * std::log(d / d0[t]) + back;
  // (d/d0)^(alpha-1) = (d/d0)^alpha d0/d
  return p0[t] / ((alpha[t] - 1.0) * d0[t]) * (eos_power(t, d) * d0[t] / d - 1.0) + back;
}

/* ----------------------------------------------------------------------
   r[k] <- sqrt(r[k]), rinv[k] <- 1/r[k] for k < n: packed sqrt and division
   (AVX on CPUs that have it, else SSE2; IEEE sqrt and division are correctly
   rounded, so every path gives the same numbers as std::sqrt and 1.0/r)
------------------------------------------------------------------------- */

#if defined(__GNUC__) && defined(__x86_64__)
typedef double rbc_v2df __attribute__((vector_size(16)));
typedef double rbc_v4df __attribute__((vector_size(32)));
__attribute__((target("avx2"))) static void sqrt_and_inverse_avx2(double *r, double *rinv, int n)
{
  int k = 0;
  for (; k + 4 <= n; k += 4) {
    rbc_v4df v;
    __builtin_memcpy(&v, r + k, 32);
    v = __builtin_ia32_sqrtpd256(v);
    const rbc_v4df one = {1.0, 1.0, 1.0, 1.0};
    const rbc_v4df iv = one / v;
    __builtin_memcpy(r + k, &v, 32);
    __builtin_memcpy(rinv + k, &iv, 32);
  }
  for (; k < n; k++) {
    r[k] = __builtin_sqrt(r[k]);
    rinv[k] = 1.0 / r[k];
  }
}
static void sqrt_and_inverse(double *r, double *rinv, int n)
{
  static const bool avx2 = __builtin_cpu_supports("avx2");
  if (avx2) {
    sqrt_and_inverse_avx2(r, rinv, n);
    return;
  }
  int k = 0;
  for (; k + 2 <= n; k += 2) {
    rbc_v2df v;
    __builtin_memcpy(&v, r + k, 16);
    v = __builtin_ia32_sqrtpd(v);
    const rbc_v2df one = {1.0, 1.0};
    const rbc_v2df iv = one / v;
    __builtin_memcpy(r + k, &v, 16);
    __builtin_memcpy(rinv + k, &iv, 16);
  }
  for (; k < n; k++) {
    r[k] = std::sqrt(r[k]);
    rinv[k] = 1.0 / r[k];
  }
}
#else
static void sqrt_and_inverse(double *r, double *rinv, int n)
{
  for (int k = 0; k < n; k++) {
    r[k] = std::sqrt(r[k]);
    rinv[k] = 1.0 / r[k];
  }
}
#endif

void PairSDPDFluid::derive(int i)
{
  const double d = dens[i];
  double *p = pdat + 4 * (bigint) i;
  const double di = 1.0 / d;
  p[0] = di;
  p[1] = std::sqrt(di);
  p[2] = pressure(atom->type[i], d) * di * di;
  p[3] = 0.0;
}

/* ----------------------------------------------------------------------
   first pass: summation density, EOS, forward communication to ghosts
------------------------------------------------------------------------- */

template <int NEWTON> void PairSDPDFluid::density_pass()
{
  double **x = atom->x;
  int *type = atom->type;
  const int nlocal = atom->nlocal;
  const int nall = nlocal + atom->nghost;
  const int newton_pair = force->newton_pair;

  const int inum = list->inum;
  int *ilist = list->ilist;
  int *numneigh = list->numneigh;
  int **firstneigh = list->firstneigh;

  const int nzero = newton_pair ? nall : nlocal;
  for (int i = 0; i < nzero; i++) dens[i] = 0.0;

  // room for every listed neighbour (the pairs inside the cutoff are a subset)
  bigint nlisted = 0;
  for (int ii = 0; ii < inum; ii++) nlisted += numneigh[ilist[ii]];
  if ((bigint) pair_j.size() < nlisted + 8) {
    pair_j.resize(nlisted + nlisted / 8 + 16);
    pair_r.resize(pair_j.size());
    pair_rinv.resize(pair_j.size());
  }
  pair_first.resize(inum + 1);
  int *pj = pair_j.data();
  double *pr = pair_r.data(), *pri = pair_rinv.data();
  int npair = 0;

  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    const double xtmp = x[i][0], ytmp = x[i][1], ztmp = x[i][2];
    const int itype = type[i];
    const double *cutsqi = cutsq[itype], *hinvi = hinv[itype], *coefWi = coefW[itype];
    const int *jlist = firstneigh[i];
    const int jnum = numneigh[i];
    const int first = npair;
    pair_first[ii] = first;
    // (1) the pairs inside the cutoff, branch-free: about 40 % of the listed neighbours
    // lie in the skin, a coin flip for the branch predictor; every entry is written, the
    // counter advances only for pairs inside
    for (int jj = 0; jj < jnum; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      const double delx = xtmp - x[j][0], dely = ytmp - x[j][1], delz = ztmp - x[j][2];
      const double rsq = delx * delx + dely * dely + delz * delz;
      const int inside = (rsq < cutsqi[type[j]]) & (rsq > 0.0);
      pj[npair] = j;
      pr[npair] = rsq;
      npair += inside;
    }
    // (2) r and 1/r of those pairs, several at a time
    sqrt_and_inverse(pr + first, pri + first, npair - first);
    // (3) kernel sums, in list order
    double di = 0.0;
    for (int k = first; k < npair; k++) {
      const int j = pj[k];
      const int jtype = type[j];
      const double q = pr[k] * hinvi[jtype];
      const double omq = 1.0 - q;
      const double w = coefWi[jtype] * (1.0 + 3.0 * q) * omq * omq * omq;
      di += w;
      if (NEWTON || j < nlocal) dens[j] += w;
    }
    dens[i] += di;
  }
  pair_first[inum] = npair;

  if (newton_pair) {
    comm_stage = 0;
    RBCCompat::reverse_comm_pair(comm, this);
  }

  for (int i = 0; i < nlocal; i++) {
    const int t = type[i];
    const double d = dens[i] + coefW[t][t];    // self term W(0)
    dens[i] = d;
    derive(i);
    if (eflag_either) {
      const double e = eos_energy(t, d);
      if (eflag_global) eng_vdwl += e;
      if (eflag_atom) eatom[i] += e;
    }
  }

  comm_stage = 1;
  RBCCompat::forward_comm_pair(comm, this);
}

/* ----------------------------------------------------------------------
   second pass: conservative + dissipative + random forces (+ torques)
------------------------------------------------------------------------- */

template <int SPIN, int NEWTON, int EVFLAG> void PairSDPDFluid::force_pass()
{
  double **x = atom->x;
  double **v = atom->v;
  double **f = atom->f;
  double **omega = SPIN ? atom->omega : nullptr;
  double **torque = SPIN ? atom->torque : nullptr;
  int *type = atom->type;
  tagint *tag = atom->tag;
  const int nlocal = atom->nlocal;
  const bigint step = update->ntimestep;
  const bool noise = kBT > 0.0;
  const double noise_scale = noise ? std::sqrt(2.0 * kBT / update->dt) : 0.0;
  const uint32_t step32 = (uint32_t) step;
  const RBCRandom::ZigguratTables &zt = RBCRandom::ziggurat_tables();

  const int inum = list->inum;
  int *ilist = list->ilist;
  const int *pj = pair_j.data();
  const double *pr = pair_r.data(), *pri = pair_rinv.data();

  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    const int kfirst = pair_first[ii], klast = pair_first[ii + 1];
    const tagint tagi = tag[i];

    // the Philox blocks of all pairs of atom i first, in one batch (eight counters at a
    // time on AVX2 CPUs, identical numbers either way); the ziggurat transform to three
    // normals is done pair by pair in the force loop
    const int nk = klast - kfirst;
    uint32_t *lo = nullptr, *hi = nullptr, *w[4] = {nullptr, nullptr, nullptr, nullptr};
    const uint32_t ti = (uint32_t) tagi;
    if (noise) {
      const int nb = nk + 32;    // room for the batch padding (multiple of 16)
      if ((int) rng_buf.size() < 6 * nb) rng_buf.resize(6 * (nb + 32));
      const int stride = (int) rng_buf.size() / 6;
      lo = rng_buf.data();
      hi = lo + stride;
      for (int q = 0; q < 4; q++) w[q] = hi + (q + 1) * stride;
      for (int k = 0; k < nk; k++) {
        const uint32_t tj = (uint32_t) tag[pj[kfirst + k]];
        lo[k] = ti < tj ? ti : tj;
        hi[k] = ti < tj ? tj : ti;
      }
      RBCRandom::philox_batch(seed, RBCRandom::SALT_SDPD, step32, 0u, nk, lo, hi, w);
      // the loop below indexes them by k = kfirst..klast-1
      lo -= kfirst;
      hi -= kfirst;
      for (int q = 0; q < 4; q++) w[q] -= kfirst;
    }

    const double xtmp = x[i][0], ytmp = x[i][1], ztmp = x[i][2];
    const double vxi = v[i][0], vyi = v[i][1], vzi = v[i][2];
    double wxi = 0.0, wyi = 0.0, wzi = 0.0;
    if (SPIN) {
      wxi = omega[i][0];
      wyi = omega[i][1];
      wzi = omega[i][2];
    }
    const int itype = type[i];
    const double dinvi = pdat[4 * i], sdinvi = pdat[4 * i + 1], pfaci = pdat[4 * i + 2];
    const double *hinvi = hinv[itype], *coefFi = coefF[itype];
    const double *sqcoefFi = sqcoefF[itype], *fai = fric_a[itype], *fbi = fric_b[itype];
    const double *nai = noise_a[itype], *nbi = noise_b[itype];
    double fxi = 0.0, fyi = 0.0, fzi = 0.0, txi = 0.0, tyi = 0.0, tzi = 0.0;

    for (int k = kfirst; k < klast; k++) {
      const int j = pj[k];
      const double r = pr[k], rinv = pri[k];
      const double delx = xtmp - x[j][0], dely = ytmp - x[j][1], delz = ztmp - x[j][2];
      const int jtype = type[j];

      const double ex = delx * rinv, ey = dely * rinv, ez = delz * rinv;
      const double omq = 1.0 - r * hinvi[jtype];
      const double F = coefFi[jtype] * omq * omq;    // -W'(r)/r
      const double *pdj = pdat + 4 * j;
      const double g = F * dinvi * pdj[0];            // F/(d_i d_j)

      const double dvx = vxi - v[j][0], dvy = vyi - v[j][1], dvz = vzi - v[j][2];
      const double ev = ex * dvx + ey * dvy + ez * dvz;
      double ux = dvx, uy = dvy, uz = dvz;
      if (SPIN) {
        // midpoint relative velocity v_ij + (r_ij/2) x (w_i + w_j)   [MFG15]
        const double sx = wxi + omega[j][0], sy = wyi + omega[j][1], sz = wzi + omega[j][2];
        ux += 0.5 * (dely * sz - delz * sy);
        uy += 0.5 * (delz * sx - delx * sz);
        uz += 0.5 * (delx * sy - dely * sx);
      }

      // force on i = fe e + fn:  fe = conservative + central friction/noise,
      // fn = -g a u + isotropic noise (its component along e does not matter for the torque)
      double fe = (pfaci + pdj[2]) * F * r - g * fbi[jtype] * ev;
      const double ga = g * fai[jtype];
      double fnx = -ga * ux, fny = -ga * uy, fnz = -ga * uz;
      if (noise) {
        // the pair's three normals; +X on the lower tag, -X on the higher (the sign is
        // folded into the amplitude, branch-free: the order is random)
        double xi[3];
        RBCRandom::gaussian3_from_block(zt, seed, RBCRandom::SALT_SDPD, step32, lo[k], hi[k], w[0][k], w[1][k],
                                        w[2][k], w[3][k], xi);
        const double sgn = 1.0 - 2.0 * (double) (lo[k] != ti);
        const double sig = noise_scale * sqcoefFi[jtype] * omq * sdinvi * pdj[1] * sgn;    // sqrt(2 kBT g / dt)
        const double exi = ex * xi[0] + ey * xi[1] + ez * xi[2];
        fe += sig * nbi[jtype] * exi;
        const double sa = sig * nai[jtype];
        fnx += sa * xi[0];
        fny += sa * xi[1];
        fnz += sa * xi[2];
      }
      const double fx = fe * ex + fnx, fy = fe * ey + fny, fz = fe * ez + fnz;

      fxi += fx;
      fyi += fy;
      fzi += fz;
      if (NEWTON || j < nlocal) {
        f[j][0] -= fx;
        f[j][1] -= fy;
        f[j][2] -= fz;
      }
      if (SPIN) {
        // T_i = T_j = -(1/2) r_ij x fn: cancels the orbital torque r_ij x f of the pair
        const double tx = -0.5 * (dely * fnz - delz * fny);
        const double ty = -0.5 * (delz * fnx - delx * fnz);
        const double tz = -0.5 * (delx * fny - dely * fnx);
        txi += tx;
        tyi += ty;
        tzi += tz;
        if (NEWTON || j < nlocal) {
          torque[j][0] += tx;
          torque[j][1] += ty;
          torque[j][2] += tz;
        }
      }
      if (EVFLAG) ev_tally_xyz(i, j, nlocal, NEWTON, 0.0, 0.0, fx, fy, fz, delx, dely, delz);
    }
    f[i][0] += fxi;
    f[i][1] += fyi;
    f[i][2] += fzi;
    if (SPIN) {
      torque[i][0] += txi;
      torque[i][1] += tyi;
      torque[i][2] += tzi;
    }
  }
}

/* ---------------------------------------------------------------------- */

void PairSDPDFluid::compute(int eflag, int vflag)
{
  ev_init(eflag, vflag);

  if (atom->nmax > nmax) {
    memory->destroy(dens);
    memory->destroy(pdat);
    nmax = atom->nmax;
    memory->create(dens, nmax, "pair:dens");
    memory->create(pdat, 4 * (bigint) nmax, "pair:pdat");
  }

  if (force->newton_pair)
    density_pass<1>();
  else
    density_pass<0>();
  if (neigh_check) check_neighbours();

  const int newton = force->newton_pair ? 1 : 0;
  const int ev = evflag ? 1 : 0;
  const int key = 4 * spin_flag + 2 * newton + ev;
  switch (key) {
    case 0: force_pass<0, 0, 0>(); break;
    case 1: force_pass<0, 0, 1>(); break;
    case 2: force_pass<0, 1, 0>(); break;
    case 3: force_pass<0, 1, 1>(); break;
    case 4: force_pass<1, 0, 0>(); break;
    case 5: force_pass<1, 0, 1>(); break;
    case 6: force_pass<1, 1, 0>(); break;
    default: force_pass<1, 1, 1>(); break;
  }

  if (vflag_fdotr) virial_fdotr_compute();
  RBCArgs::forces_finite(FLERR, lmp, std::string("Pair ") + style_name);
}

/* ----------------------------------------------------------------------
   at the first compute of a run (its setup): the mean number of neighbours
   inside the kernel cutoff, measured on the pairs of the density pass
   (each pair counts for both atoms: once per rank that lists it with a
   ghost and newton off, twice otherwise); a warning below NEIGH_MIN
------------------------------------------------------------------------- */

void PairSDPDFluid::check_neighbours()
{
  neigh_check = 0;
  const int nlocal = atom->nlocal;
  const int npair = pair_first.empty() ? 0 : pair_first[list->inum];
  const int *pj = pair_j.data();
  double cnt[2] = {0.0, (double) list->inum}, all[2];
  for (int k = 0; k < npair; k++) cnt[0] += (force->newton_pair || pj[k] < nlocal) ? 2.0 : 1.0;
  MPI_Allreduce(cnt, all, 2, MPI_DOUBLE, MPI_SUM, world);
  if (all[1] <= 0.0) return;
  const double mean = all[0] / all[1];
  double hmax = 0.0;
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++)
      if (setflag[i][j]) hmax = std::max(hmax, cut[i][j]);
  if (comm->me == 0 && mean < NEIGH_MIN)
    error->warning(FLERR,
                   "Pair {}: on average {:.3g} neighbours lie inside the kernel cutoff h (largest h = {}), fewer "
                   "than {:g}: the SDPD density sum is under-resolved (the decks' fluid, n = 3 and h = 1.5, has "
                   "42); raise h or the number density",
                   style_name, mean, hmax, NEIGH_MIN);
}

/* ---------------------------------------------------------------------- */

int PairSDPDFluid::pack_forward_comm(int n, int *list_, double *buf, int /*pbc_flag*/, int * /*pbc*/)
{
  int m = 0;
  for (int k = 0; k < n; k++) buf[m++] = dens[list_[k]];
  return m;
}

void PairSDPDFluid::unpack_forward_comm(int n, int first, double *buf)
{
  int m = 0;
  const int last = first + n;
  for (int i = first; i < last; i++) {
    dens[i] = buf[m++];
    derive(i);    // the same arithmetic as on the owner: identical numbers
  }
}

int PairSDPDFluid::pack_reverse_comm(int n, int first, double *buf)
{
  int m = 0;
  const int last = first + n;
  for (int i = first; i < last; i++) buf[m++] = dens[i];
  return m;
}

void PairSDPDFluid::unpack_reverse_comm(int n, int *list_, double *buf)
{
  for (int k = 0; k < n; k++) dens[list_[k]] += buf[k];
}

/* ---------------------------------------------------------------------- */

void PairSDPDFluid::write_restart_settings(FILE *fp)
{
  fwrite(&kBT, sizeof(double), 1, fp);
  fwrite(&seed, sizeof(uint32_t), 1, fp);
  fwrite(&visc_total, sizeof(int), 1, fp);
}

void PairSDPDFluid::read_restart_settings(FILE *fp)
{
  if (comm->me == 0) {
    utils::sfread(FLERR, &kBT, sizeof(double), 1, fp, nullptr, error);
    utils::sfread(FLERR, &seed, sizeof(uint32_t), 1, fp, nullptr, error);
    utils::sfread(FLERR, &visc_total, sizeof(int), 1, fp, nullptr, error);
  }
  MPI_Bcast(&kBT, 1, MPI_DOUBLE, 0, world);
  MPI_Bcast(&seed, 1, MPI_UINT32_T, 0, world);
  MPI_Bcast(&visc_total, 1, MPI_INT, 0, world);
}

void PairSDPDFluid::write_restart(FILE *fp)
{
  write_restart_settings(fp);
  const int n = atom->ntypes;
  for (int i = 1; i <= n; i++)
    for (int j = i; j <= n; j++) {
      fwrite(&setflag[i][j], sizeof(int), 1, fp);
      if (setflag[i][j]) {
        fwrite(&eta[i][j], sizeof(double), 1, fp);
        fwrite(&zeta[i][j], sizeof(double), 1, fp);
        fwrite(&cut[i][j], sizeof(double), 1, fp);
      }
    }
  fwrite(&eos_set[1], sizeof(int), n, fp);
  fwrite(&p0[1], sizeof(double), n, fp);
  fwrite(&d0[1], sizeof(double), n, fp);
  fwrite(&alpha[1], sizeof(double), n, fp);
  fwrite(&bgp[1], sizeof(double), n, fp);
}

void PairSDPDFluid::read_restart(FILE *fp)
{
  read_restart_settings(fp);
  allocate();
  const int n = atom->ntypes;
  const int me = comm->me;
  for (int i = 1; i <= n; i++)
    for (int j = i; j <= n; j++) {
      if (me == 0) utils::sfread(FLERR, &setflag[i][j], sizeof(int), 1, fp, nullptr, error);
      MPI_Bcast(&setflag[i][j], 1, MPI_INT, 0, world);
      if (setflag[i][j]) {
        if (me == 0) {
          utils::sfread(FLERR, &eta[i][j], sizeof(double), 1, fp, nullptr, error);
          utils::sfread(FLERR, &zeta[i][j], sizeof(double), 1, fp, nullptr, error);
          utils::sfread(FLERR, &cut[i][j], sizeof(double), 1, fp, nullptr, error);
        }
        MPI_Bcast(&eta[i][j], 1, MPI_DOUBLE, 0, world);
        MPI_Bcast(&zeta[i][j], 1, MPI_DOUBLE, 0, world);
        MPI_Bcast(&cut[i][j], 1, MPI_DOUBLE, 0, world);
      }
    }
  if (me == 0) {
    utils::sfread(FLERR, &eos_set[1], sizeof(int), n, fp, nullptr, error);
    utils::sfread(FLERR, &p0[1], sizeof(double), n, fp, nullptr, error);
    utils::sfread(FLERR, &d0[1], sizeof(double), n, fp, nullptr, error);
    utils::sfread(FLERR, &alpha[1], sizeof(double), n, fp, nullptr, error);
    utils::sfread(FLERR, &bgp[1], sizeof(double), n, fp, nullptr, error);
  }
  MPI_Bcast(&eos_set[1], n, MPI_INT, 0, world);
  MPI_Bcast(&p0[1], n, MPI_DOUBLE, 0, world);
  MPI_Bcast(&d0[1], n, MPI_DOUBLE, 0, world);
  MPI_Bcast(&alpha[1], n, MPI_DOUBLE, 0, world);
  MPI_Bcast(&bgp[1], n, MPI_DOUBLE, 0, world);
  for (int t = 1; t <= n; t++)
    alpha_int[t] = (alpha[t] == std::floor(alpha[t]) && alpha[t] <= 16.0) ? (int) alpha[t] : 0;
}

/* ----------------------------------------------------------------------
   data files: same syntax as pair_coeff
------------------------------------------------------------------------- */

void PairSDPDFluid::write_data(FILE *fp)
{
  for (int i = 1; i <= atom->ntypes; i++) {
    std::string line = fmt::format("{} {:.17g} {:.17g} {:.17g}", i, eta[i][i], zeta[i][i], cut[i][i]);
    if (eos_set[i]) line += fmt::format(" eos {:.17g} {:.17g} {:.17g} {:.17g}", p0[i], d0[i], alpha[i], bgp[i]);
    fprintf(fp, "%s\n", line.c_str());
  }
}

void PairSDPDFluid::write_data_all(FILE *fp)
{
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++) {
      std::string line = fmt::format("{} {} {:.17g} {:.17g} {:.17g}", i, j, eta[i][j], zeta[i][j], cut[i][j]);
      if (i == j && eos_set[i])
        line += fmt::format(" eos {:.17g} {:.17g} {:.17g} {:.17g}", p0[i], d0[i], alpha[i], bgp[i]);
      fprintf(fp, "%s\n", line.c_str());
    }
}

/* ---------------------------------------------------------------------- */

void *PairSDPDFluid::extract(const char *str, int &dim)
{
  dim = 2;
  if (strcmp(str, "cut") == 0) return (void *) cut;
  if (strcmp(str, "eta") == 0) return (void *) eta;
  if (strcmp(str, "zeta") == 0) return (void *) zeta;
  dim = 0;
  if (strcmp(str, "kBT") == 0) return (void *) &kBT;
  return nullptr;
}

double PairSDPDFluid::memory_usage()
{
  double bytes = Pair::memory_usage();
  bytes += 5.0 * nmax * sizeof(double);
  return bytes;
}
