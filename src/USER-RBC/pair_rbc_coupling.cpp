/* ----------------------------------------------------------------------
   USER-RBC package for LAMMPS: erythrocyte membranes and suspensions.
   This software is distributed under the GNU General Public License.

   Pair style rbc/coupling: viscous fluid-membrane coupling by DPD
   dissipative + random central forces (Fedosov, Caswell & Karniadakis,
   Biophys J 98 (2010) 2215).

   Friction for no slip (our derivation, same construction as Fedosov et
   al.): a plane of vertices at z = 0 with area density rho_m, fluid of
   number density n in z > 0 with the linear shear profile v = gdot z x^.
   A vertex at the origin feels the mean dissipative force

     F_x = n gamma int_{z>0} w(r) (e.v) e_x dV = n gamma gdot int_{z>0} w(r) z x^2/r^2 dV
         = n gamma gdot [int_0^rc w r^3 dr] [int_0^{pi/2} cos t sin^3 t dt] [int_0^{2pi} cos^2 p dp]
         = n gamma gdot * 6 rc^4/((k+1)(k+2)(k+3)(k+4)) * (1/4) * pi,

   for w = (1 - r/rc)^k (int_0^rc (1-r/rc)^k r^3 dr = rc^4 B(4,k+1)).  The
   plane takes the wall shear stress eta gdot of a no-slip flow when
   rho_m F_x = eta gdot:

     gamma = 2 eta (k+1)(k+2)(k+3)(k+4) / (3 pi rho_m n rc^4).

   Each side of a membrane is a half space of its own fluid: give the inner
   and the outer fluid types their own pair_coeff (viscosity contrast).
   Fluctuation-dissipation: sigma^2 = 2 gamma kBT with w_R = sqrt(w_D)
   (Espanol & Warren 1995); the normal xi_ij is a pure function of (seed,
   step, the two atom IDs) through rbc_random.h, so the forces do not depend
   on the decomposition or on newton on/off.
------------------------------------------------------------------------- */

#include "pair_rbc_coupling.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "force.h"
#include "memory.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "rbc_args.h"
#include "rbc_random.h"
#include "update.h"

#include <cmath>
#include <cstring>
#include <string>

using namespace LAMMPS_NS;

/* ---------------------------------------------------------------------- */

PairRBCCoupling::PairRBCCoupling(LAMMPS *_lmp) :
    Pair(_lmp), kBT(0.0), seed(1), gamma(nullptr), cut(nullptr), wexp(nullptr), sigma(nullptr)
{
  writedata = 1;
  respa_enable = 0;
}

PairRBCCoupling::~PairRBCCoupling()
{
  if (copymode) return;
  if (allocated) {
    memory->destroy(setflag);
    memory->destroy(cutsq);
    memory->destroy(gamma);
    memory->destroy(cut);
    memory->destroy(wexp);
    memory->destroy(sigma);
  }
}

/* ---------------------------------------------------------------------- */

double PairRBCCoupling::noslip_gamma(double eta, double n, double rho_m, double rc, double k)
{
  const double pi = 3.14159265358979323846;
  return 2.0 * eta * (k + 1.0) * (k + 2.0) * (k + 3.0) * (k + 4.0) / (3.0 * pi * rho_m * n * rc * rc * rc * rc);
}

/* ---------------------------------------------------------------------- */

void PairRBCCoupling::compute(int eflag, int vflag)
{
  ev_init(eflag, vflag);
  if (evflag) {
    if (force->newton_pair) eval<1, 1>(); else eval<0, 1>();
  } else {
    if (force->newton_pair) eval<1, 0>(); else eval<0, 0>();
  }
  if (vflag_fdotr) virial_fdotr_compute();
  RBCArgs::forces_finite(FLERR, lmp, "Pair rbc/coupling");
}

