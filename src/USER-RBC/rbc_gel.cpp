/* ----------------------------------------------------------------------
   USER-RBC package for LAMMPS: erythrocyte membranes and suspensions.
   This software is distributed under the GNU General Public License.

   In-situ gel analysis shared by compute rbc/shape and rbc/clusters
   (rbc_gel.h).  Eigen for the small dense linear algebra.
------------------------------------------------------------------------- */

#include "rbc_gel.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "lammps.h"

#include "rbc_args.h"
#include "rbc_cells.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <deque>
#include <numeric>
#include <set>
#include <unordered_map>

using namespace LAMMPS_NS;

RBCGel::ContactRule RBCGel::lj_rule(double eps, double sigma, double rc)
{
  ContactRule r;
  const double rmin = std::pow(2.0, 1.0 / 6.0) * sigma;
  if (eps <= 0.0 || rc <= rmin * (1.0 + 1e-12)) {
    r.distance = 0.0;
    r.describe = fmt::format("LJ eps = {}, sigma = {}, rc = {}: repulsive only (no attractive well), no contacts",
                             eps, sigma, rc);
  } else {
    r.distance = std::min(std::pow(26.0 / 7.0, 1.0 / 6.0) * sigma, rc);
    r.describe = fmt::format("LJ eps = {}, sigma = {}, rc = {}: r < (26/7)^(1/6) sigma = {:.6g}", eps, sigma, rc,
                             r.distance);
  }
  return r;
}

int RBCGel::parse_contact(LAMMPS *lmp, const std::string &style, int narg, char **arg, int iarg, ContactRule &rule)
{
  if (iarg >= narg) lmp->error->all(FLERR, "{}: 'contact' needs a distance or 'lj eps sigma rc'", style);
  if (std::string(arg[iarg]) == "lj") {
    if (iarg + 4 > narg) lmp->error->all(FLERR, "{}: 'contact lj' needs eps sigma rc", style);
    const double eps = RBCArgs::number(FLERR, lmp, style, "contact lj eps", arg[iarg + 1], RBCArgs::nonneg());
    const double sigma = RBCArgs::number(FLERR, lmp, style, "contact lj sigma", arg[iarg + 2], RBCArgs::positive());
    const double rc = RBCArgs::number(FLERR, lmp, style, "contact lj rc", arg[iarg + 3], RBCArgs::positive());
    rule = lj_rule(eps, sigma, rc);
    return 4;
  }
  rule.distance = RBCArgs::number(FLERR, lmp, style, "contact distance", arg[iarg], RBCArgs::nonneg());
  rule.describe = fmt::format("vertex distance < {}", rule.distance);
  return 1;
}

/* ---------------------------------------------------------------------- */

