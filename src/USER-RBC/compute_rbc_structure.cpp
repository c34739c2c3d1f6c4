/* ----------------------------------------------------------------------
   USER-RBC package for LAMMPS: erythrocyte membranes and suspensions.
   This software is distributed under the GNU General Public License.

   Compute rbc/structure: S(q) = |sum_r drho(r) exp(-i q.r)|^2 / N of the
   group's atom density rho on a grid (nearest-grid-point counts, drho =
   rho - mean, N = atoms in the group), averaged over shells of |q| of
   width 2 pi / L_max up to q_max = min_k pi n_k / L_k; the shell of a mode
   is floor(|q| / width + 1/2).  The same definition in Python:
   userrbc.gel.structure.vertex_structure_factor.  Atoms are binned at
   f = (x - boxlo)/L wrapped into [0, 1): cell floor(f n).
------------------------------------------------------------------------- */

#include "compute_rbc_structure.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "math_const.h"
#include "memory.h"
#include "update.h"

#include "rbc_args.h"

#include <fftw3.h>

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using MathConst::MY_PI;

static const char *STYLE = "Compute rbc/structure";

ComputeRBCStructure::ComputeRBCStructure(LAMMPS *_lmp, int narg, char **arg) :
    Compute(_lmp, narg, arg), nbins(0), computed_step(-1), fft_in(nullptr), fft_out(nullptr), plan(nullptr)
{
  // compute ID group rbc/structure n  |  nx ny nz
  if (narg != 4 && narg != 6)
    error->all(FLERR, "Illegal compute rbc/structure command: expected 'rbc/structure <n>' or "
                      "'rbc/structure <nx> <ny> <nz>' (grid points per box edge), got {} arguments",
               narg - 3);
  for (int k = 0; k < 3; k++)
    n[k] = (int) RBCArgs::integer(FLERR, lmp, STYLE, narg == 4 ? "grid n" : fmt::format("grid n{}", "xyz"[k]),
                                  arg[narg == 4 ? 3 : 3 + k], 2, 1024);
  if ((double) n[0] * n[1] * n[2] > 1.1e9)
    error->all(FLERR, "{}: grid {} x {} x {} is too large", STYLE, n[0], n[1], n[2]);
  array_flag = 1;
  size_array_cols = 3;
  extarray = 0;
  vector_flag = 1;
  size_vector = 4;
  extvector = 0;
  vector = new double[size_vector];
  for (int i = 0; i < size_vector; i++) vector[i] = 0.0;
  array = nullptr;
  grid.assign((size_t) n[0] * n[1] * n[2], 0.0);
  if (comm->me == 0) {
    total.assign(grid.size(), 0.0);
    fft_in = (double *) fftw_malloc(sizeof(double) * grid.size());
    fft_out = fftw_malloc(sizeof(fftw_complex) * (size_t) n[0] * n[1] * (n[2] / 2 + 1));
    plan = fftw_plan_dft_r2c_3d(n[0], n[1], n[2], fft_in, (fftw_complex *) fft_out, FFTW_ESTIMATE);
    if (!plan) error->one(FLERR, "{}: FFTW could not plan the {} x {} x {} transform", STYLE, n[0], n[1], n[2]);
  }
  // the shells are fixed by the box at definition (a box that changes later keeps them; q beyond the last
  // shell is left out)
  double width, qmax;
  shells(width, qmax);
  nbins = (int) (qmax / width) + 1;
  size_array_rows = nbins;
  memory->create(array, nbins, 3, "rbc/structure:array");
}

ComputeRBCStructure::~ComputeRBCStructure()
{
  delete[] vector;
  memory->destroy(array);
  if (plan) fftw_destroy_plan((fftw_plan) plan);
  if (fft_in) fftw_free(fft_in);
  if (fft_out) fftw_free(fft_out);
}

void ComputeRBCStructure::shells(double &width, double &qmax) const
{
  const double L[3] = {domain->xprd, domain->yprd, domain->zprd};
  width = 2.0 * MY_PI / std::max(L[0], std::max(L[1], L[2]));
  qmax = std::min(MY_PI * n[0] / L[0], std::min(MY_PI * n[1] / L[1], MY_PI * n[2] / L[2]));
}

void ComputeRBCStructure::init()
{
  if (domain->triclinic) error->all(FLERR, "{} needs an orthogonal box", STYLE);
  if (domain->dimension != 3) error->all(FLERR, "{} needs a 3d system", STYLE);
  computed_step = -1;
}