template <int NEWTON_PAIR, int EVFLAG> void PairRBCCoupling::eval()
{
  double **const x = atom->x;
  double **const v = atom->v;
  double **const f = atom->f;
  const int *const type = atom->type;
  const tagint *const tag = atom->tag;
  const int nlocal = atom->nlocal;
  const double *const special_lj = force->special_lj;
  const double dtinvsqrt = 1.0 / std::sqrt(update->dt);
  const bigint step = update->ntimestep;
  const bool noise = kBT > 0.0;

  const int inum = list->inum;
  const int *const ilist = list->ilist;
  const int *const numneigh = list->numneigh;
  int **const firstneigh = list->firstneigh;

  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    const double xtmp = x[i][0], ytmp = x[i][1], ztmp = x[i][2];
    const double vx = v[i][0], vy = v[i][1], vz = v[i][2];
    const int itype = type[i];
    const int *const jlist = firstneigh[i];
    const int jnum = numneigh[i];
    double fxtmp = 0.0, fytmp = 0.0, fztmp = 0.0;

    for (int jj = 0; jj < jnum; jj++) {
      int j = jlist[jj];
      const double factor = special_lj[sbmask(j)];
      j &= NEIGHMASK;
      const int jtype = type[j];
      const double delx = xtmp - x[j][0];
      const double dely = ytmp - x[j][1];
      const double delz = ztmp - x[j][2];
      const double rsq = delx * delx + dely * dely + delz * delz;
      if (rsq >= cutsq[itype][jtype] || gamma[itype][jtype] == 0.0) continue;

      const double r = std::sqrt(rsq);
      if (r < 1.0e-12) continue;    // coincident atoms: no direction
      const double rinv = 1.0 / r;
      const double u = 1.0 - r / cut[itype][jtype];
      const double k = wexp[itype][jtype];
      const double wr = (k == 2.0) ? u : std::pow(u, 0.5 * k);    // w_R = sqrt(w_D)
      const double wd = wr * wr;
      const double dot = (delx * (vx - v[j][0]) + dely * (vy - v[j][1]) + delz * (vz - v[j][2])) * rinv;

      double fpair = -gamma[itype][jtype] * wd * dot;
      if (noise) {
        double g[4];
        RBCRandom::gaussian4(seed, RBCRandom::SALT_COUPLING, step, tag[i], tag[j], 0u, g);
        fpair += sigma[itype][jtype] * wr * g[0] * dtinvsqrt;
      }
      fpair *= factor * rinv;    // force along del = r e

      fxtmp += delx * fpair;
      fytmp += dely * fpair;
      fztmp += delz * fpair;
      if (NEWTON_PAIR || j < nlocal) {
        f[j][0] -= delx * fpair;
        f[j][1] -= dely * fpair;
        f[j][2] -= delz * fpair;
      }
      if (EVFLAG) ev_tally(i, j, nlocal, NEWTON_PAIR, 0.0, 0.0, fpair, delx, dely, delz);
    }
    f[i][0] += fxtmp;
    f[i][1] += fytmp;
    f[i][2] += fztmp;
  }
}

/* ---------------------------------------------------------------------- */

void PairRBCCoupling::allocate()
{
  allocated = 1;
  const int n = atom->ntypes + 1;
  memory->create(setflag, n, n, "pair:setflag");
  memory->create(cutsq, n, n, "pair:cutsq");
  memory->create(gamma, n, n, "pair:gamma");
  memory->create(cut, n, n, "pair:cut");
  memory->create(wexp, n, n, "pair:wexp");
  memory->create(sigma, n, n, "pair:sigma");
  for (int i = 0; i < n; i++)
    for (int j = 0; j < n; j++) {
      setflag[i][j] = 0;
      gamma[i][j] = cut[i][j] = sigma[i][j] = cutsq[i][j] = 0.0;
      wexp[i][j] = 2.0;
    }
}

/* ----------------------------------------------------------------------
   pair_style rbc/coupling kBT seed
------------------------------------------------------------------------- */

