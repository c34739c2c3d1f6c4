/* ----------------------------------------------------------------------
   USER-RBC package for LAMMPS: erythrocyte membranes and suspensions.
   This software is distributed under the GNU General Public License.

   Fix rbc/langevin: implicit solvent for cells.  Langevin friction gamma
   on every atom (the cells' translation and rotation, matched to the
   Stokes drag by the deck) plus a friction gamma_int on the internal
   velocities only (each atom's velocity less the rigid-body motion of its
   cell), each with its fluctuation-dissipation noise (fix_rbc_langevin.h,
   doc/fix_rbc_langevin.rst).

   Per step: one pass over the owned atoms accumulates per cell the sums
   that give the centroid, the inertia tensor about it, the rigid velocity
   (V, omega) and the rigid part of the internal noise; one MPI_Allreduce
   of 23 numbers per cell; a second pass adds the forces.  Positions are
   unwrapped by their image flags relative to the cell's reference point
   (RBCCells), so cells across periodic boundaries and split over ranks
   give the same sums on every rank.
------------------------------------------------------------------------- */

#include "fix_rbc_langevin.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "update.h"

#include "rbc_args.h"
#include "rbc_cells.h"
#include "rbc_random.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;

namespace {
constexpr int K = 23;    // numbers per cell in the reduction

// inverse of the symmetric 3x3 matrix (xx, yy, zz, xy, xz, yz); false if not positive definite enough
bool inverse_sym3(const double *a, double inv[3][3])
{
  const double xx = a[0], yy = a[1], zz = a[2], xy = a[3], xz = a[4], yz = a[5];
  const double c00 = yy * zz - yz * yz, c01 = xz * yz - xy * zz, c02 = xy * yz - xz * yy;
  const double det = xx * c00 + xy * c01 + xz * c02;
  const double scale = xx * yy * zz;
  if (!(det > 1e-12 * scale) || !(scale > 0.0)) return false;
  const double c11 = xx * zz - xz * xz, c12 = xy * xz - xx * yz, c22 = xx * yy - xy * xy;
  inv[0][0] = c00 / det;
  inv[0][1] = inv[1][0] = c01 / det;
  inv[0][2] = inv[2][0] = c02 / det;
  inv[1][1] = c11 / det;
  inv[1][2] = inv[2][1] = c12 / det;
  inv[2][2] = c22 / det;
  return true;
}

inline void cross(const double *a, const double *b, double *c)
{
  c[0] = a[1] * b[2] - a[2] * b[1];
  c[1] = a[2] * b[0] - a[0] * b[2];
  c[2] = a[0] * b[1] - a[1] * b[0];
}
}    // namespace

/* ---------------------------------------------------------------------- */

FixRBCLangevin::FixRBCLangevin(LAMMPS *_lmp, int narg, char **arg) :
    Fix(_lmp, narg, arg), kBT(0.0), gamma(0.0), gamma_int(0.0), seed(1), cells(nullptr), ke_int_local(0.0),
    ke_trans(0.0), ke_rot(0.0), dof_int(0.0), ke_step(-1), out_step(-1)
{
  const char *usage = "fix <ID> <group> rbc/langevin <kBT> <seed> gamma <gamma> [internal <gamma_int>]";
  const char *ss = "Fix rbc/langevin";
  if (narg < 7) error->all(FLERR, "Illegal fix rbc/langevin command: too few arguments ({})", usage);
  kBT = RBCArgs::number(FLERR, lmp, ss, "temperature kBT", arg[3], RBCArgs::nonneg());
  seed = (uint32_t) RBCArgs::integer(FLERR, lmp, ss, "seed", arg[4], 1, 4294967295LL);
  if (strcmp(arg[5], "gamma") != 0)
    error->all(FLERR, "Fix rbc/langevin: expected keyword 'gamma' after the seed, got '{}' ({})", arg[5], usage);
  gamma = RBCArgs::number(FLERR, lmp, ss, "friction gamma", arg[6], RBCArgs::nonneg());
  int iarg = 7;
  while (iarg < narg) {
    if (strcmp(arg[iarg], "internal") == 0) {
      if (iarg + 2 > narg) error->all(FLERR, "Fix rbc/langevin: 'internal' needs a friction ({})", usage);
      gamma_int = RBCArgs::number(FLERR, lmp, ss, "internal friction gamma_int", arg[iarg + 1], RBCArgs::nonneg());
      iarg += 2;
    } else
      error->all(FLERR, "Unknown fix rbc/langevin keyword '{}' ({})", arg[iarg], usage);
  }
  if (!(gamma > 0.0) && !(gamma_int > 0.0))
    error->all(FLERR, "Fix rbc/langevin: gamma and gamma_int are both zero: the fix would do nothing");
  RBCArgs::finite(FLERR, lmp, ss, "noise amplitude sqrt(2 kBT gamma)", std::sqrt(2.0 * kBT * (gamma + gamma_int)));

  vector_flag = 1;
  size_vector = 3;
  global_freq = 1;
  extvector = 0;
  dynamic_group_allow = 0;
  for (double &o : out) o = 0.0;
  cells = new RBCCells(lmp, ss, groupbit);
}