void ComputeRBCStructure::evaluate()
{
  if (computed_step == update->ntimestep) return;
  const double lo[3] = {domain->boxlo[0], domain->boxlo[1], domain->boxlo[2]};
  const double L[3] = {domain->xprd, domain->yprd, domain->zprd};
  double **x = atom->x;
  const int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  std::fill(grid.begin(), grid.end(), 0.0);
  double mine = 0.0;
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    int idx[3];
    for (int k = 0; k < 3; k++) {
      double f = (x[i][k] - lo[k]) / L[k];
      f -= std::floor(f);
      idx[k] = std::min((int) (f * n[k]), n[k] - 1);
    }
    grid[((size_t) idx[0] * n[1] + idx[1]) * n[2] + idx[2]] += 1.0;
    mine += 1.0;
  }
  double natoms = 0.0;
  MPI_Allreduce(&mine, &natoms, 1, MPI_DOUBLE, MPI_SUM, world);
  if (natoms <= 0.0) error->all(FLERR, "{}: the group has no atoms", STYLE);
  MPI_Reduce(grid.data(), comm->me == 0 ? total.data() : nullptr, (int) grid.size(), MPI_DOUBLE, MPI_SUM, 0, world);

  for (int b = 0; b < nbins; b++) array[b][0] = array[b][1] = array[b][2] = 0.0;
  if (comm->me == 0) {
    const double mean = natoms / (double) grid.size();
    for (size_t g = 0; g < grid.size(); g++) fft_in[g] = total[g] - mean;
    fftw_execute((fftw_plan) plan);
    const fftw_complex *out = (const fftw_complex *) fft_out;
    double width, qmax;
    shells(width, qmax);
    const int nzh = n[2] / 2 + 1;
    auto freq = [](int i, int m) { return i <= (m - 1) / 2 ? i : i - m; };    // numpy.fft.fftfreq order
    // q = 2 pi k / (n (L/n)), rounded as numpy.fft.fftfreq(n, L/n) does
    double val[3];
    for (int d = 0; d < 3; d++) val[d] = 1.0 / (n[d] * (L[d] / n[d]));
    for (int i = 0; i < n[0]; i++) {
      const double qx = 2.0 * MY_PI * (freq(i, n[0]) * val[0]);
      for (int j = 0; j < n[1]; j++) {
        const double qy = 2.0 * MY_PI * (freq(j, n[1]) * val[1]);
        for (int k = 0; k < nzh; k++) {
          const double qz = 2.0 * MY_PI * (freq(k, n[2]) * val[2]);
          const double q = std::sqrt(qx * qx + qy * qy + qz * qz);
          const int b = (int) std::floor(q / width + 0.5);
          if (b >= nbins) continue;
          const fftw_complex &c = out[((size_t) i * n[1] + j) * nzh + k];
          const double s = (c[0] * c[0] + c[1] * c[1]) / natoms;
          // a mode of the half spectrum 0 < kz < nz/2 stands for itself and its conjugate (same |q|)
          const double w = (k == 0 || (n[2] % 2 == 0 && k == n[2] / 2)) ? 1.0 : 2.0;
          array[b][1] += w * s;
          array[b][2] += w;
        }
      }
    }
    for (int b = 0; b < nbins; b++) {
      array[b][0] = b * width;
      if (array[b][2] > 0.0) array[b][1] /= array[b][2];
    }
  }
  MPI_Bcast(&array[0][0], 3 * nbins, MPI_DOUBLE, 0, world);
  int ipk = -1;
  for (int b = 1; b < nbins; b++)
    if (array[b][2] > 0.0 && (ipk < 0 || array[b][1] > array[ipk][1])) ipk = b;
  vector[0] = ipk > 0 ? array[ipk][0] : 0.0;
  vector[1] = ipk > 0 ? 2.0 * MY_PI / array[ipk][0] : 0.0;
  vector[2] = natoms;
  vector[3] = nbins;
  computed_step = update->ntimestep;
}

void ComputeRBCStructure::compute_vector()
{
  invoked_vector = update->ntimestep;
  evaluate();
}

void ComputeRBCStructure::compute_array()
{
  invoked_array = update->ntimestep;
  evaluate();
}

double ComputeRBCStructure::memory_usage()
{
  double bytes = (double) grid.size() * sizeof(double) * (comm->me == 0 ? 3.0 : 1.0);
  if (comm->me == 0) bytes += (double) n[0] * n[1] * (n[2] / 2 + 1) * sizeof(fftw_complex);
  return bytes;
}