void RBCGel::centroid_gyration(LAMMPS *lmp, RBCCells *cells, int groupbit, const std::string &style, Frame &fr)
{
  Atom *atom = lmp->atom;
  Domain *domain = lmp->domain;
  const int nc = cells->ncells();
  const int nlocal = atom->nlocal;
  const int *mask = atom->mask;
  const tagint *molecule = atom->molecule;
  // per cell: count, sum d (3), sum d d (6), d relative to the reference atom
  std::vector<double> buf(10 * (size_t) nc, 0.0), sum(10 * (size_t) nc, 0.0);
  double u[3];
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    const int c = cells->cell_of(molecule[i]);
    if (c < 0) continue;
    cells->unwrap(i, u);
    const double d0 = u[0] - cells->ref[3 * c], d1 = u[1] - cells->ref[3 * c + 1], d2 = u[2] - cells->ref[3 * c + 2];
    double *b = &buf[10 * (size_t) c];
    b[0] += 1.0;
    b[1] += d0;
    b[2] += d1;
    b[3] += d2;
    b[4] += d0 * d0;
    b[5] += d1 * d1;
    b[6] += d2 * d2;
    b[7] += d0 * d1;
    b[8] += d0 * d2;
    b[9] += d1 * d2;
  }
  MPI_Allreduce(buf.data(), sum.data(), 10 * nc, MPI_DOUBLE, MPI_SUM, lmp->world);
  fr.centroid.assign(3 * (size_t) nc, 0.0);
  fr.gyration.assign(6 * (size_t) nc, 0.0);
  fr.nvert.assign(nc, 0);
  for (int c = 0; c < nc; c++) {
    const double *s = &sum[10 * (size_t) c];
    const double n = s[0];
    fr.nvert[c] = (bigint) n;
    if (n <= 0.0) continue;
    const double m[3] = {s[1] / n, s[2] / n, s[3] / n};
    for (int k = 0; k < 3; k++) fr.centroid[3 * c + k] = cells->ref[3 * c + k] + m[k];
    double *g = &fr.gyration[6 * (size_t) c];
    g[0] = s[4] / n - m[0] * m[0];
    g[1] = s[5] / n - m[1] * m[1];
    g[2] = s[6] / n - m[2] * m[2];
    g[3] = s[7] / n - m[0] * m[1];
    g[4] = s[8] / n - m[0] * m[2];
    g[5] = s[9] / n - m[1] * m[2];
  }
  // the cell frame: every vertex within half a box edge of its cell's centroid (periodic directions)
  const double L[3] = {domain->xprd, domain->yprd, domain->zprd};
  const int per[3] = {domain->xperiodic, domain->yperiodic, domain->zperiodic};
  std::string msg;
  for (int i = 0; i < nlocal && msg.empty(); i++) {
    if (!(mask[i] & groupbit)) continue;
    const int c = cells->cell_of(molecule[i]);
    if (c < 0) continue;
    cells->unwrap(i, u);
    for (int k = 0; k < 3; k++)
      if (per[k] && std::fabs(u[k] - fr.centroid[3 * c + k]) >= 0.5 * L[k]) {
        msg = fmt::format("{}: molecule {} extends more than half a box edge ({}) from its centroid along {} (atom "
                          "{}): the box is too small for the cell, or its image flags are not those of one "
                          "contiguous cell",
                          style, cells->molid[c], 0.5 * L[k], "xyz"[k], atom->tag[i]);
        break;
      }
  }
  cells->error_all_if(!msg.empty(), msg);
}

/* ---------------------------------------------------------------------- */

