/* ----------------------------------------------------------------------
   USER-RBC package for LAMMPS: erythrocyte membranes and suspensions.
   This software is distributed under the GNU General Public License.

   Compute rbc/shape: per-cell gyration tensor and its eigen-decomposition
   (Eigen's SelfAdjointEigenSolver), and the rouleau order of the gel, by
   the definitions of python/userrbc/gel/shape.py:
     G = <(x - xc)(x - xc)^T> over the cell's vertices, lambda1 <= lambda2
     <= lambda3, Rg^2 = sum lambda, b = lambda3 - (lambda1 + lambda2)/2,
     c = lambda2 - lambda1, kappa2 = 3/2 sum lambda^2/(sum lambda)^2 - 1/2,
     axis = eigenvector of lambda1 (sign: its largest component > 0);
   two contacting cells (rbc_gel.h) are face to face when their axes are
   within max_angle of each other and the line joining their centroids is
   within max_angle of both axes; rouleaux are the connected components
   of the face-to-face graph with >= 2 cells.
------------------------------------------------------------------------- */

#include "compute_rbc_shape.h"

#include "domain.h"
#include "error.h"
#include "math_const.h"
#include "memory.h"
#include "update.h"

#include "rbc_args.h"
#include "rbc_cells.h"

#include <Eigen/Dense>

#include <cmath>
#include <cstring>
#include <set>

using namespace LAMMPS_NS;

static const char *STYLE = "Compute rbc/shape";

ComputeRBCShape::ComputeRBCShape(LAMMPS *_lmp, int narg, char **arg) :
    Compute(_lmp, narg, arg), cells(nullptr), max_angle(30.0), computed_step(-1), nrows(0)
{
  // the Python analysis's default: the contact distance of the seed's adhesion, (26/7)^(1/6) 0.6 um
  rule = RBCGel::lj_rule(1.0, 0.6, 1.2);
  rule.describe = fmt::format("vertex distance < {:.6g} (default: (26/7)^(1/6) x 0.6)", rule.distance);
  int iarg = 3;
  while (iarg < narg) {
    if (strcmp(arg[iarg], "contact") == 0) {
      iarg += 1 + RBCGel::parse_contact(lmp, STYLE, narg, arg, iarg + 1, rule);
    } else if (strcmp(arg[iarg], "angle") == 0) {
      if (iarg + 1 >= narg) error->all(FLERR, "{}: 'angle' needs a value (degrees)", STYLE);
      max_angle = RBCArgs::number(FLERR, lmp, STYLE, "angle", arg[iarg + 1], RBCArgs::interval(0, 90, true, false));
      iarg += 2;
    } else {
      error->all(FLERR, "Unknown compute rbc/shape keyword '{}' (contact, angle)", arg[iarg]);
    }
  }
  array_flag = 1;
  size_array_cols = NCOLS;
  size_array_rows = 0;
  size_array_rows_variable = 1;
  extarray = 0;
  vector_flag = 1;
  size_vector = NVEC;
  extvector = 0;
  array = nullptr;
  vector = new double[size_vector];
  for (int i = 0; i < size_vector; i++) vector[i] = 0.0;
  cells = new RBCCells(lmp, STYLE, groupbit);
}

ComputeRBCShape::~ComputeRBCShape()
{
  delete cells;
  delete[] vector;
  memory->destroy(array);
}

void ComputeRBCShape::init()
{
  cells->init();
  computed_step = -1;
  if (cells->ncells() != nrows) {
    nrows = cells->ncells();
    memory->destroy(array);
    memory->create(array, nrows, size_array_cols, "rbc/shape:array");
  }
  size_array_rows = nrows;
}

/* ---------------------------------------------------------------------- */