/* ---------------------------------------------------------------------- */

FixRBCLangevin::~FixRBCLangevin()
{
  delete cells;
}

/* ---------------------------------------------------------------------- */

int FixRBCLangevin::setmask()
{
  return POST_FORCE;
}

/* ---------------------------------------------------------------------- */

void FixRBCLangevin::init()
{
  if (utils::strmatch(update->integrate_style, "^respa"))
    error->all(FLERR, "Fix rbc/langevin does not support run_style respa");
  if (!atom->molecule_flag) error->all(FLERR, "Fix rbc/langevin needs molecule IDs: one molecule per cell");
  cells->init();
}

/* ---------------------------------------------------------------------- */

void FixRBCLangevin::setup(int vflag)
{
  cells->update_reference();
  post_force(vflag);
}

/* ---------------------------------------------------------------------- */

void FixRBCLangevin::post_force(int /*vflag*/)
{
  const int nc = cells->ncells();
  const int nlocal = atom->nlocal;
  const int *mask = atom->mask;
  const tagint *tag = atom->tag;
  const tagint *molecule = atom->molecule;
  const int *type = atom->type;
  const double *rmass = atom->rmass, *tmass = atom->mass;
  double **v = atom->v;
  double **f = atom->f;
  const bigint step = update->ntimestep;

  buf.assign((size_t) K * nc, 0.0);
  sum.resize((size_t) K * nc);
  noise.resize((size_t) 6 * nlocal);
  double y[3], c[3];
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    const int cell = cells->cell_of(molecule[i]);
    if (cell < 0) continue;
    double *g = &noise[6 * i];
    // two counters per atom and step: (ID, ID) for xi, (0, ID) for zeta (no atom has ID 0)
    RBCRandom::gaussian3_fast(seed, RBCRandom::SALT_THERMOSTAT, step, tag[i], tag[i], g);
    RBCRandom::gaussian3_fast(seed, RBCRandom::SALT_THERMOSTAT, step, 0, tag[i], g + 3);
    cells->unwrap(i, y);
    for (int k = 0; k < 3; k++) y[k] -= cells->ref[3 * cell + k];
    double *b = &buf[(size_t) K * cell];
    b[0] += 1.0;
    for (int k = 0; k < 3; k++) b[1 + k] += y[k];
    b[4] += y[0] * y[0];
    b[5] += y[1] * y[1];
    b[6] += y[2] * y[2];
    b[7] += y[0] * y[1];
    b[8] += y[0] * y[2];
    b[9] += y[1] * y[2];
    for (int k = 0; k < 3; k++) b[10 + k] += v[i][k];
    cross(y, v[i], c);
    for (int k = 0; k < 3; k++) b[13 + k] += c[k];
    for (int k = 0; k < 3; k++) b[16 + k] += g[3 + k];
    cross(y, g + 3, c);
    for (int k = 0; k < 3; k++) b[19 + k] += c[k];
    b[22] += rmass ? rmass[i] : tmass[type[i]];
  }
  MPI_Allreduce(buf.data(), sum.data(), K * nc, MPI_DOUBLE, MPI_SUM, world);

  centroid.resize(3 * nc);
  vel.resize(3 * nc);
  omega.resize(3 * nc);
  xibar.resize(3 * nc);
  oxi.resize(3 * nc);
  ke_trans = ke_rot = 0.0;
  dof_int = 0.0;
  int bad = -1;
  for (int cell = 0; cell < nc; cell++) {
    const double *s = &sum[(size_t) K * cell];
    const double n = s[0];
    double *yc = &centroid[3 * cell], *V = &vel[3 * cell], *w = &omega[3 * cell], *X = &xibar[3 * cell],
           *W = &oxi[3 * cell];
    for (int k = 0; k < 3; k++) yc[k] = V[k] = w[k] = X[k] = W[k] = 0.0;
    if (n < 1.0) continue;
    for (int k = 0; k < 3; k++) {
      yc[k] = s[1 + k] / n;
      V[k] = s[10 + k] / n;
      X[k] = s[16 + k] / n;
    }
    // inertia tensor about the centroid, unit weights: I = (tr S' ) 1 - S', S' = sum r r^T
    const double Sxx = s[4] - n * yc[0] * yc[0], Syy = s[5] - n * yc[1] * yc[1], Szz = s[6] - n * yc[2] * yc[2];
    const double Sxy = s[7] - n * yc[0] * yc[1], Sxz = s[8] - n * yc[0] * yc[2], Syz = s[9] - n * yc[1] * yc[2];
    const double tr = Sxx + Syy + Szz;
    const double I[6] = {tr - Sxx, tr - Syy, tr - Szz, -Sxy, -Sxz, -Syz};
    double inv[3][3];
    if (n < 3.0 || !inverse_sym3(I, inv)) {
      if (bad < 0) bad = cell;
      continue;
    }
    double L[3], Lx[3], t[3];
    cross(yc, &s[10], t);    // sum r x v = sum y x v - yc x sum v
    for (int k = 0; k < 3; k++) L[k] = s[13 + k] - t[k];
    cross(yc, &s[16], t);
    for (int k = 0; k < 3; k++) Lx[k] = s[19 + k] - t[k];
    for (int a = 0; a < 3; a++) {
      w[a] = inv[a][0] * L[0] + inv[a][1] * L[1] + inv[a][2] * L[2];
      W[a] = inv[a][0] * Lx[0] + inv[a][1] * Lx[1] + inv[a][2] * Lx[2];
    }
    const double mbar = s[22] / n;
    ke_trans += 0.5 * s[22] * (V[0] * V[0] + V[1] * V[1] + V[2] * V[2]);
    ke_rot += 0.5 * mbar * (w[0] * L[0] + w[1] * L[1] + w[2] * L[2]);
    dof_int += 3.0 * n - 6.0;
  }
  if (bad >= 0)
    error->all(FLERR,
               "Fix rbc/langevin: cell (molecule {}) has fewer than 3 atoms or all its atoms on a line: its rotation "
               "is undefined",
               cells->molid[bad]);

  const double dt = update->dt;
  const double a_out = std::sqrt(2.0 * kBT * gamma / dt), a_int = std::sqrt(2.0 * kBT * gamma_int / dt);
  ke_int_local = 0.0;
  double r[3], u[3], z[3];
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    const int cell = cells->cell_of(molecule[i]);
    if (cell < 0) continue;
    const double *g = &noise[6 * i];
    cells->unwrap(i, y);
    for (int k = 0; k < 3; k++) r[k] = y[k] - cells->ref[3 * cell + k] - centroid[3 * cell + k];
    cross(&omega[3 * cell], r, u);
    cross(&oxi[3 * cell], r, z);
    double u2 = 0.0;
    for (int k = 0; k < 3; k++) {
      u[k] = v[i][k] - vel[3 * cell + k] - u[k];                  // internal velocity
      z[k] = g[3 + k] - xibar[3 * cell + k] - z[k];               // internal part of the noise
      f[i][k] += -gamma * v[i][k] + a_out * g[k] - gamma_int * u[k] + a_int * z[k];
      u2 += u[k] * u[k];
    }
    ke_int_local += 0.5 * (rmass ? rmass[i] : tmass[type[i]]) * u2;
  }
  ke_step = step;
}

/* ----------------------------------------------------------------------
   1 internal, 2 translational, 3 rotational temperature (kBT units via force->boltz)
------------------------------------------------------------------------- */

double FixRBCLangevin::compute_vector(int n)
{
  if (out_step != ke_step) {
    double ke_int = 0.0;
    MPI_Allreduce(&ke_int_local, &ke_int, 1, MPI_DOUBLE, MPI_SUM, world);
    const double nc = cells->ncells(), kB = force->boltz;
    out[0] = dof_int > 0.0 ? 2.0 * ke_int / (dof_int * kB) : 0.0;
    out[1] = nc > 0 ? 2.0 * ke_trans / (3.0 * nc * kB) : 0.0;
    out[2] = nc > 0 ? 2.0 * ke_rot / (3.0 * nc * kB) : 0.0;
    out_step = ke_step;
  }
  return out[n];
}

/* ---------------------------------------------------------------------- */

double FixRBCLangevin::memory_usage()
{
  return (double) (buf.capacity() + sum.capacity() + noise.capacity() + 15.0 * centroid.size() / 3.0) *
      sizeof(double);
}