void PairRBCCoupling::settings(int narg, char **arg)
{
  if (narg != 2)
    error->all(FLERR, "Illegal pair_style rbc/coupling command: got {} arguments, expected 2 "
                      "(pair_style rbc/coupling <kBT> <seed>)", narg);
  kBT = RBCArgs::number(FLERR, lmp, "Pair style rbc/coupling", "kBT", arg[0], RBCArgs::nonneg());
  seed = (uint32_t) RBCArgs::integer(FLERR, lmp, "Pair style rbc/coupling", "seed", arg[1], 1, 4294967295LL);
}

/* ----------------------------------------------------------------------
   pair_coeff I J gamma rc [k]  |  pair_coeff I J noslip eta n rho_m rc [k]
------------------------------------------------------------------------- */

void PairRBCCoupling::coeff(int narg, char **arg)
{
  const char *usage = "pair_coeff <I> <J> <gamma> <rc> [<k>] or pair_coeff <I> <J> noslip <eta> <n> <rho_m> <rc> [<k>]";
  if (narg < 4)
    error->all(FLERR, "Incorrect args for pair coefficients of pair_style rbc/coupling: got {} ({})", narg, usage);
  if (!allocated) allocate();

  int ilo, ihi, jlo, jhi;
  utils::bounds(FLERR, arg[0], 1, atom->ntypes, ilo, ihi, error);
  utils::bounds(FLERR, arg[1], 1, atom->ntypes, jlo, jhi, error);

  const char *cs = "Pair rbc/coupling";
  double gamma_one, cut_one, k_one = 2.0;
  if (strcmp(arg[2], "noslip") == 0) {
    if (narg != 7 && narg != 8)
      error->all(FLERR, "Incorrect args for pair coefficients of pair_style rbc/coupling noslip: got {}, expected 7 or 8 ({})",
                 narg, usage);
    const char *ns = "Pair rbc/coupling noslip";
    const double eta = RBCArgs::number(FLERR, lmp, ns, "viscosity eta", arg[3], RBCArgs::positive());
    const double n = RBCArgs::number(FLERR, lmp, ns, "fluid number density n", arg[4], RBCArgs::positive());
    const double rho_m = RBCArgs::number(FLERR, lmp, ns, "vertex area density rho_m", arg[5], RBCArgs::positive());
    cut_one = RBCArgs::number(FLERR, lmp, cs, "cutoff rc", arg[6], RBCArgs::positive());
    if (narg == 8) k_one = RBCArgs::number(FLERR, lmp, cs, "weight exponent k", arg[7], RBCArgs::positive());
    gamma_one = noslip_gamma(eta, n, rho_m, cut_one, k_one);
    RBCArgs::finite(FLERR, lmp, ns, "the friction gamma derived from eta, n, rho_m, rc, k", gamma_one);
  } else {
    if (narg != 4 && narg != 5)
      error->all(FLERR, "Incorrect args for pair coefficients of pair_style rbc/coupling: got {}, expected 4 or 5 ({})",
                 narg, usage);
    gamma_one = RBCArgs::number(FLERR, lmp, cs, "friction gamma", arg[2], RBCArgs::nonneg());
    cut_one = RBCArgs::number(FLERR, lmp, cs, "cutoff rc", arg[3], RBCArgs::positive());
    if (narg == 5) k_one = RBCArgs::number(FLERR, lmp, cs, "weight exponent k", arg[4], RBCArgs::positive());
  }

  int count = 0;
  for (int i = ilo; i <= ihi; i++)
    for (int j = MAX(jlo, i); j <= jhi; j++) {
      gamma[i][j] = gamma_one;
      cut[i][j] = cut_one;
      wexp[i][j] = k_one;
      setflag[i][j] = 1;
      count++;
    }
  if (count == 0) error->all(FLERR, "Incorrect args for pair coefficients of pair_style rbc/coupling: empty type range");
}

/* ---------------------------------------------------------------------- */

void PairRBCCoupling::init_style()
{
  if (!atom->tag_enable) error->all(FLERR, "Pair style rbc/coupling requires atom IDs");
  if (comm->ghost_velocity == 0)
    error->all(FLERR, "Pair style rbc/coupling needs ghost-atom velocities: add 'comm_modify vel yes'");
  Pair::init_style();
}

