/* ----------------------------------------------------------------------
   USER-RBC package for LAMMPS: erythrocyte membranes and suspensions.
   This software is distributed under the GNU General Public License.

   Pair style rbc/adhesion: Lennard-Jones 12-6 between atoms of different
   molecules only (inter-cell aggregation, Dasanna et al. seed Sec. III.B.2,
   USER-RBC specification section 3).  The arithmetic of every pair term is
   that of LAMMPS's pair_style lj/cut (src/pair_lj_cut.cpp), so energies,
   forces and virial agree with lj/cut + "neigh_modify exclude molecule/intra
   all" to round-off.
------------------------------------------------------------------------- */

#include "pair_rbc_adhesion.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "force.h"
#include "memory.h"
#include "neigh_list.h"
#include "neighbor.h"

#include "rbc_args.h"

#include <cmath>
#include <cstring>
#include <string>

using namespace LAMMPS_NS;

namespace {
// 2^(1/6): the minimum of the LJ potential, cutoff of the repulsive-only (WCA) mode
const double TWO_1_6 = 1.1224620483093729814335330496792;
}    // namespace

/* ---------------------------------------------------------------------- */

PairRBCAdhesion::PairRBCAdhesion(LAMMPS *_lmp) :
    Pair(_lmp), cut_global(0.0), filter_flag(1), cut(nullptr), epsilon(nullptr), sigma(nullptr),
    wca(nullptr), lj1(nullptr), lj2(nullptr), lj3(nullptr), lj4(nullptr), offset(nullptr), fnum(nullptr),
    ffirst(nullptr), fpairs(nullptr), maxlocal(0), maxpairs(0), filter_stamp(-1), filter_list(nullptr)
{
  writedata = 1;
  respa_enable = 0;
}

/* ---------------------------------------------------------------------- */

PairRBCAdhesion::~PairRBCAdhesion()
{
  if (copymode) return;
  if (allocated) {
    memory->destroy(setflag);
    memory->destroy(cutsq);
    memory->destroy(cut);
    memory->destroy(epsilon);
    memory->destroy(sigma);
    memory->destroy(wca);
    memory->destroy(lj1);
    memory->destroy(lj2);
    memory->destroy(lj3);
    memory->destroy(lj4);
    memory->destroy(offset);
  }
  memory->destroy(fnum);
  memory->sfree(ffirst);
  memory->destroy(fpairs);
}

/* ----------------------------------------------------------------------
   compact the half neighbor list to its inter-molecule pairs, keeping the
   order of the pairs and the special-bond bits; done once per build of
   the list (identified by neighbor->ncalls, which Neighbor::build()
   increments on every build of the perpetual lists)
------------------------------------------------------------------------- */

void PairRBCAdhesion::filter_neighbors()
{
  const int inum = list->inum;
  const int *const ilist = list->ilist;
  const int *const numneigh = list->numneigh;
  int **const firstneigh = list->firstneigh;
  const tagint *const molecule = atom->molecule;

  // ilist holds local indices; the filtered arrays are indexed like list->numneigh
  int imax = 0;
  bigint npairs = 0;
  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    if (i + 1 > imax) imax = i + 1;
    npairs += numneigh[i];
  }
  if (imax > maxlocal) {
    maxlocal = imax;
    memory->destroy(fnum);
    memory->sfree(ffirst);
    memory->create(fnum, maxlocal, "pair:fnum");
    ffirst = (int **) memory->smalloc(sizeof(int *) * maxlocal, "pair:ffirst");
  }
  if (npairs > MAXSMALLINT) error->one(FLERR, "Pair rbc/adhesion: too many neighbor pairs on one rank");
  if ((int) npairs > maxpairs || maxpairs == 0) {
    maxpairs = (int) npairs + 1;
    memory->destroy(fpairs);
    memory->create(fpairs, maxpairs, "pair:fpairs");
  }

  int n = 0;
  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    const tagint imol = molecule[i];
    const int *const jlist = firstneigh[i];
    const int jnum = numneigh[i];
    int *const out = fpairs + n;
    int k = 0;
    for (int jj = 0; jj < jnum; jj++) {
      const int j = jlist[jj];
      out[k] = j;
      k += (molecule[j & NEIGHMASK] != imol);    // branch-free compaction
    }
    ffirst[i] = out;
    fnum[i] = k;
    n += k;
  }
  filter_stamp = neighbor->ncalls;
  filter_list = list;
}