std::vector<RBCGel::Edge> RBCGel::contacts(LAMMPS *lmp, RBCCells *cells, int groupbit, const std::string &style,
                                           const Frame &fr, double distance)
{
  Atom *atom = lmp->atom;
  Domain *domain = lmp->domain;
  Comm *comm = lmp->comm;
  std::vector<Edge> edges;
  if (distance > 0.0) {
    if (domain->triclinic) lmp->error->all(FLERR, "{}: contacts need an orthogonal box", style);
    const int per[3] = {domain->xperiodic, domain->yperiodic, domain->zperiodic};
    const double L[3] = {domain->xprd, domain->yprd, domain->zprd};
    for (int k = 0; k < 3; k++)
      if (comm->cutghost[k] < distance)
        lmp->error->all(FLERR,
                        "{}: the ghost-atom cutoff {} is shorter than the contact distance {}: raise it with "
                        "'comm_modify cutoff'",
                        style, comm->cutghost[k], distance);
    double **x = atom->x;
    const int *mask = atom->mask;
    const tagint *molecule = atom->molecule;
    const int nlocal = atom->nlocal, nall = nlocal + atom->nghost;
    // owned and ghost vertices of the group, binned on a grid of edge 'distance'
    std::vector<int> cell(nall, -1), next(nall, -1);
    std::unordered_map<int64_t, int> head;
    const double inv = 1.0 / distance;
    auto key = [&](int bx, int by, int bz) -> int64_t {
      return ((int64_t) (bx + (1 << 20)) << 42) | ((int64_t) (by + (1 << 20)) << 21) | (int64_t) (bz + (1 << 20));
    };
    auto bin = [&](const double *p, int *b) {
      for (int k = 0; k < 3; k++) b[k] = (int) std::floor(p[k] * inv);
    };
    for (int i = 0; i < nall; i++) {
      if (!(mask[i] & groupbit)) continue;
      cell[i] = cells->cell_of(molecule[i]);
      if (cell[i] < 0) continue;
      int b[3];
      bin(x[i], b);
      auto it = head.find(key(b[0], b[1], b[2]));
      if (it == head.end()) {
        head.emplace(key(b[0], b[1], b[2]), i);
      } else {
        next[i] = it->second;
        it->second = i;
      }
    }
    // image of vertex i relative to its cell's centroid: the cell-frame position is x_i + m L
    auto image = [&](int i, int *m) {
      const double *cen = &fr.centroid[3 * (size_t) cell[i]];
      for (int k = 0; k < 3; k++) m[k] = per[k] ? (int) std::lround((cen[k] - x[i][k]) / L[k]) : 0;
    };
    const double d2max = distance * distance;
    std::set<Edge> found;
    for (int i = 0; i < nlocal; i++) {
      if (cell[i] < 0) continue;
      int b[3];
      bin(x[i], b);
      for (int dx = -1; dx <= 1; dx++)
        for (int dy = -1; dy <= 1; dy++)
          for (int dz = -1; dz <= 1; dz++) {
            auto it = head.find(key(b[0] + dx, b[1] + dy, b[2] + dz));
            if (it == head.end()) continue;
            for (int j = it->second; j >= 0; j = next[j]) {
              if (cell[j] == cell[i] || (j < nlocal && j < i)) continue;
              const double ex = x[j][0] - x[i][0], ey = x[j][1] - x[i][1], ez = x[j][2] - x[i][2];
              if (ex * ex + ey * ey + ez * ez >= d2max) continue;
              int mi[3], mj[3];
              image(i, mi);
              image(j, mj);
              int a = cell[i], c = cell[j], n[3] = {mj[0] - mi[0], mj[1] - mi[1], mj[2] - mi[2]};
              if (a > c) {
                std::swap(a, c);
                for (int &v : n) v = -v;
              }
              found.insert(Edge{a, c, n[0], n[1], n[2]});
            }
          }
    }
    for (const Edge &e : found) edges.push_back(e);
  }
  // gather to every rank, sorted and unique
  const int nmine = 5 * (int) edges.size();
  std::vector<int> counts(comm->nprocs), displs(comm->nprocs, 0);
  MPI_Allgather(&nmine, 1, MPI_INT, counts.data(), 1, MPI_INT, lmp->world);
  int ntotal = 0;
  for (int p = 0; p < comm->nprocs; p++) {
    displs[p] = ntotal;
    ntotal += counts[p];
  }
  std::vector<int> mine(std::max(nmine, 1)), all(std::max(ntotal, 1));
  for (size_t e = 0; e < edges.size(); e++)
    for (int k = 0; k < 5; k++) mine[5 * e + k] = edges[e][k];
  MPI_Allgatherv(mine.data(), nmine, MPI_INT, all.data(), counts.data(), displs.data(), MPI_INT, lmp->world);
  std::vector<Edge> out(ntotal / 5);
  for (size_t e = 0; e < out.size(); e++)
    for (int k = 0; k < 5; k++) out[e][k] = all[5 * e + k];
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

/* ---------------------------------------------------------------------- */

std::vector<int> RBCGel::cluster_labels(int n, const std::vector<std::array<int, 2>> &pairs, std::vector<int> &sizes)
{
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  };
  for (const auto &p : pairs) {
    const int ra = find(p[0]), rb = find(p[1]);
    if (ra != rb) parent[std::max(ra, rb)] = std::min(ra, rb);
  }
  // components: root -> (size, lowest cell index), ordered by decreasing size, then lowest index
  std::vector<int> root(n), csize(n, 0), first(n, n);
  for (int a = 0; a < n; a++) {
    root[a] = find(a);
    csize[root[a]]++;
    first[root[a]] = std::min(first[root[a]], a);
  }
  std::vector<int> roots;
  for (int a = 0; a < n; a++)
    if (root[a] == a) roots.push_back(a);
  std::sort(roots.begin(), roots.end(), [&](int p, int q) {
    return csize[p] != csize[q] ? csize[p] > csize[q] : first[p] < first[q];
  });
  std::vector<int> label_of_root(n, -1);
  sizes.assign(roots.size(), 0);
  for (size_t k = 0; k < roots.size(); k++) {
    label_of_root[roots[k]] = (int) k;
    sizes[k] = csize[roots[k]];
  }
  std::vector<int> lab(n);
  for (int a = 0; a < n; a++) lab[a] = label_of_root[root[a]];
  return lab;
}