void ComputeRBCShape::evaluate()
{
  if (computed_step == update->ntimestep) return;
  cells->update_reference();
  RBCGel::Frame fr;
  RBCGel::centroid_gyration(lmp, cells, groupbit, STYLE, fr);
  const int nc = nrows;
  const double L[3] = {domain->xprd, domain->yprd, domain->zprd};

  std::vector<std::array<double, 3>> axis(nc);
  double srg = 0.0, sb = 0.0, sc = 0.0, sk = 0.0;
  for (int c = 0; c < nc; c++) {
    const double *g = &fr.gyration[6 * (size_t) c];
    Eigen::Matrix3d m;
    m << g[0], g[3], g[4], g[3], g[1], g[5], g[4], g[5], g[2];
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(m);
    const Eigen::Vector3d lam = es.eigenvalues();
    Eigen::Vector3d n = es.eigenvectors().col(0);
    Eigen::Index imax;
    n.cwiseAbs().maxCoeff(&imax);
    if (n(imax) < 0) n = -n;
    const double s = lam.sum();
    const double rg = std::sqrt(std::max(s, 0.0));
    const double b = lam(2) - 0.5 * (lam(0) + lam(1));
    const double cy = lam(1) - lam(0);
    const double k2 = s > 0.0 ? 1.5 * lam.squaredNorm() / (s * s) - 0.5 : 0.0;
    axis[c] = {n(0), n(1), n(2)};
    double cen[3] = {fr.centroid[3 * c], fr.centroid[3 * c + 1], fr.centroid[3 * c + 2]};
    domain->remap(cen);
    double *row = array[c];
    row[0] = (double) cells->molid[c];
    row[1] = lam(0);
    row[2] = lam(1);
    row[3] = lam(2);
    row[4] = rg;
    row[5] = b;
    row[6] = cy;
    row[7] = k2;
    row[8] = n(0);
    row[9] = n(1);
    row[10] = n(2);
    row[11] = cen[0];
    row[12] = cen[1];
    row[13] = cen[2];
    srg += rg;
    sb += b;
    sc += cy;
    sk += k2;
  }

  // face-to-face pairs among contacts: d = c_b - n L - c_a within max_angle of both axes, axes aligned
  const std::vector<RBCGel::Edge> edges = RBCGel::contacts(lmp, cells, groupbit, STYLE, fr, rule.distance);
  const double cs = std::cos(max_angle * MathConst::MY_PI / 180.0);
  std::set<std::array<int, 2>> f2f;
  for (const RBCGel::Edge &e : edges) {
    const int a = e[0], b = e[1];
    double d[3], dn = 0.0;
    for (int k = 0; k < 3; k++) {
      d[k] = fr.centroid[3 * b + k] - e[2 + k] * L[k] - fr.centroid[3 * a + k];
      dn += d[k] * d[k];
    }
    dn = std::sqrt(dn);
    if (dn <= 0.0) continue;
    double nab = 0.0, da = 0.0, db = 0.0;
    for (int k = 0; k < 3; k++) {
      nab += axis[a][k] * axis[b][k];
      da += d[k] / dn * axis[a][k];
      db += d[k] / dn * axis[b][k];
    }
    if (std::fabs(nab) >= cs && std::fabs(da) >= cs && std::fabs(db) >= cs) f2f.insert({a, b});
  }
  std::vector<std::array<int, 2>> pairs(f2f.begin(), f2f.end());
  std::vector<int> nf(nc, 0);
  for (const auto &p : pairs) {
    nf[p[0]]++;
    nf[p[1]]++;
  }
  std::vector<int> rsize, csize;
  const std::vector<int> rlab = RBCGel::cluster_labels(nc, pairs, rsize);
  std::vector<std::array<int, 2>> cpairs;
  for (const RBCGel::Edge &e : edges) cpairs.push_back({e[0], e[1]});
  const std::vector<int> clab = RBCGel::cluster_labels(nc, cpairs, csize);

  int nin = 0, nroul = 0, maxr = 0, sumr = 0;
  for (int c = 0; c < nc; c++) {
    array[c][14] = nf[c];
    array[c][15] = rsize[rlab[c]];
    nin += nf[c] > 0;
  }
  for (int s : rsize)
    if (s >= 2) {
      nroul++;
      sumr += s;
      maxr = std::max(maxr, s);
    }
  // nematic order of all axes, and the cell-weighted mean over contact clusters of >= 2 cells
  double scl = 0.0;
  int wsum = 0;
  for (size_t k = 0; k < csize.size(); k++) {
    if (csize[k] < 2) continue;
    std::vector<std::array<double, 3>> ax;
    for (int c = 0; c < nc; c++)
      if (clab[c] == (int) k) ax.push_back(axis[c]);
    scl += RBCGel::nematic(ax) * (double) ax.size();
    wsum += (int) ax.size();
  }
  vector[0] = nc;
  vector[1] = srg / nc;
  vector[2] = sb / nc;
  vector[3] = sc / nc;
  vector[4] = sk / nc;
  vector[5] = RBCGel::nematic(axis);
  vector[6] = wsum ? scl / wsum : 0.0;
  vector[7] = (double) pairs.size();
  vector[8] = 2.0 * (double) pairs.size() / nc;
  vector[9] = (double) nin / nc;
  vector[10] = nroul;
  vector[11] = nroul ? (double) sumr / nroul : 0.0;
  vector[12] = maxr;
  computed_step = update->ntimestep;
}

void ComputeRBCShape::compute_vector()
{
  invoked_vector = update->ntimestep;
  evaluate();
}

void ComputeRBCShape::compute_array()
{
  invoked_array = update->ntimestep;
  evaluate();
}