/* ---------------------------------------------------------------------- */

void PairRBCAdhesion::compute(int eflag, int vflag)
{
  ev_init(eflag, vflag);

  if (filter_flag) {
    if (filter_stamp != neighbor->ncalls || filter_list != list) filter_neighbors();
    if (evflag) {
      if (eflag) {
        if (force->newton_pair) eval<1, 1, 1, 1>(); else eval<1, 1, 0, 1>();
      } else {
        if (force->newton_pair) eval<1, 0, 1, 1>(); else eval<1, 0, 0, 1>();
      }
    } else {
      if (force->newton_pair) eval<0, 0, 1, 1>(); else eval<0, 0, 0, 1>();
    }
  } else {
    if (evflag) {
      if (eflag) {
        if (force->newton_pair) eval<1, 1, 1, 0>(); else eval<1, 1, 0, 0>();
      } else {
        if (force->newton_pair) eval<1, 0, 1, 0>(); else eval<1, 0, 0, 0>();
      }
    } else {
      if (force->newton_pair) eval<0, 0, 1, 0>(); else eval<0, 0, 0, 0>();
    }
  }

  if (vflag_fdotr) virial_fdotr_compute();
  RBCArgs::forces_finite(FLERR, lmp, "Pair rbc/adhesion");
}

/* ---------------------------------------------------------------------- */

template <int EVFLAG, int EFLAG, int NEWTON_PAIR, int FILTERED> void PairRBCAdhesion::eval()
{
  double evdwl = 0.0;
  double **const x = atom->x;
  double **const f = atom->f;
  const int *const type = atom->type;
  const tagint *const molecule = atom->molecule;
  const int nlocal = atom->nlocal;
  const double *const special_lj = force->special_lj;

  const int inum = list->inum;
  const int *const ilist = list->ilist;
  const int *const numneigh = FILTERED ? fnum : list->numneigh;
  int **const firstneigh = FILTERED ? ffirst : list->firstneigh;

  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    const double xtmp = x[i][0];
    const double ytmp = x[i][1];
    const double ztmp = x[i][2];
    const int itype = type[i];
    const tagint imol = molecule[i];
    const int *const jlist = firstneigh[i];
    const int jnum = numneigh[i];
    const double *const cutsqi = cutsq[itype];
    const double *const lj1i = lj1[itype];
    const double *const lj2i = lj2[itype];
    double fxtmp = 0.0, fytmp = 0.0, fztmp = 0.0;

    for (int jj = 0; jj < jnum; jj++) {
      int j = jlist[jj];
      const double factor_lj = special_lj[sbmask(j)];
      j &= NEIGHMASK;
      if (!FILTERED && molecule[j] == imol) continue;    // same cell: no adhesion

      const double delx = xtmp - x[j][0];
      const double dely = ytmp - x[j][1];
      const double delz = ztmp - x[j][2];
      const double rsq = delx * delx + dely * dely + delz * delz;
      const int jtype = type[j];

      if (rsq < cutsqi[jtype]) {
        const double r2inv = 1.0 / rsq;
        const double r6inv = r2inv * r2inv * r2inv;
        const double forcelj = r6inv * (lj1i[jtype] * r6inv - lj2i[jtype]);
        const double fpair = factor_lj * forcelj * r2inv;

        fxtmp += delx * fpair;
        fytmp += dely * fpair;
        fztmp += delz * fpair;
        if (NEWTON_PAIR || j < nlocal) {
          f[j][0] -= delx * fpair;
          f[j][1] -= dely * fpair;
          f[j][2] -= delz * fpair;
        }

        if (EFLAG) {
          evdwl = r6inv * (lj3[itype][jtype] * r6inv - lj4[itype][jtype]) - offset[itype][jtype];
          evdwl *= factor_lj;
        }
        if (EVFLAG) ev_tally(i, j, nlocal, NEWTON_PAIR, evdwl, 0.0, fpair, delx, dely, delz);
      }
    }
    f[i][0] += fxtmp;
    f[i][1] += fytmp;
    f[i][2] += fztmp;
  }
}

/* ---------------------------------------------------------------------- */