std::vector<std::vector<std::array<int, 3>>> RBCGel::wrapping(int n, const std::vector<Edge> &edges,
                                                              const std::vector<int> &labels, int nlabels)
{
  struct Link {
    int b, n[3];
  };
  std::vector<std::vector<Link>> adj(n);
  for (const Edge &e : edges) {
    adj[e[0]].push_back({e[1], {e[2], e[3], e[4]}});
    adj[e[1]].push_back({e[0], {-e[2], -e[3], -e[4]}});
  }
  std::vector<std::array<int, 3>> off(n, {0, 0, 0});
  std::vector<char> seen(n, 0);
  std::vector<std::set<std::array<int, 3>>> ws(nlabels);
  for (int start = 0; start < n; start++) {
    if (seen[start]) continue;
    seen[start] = 1;
    std::deque<int> q{start};
    auto &w = ws[labels[start]];
    while (!q.empty()) {
      const int a = q.front();
      q.pop_front();
      for (const Link &l : adj[a]) {
        const std::array<int, 3> pred = {off[a][0] - l.n[0], off[a][1] - l.n[1], off[a][2] - l.n[2]};
        if (!seen[l.b]) {
          seen[l.b] = 1;
          off[l.b] = pred;
          q.push_back(l.b);
        } else {
          std::array<int, 3> v = {off[l.b][0] - pred[0], off[l.b][1] - pred[1], off[l.b][2] - pred[2]};
          if (v[0] || v[1] || v[2]) {
            if (v[0] < 0 || (v[0] == 0 && (v[1] < 0 || (v[1] == 0 && v[2] < 0))))
              for (int &c : v) c = -c;
            w.insert(v);
          }
        }
      }
    }
  }
  std::vector<std::vector<std::array<int, 3>>> out(nlabels);
  for (int k = 0; k < nlabels; k++) out[k].assign(ws[k].begin(), ws[k].end());
  return out;
}

int RBCGel::rank(const std::vector<std::array<int, 3>> &w)
{
  if (w.empty()) return 0;
  Eigen::MatrixXd m((Eigen::Index) w.size(), 3);
  for (size_t r = 0; r < w.size(); r++)
    for (int k = 0; k < 3; k++) m((Eigen::Index) r, k) = w[r][k];
  return (int) Eigen::FullPivLU<Eigen::MatrixXd>(m).rank();
}

double RBCGel::nematic(const std::vector<std::array<double, 3>> &axes)
{
  if (axes.empty()) return 0.0;
  Eigen::Matrix3d q = Eigen::Matrix3d::Zero();
  for (const auto &a : axes) {
    Eigen::Vector3d v(a[0], a[1], a[2]);
    v.normalize();
    q += v * v.transpose();
  }
  q = 1.5 * q / (double) axes.size() - 0.5 * Eigen::Matrix3d::Identity();
  return Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(q, Eigen::EigenvaluesOnly).eigenvalues()(2);
}