double PairRBCCoupling::init_one(int i, int j)
{
  if (setflag[i][j] == 0)
    error->all(FLERR, "Pair style rbc/coupling: coefficients of type pair {} {} are not set (no mixing)", i, j);
  RBCArgs::cutoff_fits_box(FLERR, lmp, "Pair rbc/coupling", i, j, cut[i][j]);
  sigma[i][j] = std::sqrt(2.0 * gamma[i][j] * kBT);
  gamma[j][i] = gamma[i][j];
  cut[j][i] = cut[i][j];
  wexp[j][i] = wexp[i][j];
  sigma[j][i] = sigma[i][j];
  return cut[i][j];
}

/* ---------------------------------------------------------------------- */

void PairRBCCoupling::write_restart(FILE *fp)
{
  write_restart_settings(fp);
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++) {
      fwrite(&setflag[i][j], sizeof(int), 1, fp);
      if (setflag[i][j]) {
        fwrite(&gamma[i][j], sizeof(double), 1, fp);
        fwrite(&cut[i][j], sizeof(double), 1, fp);
        fwrite(&wexp[i][j], sizeof(double), 1, fp);
      }
    }
}

void PairRBCCoupling::read_restart(FILE *fp)
{
  read_restart_settings(fp);
  allocate();
  const int me = comm->me;
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++) {
      if (me == 0) utils::sfread(FLERR, &setflag[i][j], sizeof(int), 1, fp, nullptr, error);
      MPI_Bcast(&setflag[i][j], 1, MPI_INT, 0, world);
      if (setflag[i][j]) {
        if (me == 0) {
          utils::sfread(FLERR, &gamma[i][j], sizeof(double), 1, fp, nullptr, error);
          utils::sfread(FLERR, &cut[i][j], sizeof(double), 1, fp, nullptr, error);
          utils::sfread(FLERR, &wexp[i][j], sizeof(double), 1, fp, nullptr, error);
        }
        MPI_Bcast(&gamma[i][j], 1, MPI_DOUBLE, 0, world);
        MPI_Bcast(&cut[i][j], 1, MPI_DOUBLE, 0, world);
        MPI_Bcast(&wexp[i][j], 1, MPI_DOUBLE, 0, world);
      }
    }
}

void PairRBCCoupling::write_restart_settings(FILE *fp)
{
  fwrite(&kBT, sizeof(double), 1, fp);
  fwrite(&seed, sizeof(uint32_t), 1, fp);
}

void PairRBCCoupling::read_restart_settings(FILE *fp)
{
  if (comm->me == 0) {
    utils::sfread(FLERR, &kBT, sizeof(double), 1, fp, nullptr, error);
    utils::sfread(FLERR, &seed, sizeof(uint32_t), 1, fp, nullptr, error);
  }
  MPI_Bcast(&kBT, 1, MPI_DOUBLE, 0, world);
  MPI_Bcast(&seed, 1, MPI_UINT32_T, 0, world);
}

void PairRBCCoupling::write_data(FILE *fp)
{
  for (int i = 1; i <= atom->ntypes; i++)
    fprintf(fp, "%d %.17g %.17g %.17g\n", i, gamma[i][i], cut[i][i], wexp[i][i]);
}

void PairRBCCoupling::write_data_all(FILE *fp)
{
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++)
      fprintf(fp, "%d %d %.17g %.17g %.17g\n", i, j, gamma[i][j], cut[i][j], wexp[i][j]);
}

/* ----------------------------------------------------------------------
   no conservative part: zero energy and zero conservative force
------------------------------------------------------------------------- */

double PairRBCCoupling::single(int, int, int, int, double, double, double, double &fforce)
{
  fforce = 0.0;
  return 0.0;
}

void *PairRBCCoupling::extract(const char *str, int &dim)
{
  dim = 2;
  if (strcmp(str, "gamma") == 0) return (void *) gamma;
  if (strcmp(str, "cut") == 0) return (void *) cut;
  return nullptr;
}