void PairRBCAdhesion::allocate()
{
  allocated = 1;
  const int n = atom->ntypes + 1;

  memory->create(setflag, n, n, "pair:setflag");
  for (int i = 1; i < n; i++)
    for (int j = i; j < n; j++) setflag[i][j] = 0;

  memory->create(cutsq, n, n, "pair:cutsq");
  memory->create(cut, n, n, "pair:cut");
  memory->create(epsilon, n, n, "pair:epsilon");
  memory->create(sigma, n, n, "pair:sigma");
  memory->create(wca, n, n, "pair:wca");
  memory->create(lj1, n, n, "pair:lj1");
  memory->create(lj2, n, n, "pair:lj2");
  memory->create(lj3, n, n, "pair:lj3");
  memory->create(lj4, n, n, "pair:lj4");
  memory->create(offset, n, n, "pair:offset");
  for (int i = 0; i < n; i++)
    for (int j = 0; j < n; j++) {
      cut[i][j] = epsilon[i][j] = sigma[i][j] = 0.0;
      lj1[i][j] = lj2[i][j] = lj3[i][j] = lj4[i][j] = offset[i][j] = cutsq[i][j] = 0.0;
      wca[i][j] = 0;
    }
}

/* ----------------------------------------------------------------------
   pair_style rbc/adhesion rc_global [filter yes|no]
------------------------------------------------------------------------- */

void PairRBCAdhesion::settings(int narg, char **arg)
{
  const char *usage = "pair_style rbc/adhesion <rc> [filter yes|no]";
  if (narg != 1 && narg != 3)
    error->all(FLERR, "Illegal pair_style rbc/adhesion command: got {} arguments, expected 1 or 3 ({})", narg,
               usage);
  cut_global = RBCArgs::number(FLERR, lmp, "Pair style rbc/adhesion", "global cutoff", arg[0], RBCArgs::positive());
  if (narg == 3) {
    if (strcmp(arg[1], "filter") != 0)
      error->all(FLERR, "Unknown pair_style rbc/adhesion keyword '{}' ({})", arg[1], usage);
    if (strcmp(arg[2], "yes") == 0) filter_flag = 1;
    else if (strcmp(arg[2], "no") == 0) filter_flag = 0;
    else error->all(FLERR, "Pair style rbc/adhesion: filter must be 'yes' or 'no', got '{}'", arg[2]);
  }

  // reset explicitly set cutoffs, except repulsive-only pairs (their cutoff is fixed by sigma)
  if (allocated) {
    for (int i = 1; i <= atom->ntypes; i++)
      for (int j = i; j <= atom->ntypes; j++)
        if (setflag[i][j] && !wca[i][j]) cut[i][j] = cut_global;
  }
}

/* ----------------------------------------------------------------------
   pair_coeff I J eps sigma [rc | wca]
------------------------------------------------------------------------- */

void PairRBCAdhesion::coeff(int narg, char **arg)
{
  const char *usage = "pair_coeff <I> <J> <epsilon> <sigma> [<rc>|wca]";
  if (narg < 4 || narg > 5)
    error->all(FLERR, "Incorrect args for pair coefficients of pair_style rbc/adhesion: got {}, expected 4 or 5 ({})",
               narg, usage);
  if (!allocated) allocate();

  int ilo, ihi, jlo, jhi;
  utils::bounds(FLERR, arg[0], 1, atom->ntypes, ilo, ihi, error);
  utils::bounds(FLERR, arg[1], 1, atom->ntypes, jlo, jhi, error);

  const char *ps = "Pair rbc/adhesion";
  const double epsilon_one = RBCArgs::number(FLERR, lmp, ps, "epsilon", arg[2], RBCArgs::nonneg());
  const double sigma_one = RBCArgs::number(FLERR, lmp, ps, "sigma", arg[3], RBCArgs::positive());

  double cut_one = cut_global;
  int wca_one = 0;
  if (narg == 5) {
    if (strcmp(arg[4], "wca") == 0 || strcmp(arg[4], "repulsive") == 0) {
      wca_one = 1;
      cut_one = TWO_1_6 * sigma_one;
    } else {
      cut_one = RBCArgs::number(FLERR, lmp, ps, "cutoff", arg[4], RBCArgs::positive());
    }
  }

  int count = 0;
  for (int i = ilo; i <= ihi; i++) {
    for (int j = MAX(jlo, i); j <= jhi; j++) {
      epsilon[i][j] = epsilon_one;
      sigma[i][j] = sigma_one;
      cut[i][j] = cut_one;
      wca[i][j] = wca_one;
      setflag[i][j] = 1;
      count++;
    }
  }
  if (count == 0) error->all(FLERR, "Incorrect args for pair coefficients of pair_style rbc/adhesion: empty type range");
}

/* ---------------------------------------------------------------------- */

void PairRBCAdhesion::init_style()
{
  if (!atom->molecule_flag)
    error->all(FLERR, "Pair style rbc/adhesion requires atoms with molecule IDs (e.g. atom_style bond, molecular, full)");
  if (tail_flag)
    error->all(FLERR, "Pair style rbc/adhesion does not support pair_modify tail yes "
                      "(the tail correction of lj/cut counts intra-molecule pairs)");
  Pair::init_style();    // half neighbor list: neighbor->request / add_request as the LAMMPS version needs
  filter_stamp = -1;
}

/* ----------------------------------------------------------------------
   mixing as in lj/cut; a mixed pair is repulsive-only when both of its
   like pairs are (then rc = 2^(1/6) sigma_ij for every mixing rule)
------------------------------------------------------------------------- */

double PairRBCAdhesion::init_one(int i, int j)
{
  if (setflag[i][j] == 0) {
    epsilon[i][j] = mix_energy(epsilon[i][i], epsilon[j][j], sigma[i][i], sigma[j][j]);
    sigma[i][j] = mix_distance(sigma[i][i], sigma[j][j]);
    wca[i][j] = (wca[i][i] && wca[j][j]) ? 1 : 0;
    if (wca[i][j]) cut[i][j] = TWO_1_6 * sigma[i][j];
    else cut[i][j] = mix_distance(cut[i][i], cut[j][j]);
  }

  RBCArgs::cutoff_fits_box(FLERR, lmp, "Pair rbc/adhesion", i, j, cut[i][j]);
  lj1[i][j] = 48.0 * epsilon[i][j] * pow(sigma[i][j], 12.0);
  lj2[i][j] = 24.0 * epsilon[i][j] * pow(sigma[i][j], 6.0);
  lj3[i][j] = 4.0 * epsilon[i][j] * pow(sigma[i][j], 12.0);
  lj4[i][j] = 4.0 * epsilon[i][j] * pow(sigma[i][j], 6.0);

  if ((offset_flag || wca[i][j]) && (cut[i][j] > 0.0)) {
    const double ratio = sigma[i][j] / cut[i][j];
    offset[i][j] = 4.0 * epsilon[i][j] * (pow(ratio, 12.0) - pow(ratio, 6.0));
  } else
    offset[i][j] = 0.0;

  lj1[j][i] = lj1[i][j];
  lj2[j][i] = lj2[i][j];
  lj3[j][i] = lj3[i][j];
  lj4[j][i] = lj4[i][j];
  offset[j][i] = offset[i][j];
  epsilon[j][i] = epsilon[i][j];
  sigma[j][i] = sigma[i][j];
  cut[j][i] = cut[i][j];
  wca[j][i] = wca[i][j];

  return cut[i][j];
}

/* ---------------------------------------------------------------------- */

void PairRBCAdhesion::write_restart(FILE *fp)
{
  write_restart_settings(fp);
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++) {
      fwrite(&setflag[i][j], sizeof(int), 1, fp);
      if (setflag[i][j]) {
        fwrite(&epsilon[i][j], sizeof(double), 1, fp);
        fwrite(&sigma[i][j], sizeof(double), 1, fp);
        fwrite(&cut[i][j], sizeof(double), 1, fp);
        fwrite(&wca[i][j], sizeof(int), 1, fp);
      }
    }
}

void PairRBCAdhesion::read_restart(FILE *fp)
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
          utils::sfread(FLERR, &epsilon[i][j], sizeof(double), 1, fp, nullptr, error);
          utils::sfread(FLERR, &sigma[i][j], sizeof(double), 1, fp, nullptr, error);
          utils::sfread(FLERR, &cut[i][j], sizeof(double), 1, fp, nullptr, error);
          utils::sfread(FLERR, &wca[i][j], sizeof(int), 1, fp, nullptr, error);
        }
        MPI_Bcast(&epsilon[i][j], 1, MPI_DOUBLE, 0, world);
        MPI_Bcast(&sigma[i][j], 1, MPI_DOUBLE, 0, world);
        MPI_Bcast(&cut[i][j], 1, MPI_DOUBLE, 0, world);
        MPI_Bcast(&wca[i][j], 1, MPI_INT, 0, world);
      }
    }
}

void PairRBCAdhesion::write_restart_settings(FILE *fp)
{
  fwrite(&cut_global, sizeof(double), 1, fp);
  fwrite(&offset_flag, sizeof(int), 1, fp);
  fwrite(&mix_flag, sizeof(int), 1, fp);
  fwrite(&filter_flag, sizeof(int), 1, fp);
}

void PairRBCAdhesion::read_restart_settings(FILE *fp)
{
  if (comm->me == 0) {
    utils::sfread(FLERR, &cut_global, sizeof(double), 1, fp, nullptr, error);
    utils::sfread(FLERR, &offset_flag, sizeof(int), 1, fp, nullptr, error);
    utils::sfread(FLERR, &mix_flag, sizeof(int), 1, fp, nullptr, error);
    utils::sfread(FLERR, &filter_flag, sizeof(int), 1, fp, nullptr, error);
  }
  MPI_Bcast(&cut_global, 1, MPI_DOUBLE, 0, world);
  MPI_Bcast(&offset_flag, 1, MPI_INT, 0, world);
  MPI_Bcast(&mix_flag, 1, MPI_INT, 0, world);
  MPI_Bcast(&filter_flag, 1, MPI_INT, 0, world);
}

/* ----------------------------------------------------------------------
   data file: the pair_coeff syntax, full precision, cutoff always written
------------------------------------------------------------------------- */

void PairRBCAdhesion::write_data(FILE *fp)
{
  for (int i = 1; i <= atom->ntypes; i++) {
    const std::string rc = wca[i][i] ? std::string("wca") : fmt::format("{:.17g}", cut[i][i]);
    fprintf(fp, "%d %.17g %.17g %s\n", i, epsilon[i][i], sigma[i][i], rc.c_str());
  }
}

void PairRBCAdhesion::write_data_all(FILE *fp)
{
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++) {
      const std::string rc = wca[i][j] ? std::string("wca") : fmt::format("{:.17g}", cut[i][j]);
      fprintf(fp, "%d %d %.17g %.17g %s\n", i, j, epsilon[i][j], sigma[i][j], rc.c_str());
    }
}

/* ----------------------------------------------------------------------
   i, j are local (or ghost) indices: same molecule -> no interaction
------------------------------------------------------------------------- */

double PairRBCAdhesion::single(int i, int j, int itype, int jtype, double rsq, double /*factor_coul*/,
                               double factor_lj, double &fforce)
{
  fforce = 0.0;
  if (atom->molecule[i] == atom->molecule[j]) return 0.0;
  if (rsq >= cutsq[itype][jtype]) return 0.0;
  const double r2inv = 1.0 / rsq;
  const double r6inv = r2inv * r2inv * r2inv;
  const double forcelj = r6inv * (lj1[itype][jtype] * r6inv - lj2[itype][jtype]);
  fforce = factor_lj * forcelj * r2inv;
  const double philj = r6inv * (lj3[itype][jtype] * r6inv - lj4[itype][jtype]) - offset[itype][jtype];
  return factor_lj * philj;
}

/* ---------------------------------------------------------------------- */

void *PairRBCAdhesion::extract(const char *str, int &dim)
{
  dim = 2;
  if (strcmp(str, "epsilon") == 0) return (void *) epsilon;
  if (strcmp(str, "sigma") == 0) return (void *) sigma;
  return nullptr;
}

/* ---------------------------------------------------------------------- */

double PairRBCAdhesion::memory_usage()
{
  double bytes = Pair::memory_usage();
  const int n = atom->ntypes + 1;
  if (allocated) bytes += (double) n * n * (9 * sizeof(double) + 2 * sizeof(int));
  bytes += (double) maxlocal * (sizeof(int) + sizeof(int *)) + (double) maxpairs * sizeof(int);
  return bytes;
}
