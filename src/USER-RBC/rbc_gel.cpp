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
#include <cstdlib>
#include <deque>
#include <limits>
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

/* ----------------------------------------------------------------------
   pores (compute rbc/pores): python/userrbc/gel/pores.py, geometry.py
------------------------------------------------------------------------- */

std::vector<double> RBCGel::allgather(LAMMPS *lmp, const std::vector<double> &mine)
{
  const int nprocs = lmp->comm->nprocs;
  const int n = (int) mine.size();
  std::vector<int> counts(nprocs), displs(nprocs, 0);
  MPI_Allgather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, lmp->world);
  bigint total = 0;
  for (int p = 0; p < nprocs; p++) {
    displs[p] = (int) total;
    total += counts[p];
  }
  if (total > MAXSMALLINT) lmp->error->all(FLERR, "USER-RBC: too much data to gather ({} values)", total);
  std::vector<double> all(std::max<bigint>(total, 1));
  std::vector<double> buf(mine);
  if (buf.empty()) buf.push_back(0.0);
  MPI_Allgatherv(buf.data(), n, MPI_DOUBLE, all.data(), counts.data(), displs.data(), MPI_DOUBLE, lmp->world);
  all.resize(total);
  return all;
}

void RBCGel::gather_mesh(LAMMPS *lmp, RBCCells *cells, int groupbit, const std::string &style, Mesh &m,
                         bool faces_too)
{
  Atom *atom = lmp->atom;
  Domain *domain = lmp->domain;
  const double lo[3] = {domain->boxlo[0], domain->boxlo[1], domain->boxlo[2]};
  const double L[3] = {domain->xprd, domain->yprd, domain->zprd};
  double **x = atom->x;
  const int *mask = atom->mask;
  const tagint *molecule = atom->molecule;
  const imageint *image = atom->image;
  const int nlocal = atom->nlocal;
  // vertices: (cell, tag, position) of the owned atoms, position = (x - lo) + image L as in the dump
  std::vector<double> mine;
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    const int c = cells->cell_of(molecule[i]);
    if (c < 0) continue;
    const imageint im = image[i];
    const int ib[3] = {(int) (im & IMGMASK) - IMGMAX, (int) (im >> IMGBITS & IMGMASK) - IMGMAX,
                       (int) (im >> IMG2BITS) - IMGMAX};
    mine.push_back(c);
    mine.push_back((double) atom->tag[i]);
    for (int k = 0; k < 3; k++) mine.push_back((x[i][k] - lo[k]) + ib[k] * L[k]);
  }
  const std::vector<double> all = allgather(lmp, mine);
  const size_t nv = all.size() / 5;
  std::vector<size_t> order(nv);
  std::iota(order.begin(), order.end(), (size_t) 0);
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return all[5 * a] != all[5 * b] ? all[5 * a] < all[5 * b] : all[5 * a + 1] < all[5 * b + 1];
  });
  const int nc = cells->ncells();
  const bool same = m.tag.size() == nv;
  m.x.resize(3 * nv);
  m.vcell.resize(nv);
  m.tag.resize(nv);
  m.first.assign(nc + 1, 0);
  bool changed = !same;
  for (size_t r = 0; r < nv; r++) {
    const double *a = &all[5 * order[r]];
    const int c = (int) a[0];
    const tagint t = (tagint) a[1];
    if (m.vcell[r] != c || m.tag[r] != t) changed = true;
    m.vcell[r] = c;
    m.tag[r] = t;
    m.first[c + 1]++;
    for (int k = 0; k < 3; k++) m.x[3 * r + k] = a[2 + k];
  }
  for (int c = 0; c < nc; c++) m.first[c + 1] += m.first[c];
  if (changed && !faces_too)
    lmp->error->all(FLERR, "{}: the atoms of the group's cells changed since the faces were gathered", style);

  if (faces_too) {
    std::vector<double> fm;
    const tagint *tag = atom->tag;
    for (const RBCCells::FaceRef &f : cells->faces()) {
      fm.push_back(f.cell);
      fm.push_back((double) tag[f.i1]);
      fm.push_back((double) tag[f.i2]);
      fm.push_back((double) tag[f.i3]);
    }
    const std::vector<double> fa = allgather(lmp, fm);
    const size_t nf = fa.size() / 4;
    std::vector<std::array<double, 4>> fs(nf);
    for (size_t f = 0; f < nf; f++) fs[f] = {fa[4 * f], fa[4 * f + 1], fa[4 * f + 2], fa[4 * f + 3]};
    std::sort(fs.begin(), fs.end());
    m.face.resize(nf);
    m.fcell.resize(nf);
    std::string msg;
    for (size_t f = 0; f < nf && msg.empty(); f++) {
      const int c = (int) fs[f][0];
      m.fcell[f] = c;
      for (int k = 0; k < 3; k++) {
        const tagint t = (tagint) fs[f][1 + k];
        auto b = m.tag.begin() + m.first[c], e = m.tag.begin() + m.first[c + 1];
        auto it = std::lower_bound(b, e, t);
        if (it == e || *it != t) {
          msg = fmt::format("{}: atom {} of a face of molecule {} is not in the group", style, t, cells->molid[c]);
          break;
        }
        m.face[f][k] = (int) (it - m.tag.begin());
      }
    }
    if (!msg.empty()) lmp->error->all(FLERR, msg);
  }
  // every edge shorter than half a box edge in the unwrapped frame
  for (size_t f = 0; f < m.face.size(); f++)
    for (int e = 0; e < 3; e++) {
      const int a = m.face[f][e], b = m.face[f][(e + 1) % 3];
      for (int k = 0; k < 3; k++)
        if (std::fabs(m.x[3 * a + k] - m.x[3 * b + k]) >= 0.5 * L[k])
          lmp->error->all(FLERR,
                          "{}: the edge {}-{} of molecule {} spans {} along {} in the unwrapped frame, more than half "
                          "the box: its image flags do not make the cell contiguous, or the cell is too large",
                          style, m.tag[a], m.tag[b], cells->molid[m.fcell[f]], std::fabs(m.x[3 * a + k] - m.x[3 * b + k]),
                          "xyz"[k]);
    }
}

/* ---------------------------------------------------------------------- */

void RBCGel::line_crossings(const Mesh &m, const double *L, const LineGrid &g, const std::vector<char> *want,
                            std::vector<Crossing> &out)
{
  const int ax = g.axis, a = (ax + 1) % 3, b = (ax + 2) % 3;
  const double Lu = L[a], Lv = L[b];
  const double uhi = g.u0 + (g.nu - 1) * g.du, vhi = g.v0 + (g.nv - 1) * g.dv;
  for (size_t f = 0; f < m.face.size(); f++) {
    const int *id = m.face[f].data();
    double U[3], W[3], A[3];
    for (int r = 0; r < 3; r++) {
      U[r] = m.x[3 * id[r] + a];
      W[r] = m.x[3 * id[r] + b];
      A[r] = m.x[3 * id[r] + ax];
    }
    const double umin = std::min(U[0], std::min(U[1], U[2])), umax = std::max(U[0], std::max(U[1], U[2]));
    const double wmin = std::min(W[0], std::min(W[1], W[2])), wmax = std::max(W[0], std::max(W[1], W[2]));
    // the periodic copies of the face that cover the grid (geometry._shift_ranges)
    const long nlo_u = (long) std::ceil((g.u0 - umax) / Lu), nhi_u = (long) std::floor((uhi - umin) / Lu);
    const long nlo_v = (long) std::ceil((g.v0 - wmax) / Lv), nhi_v = (long) std::floor((vhi - wmin) / Lv);
    for (long su = nlo_u; su <= nhi_u; su++) {
      const double shu = su * Lu;
      double Uc[3] = {U[0] + shu, U[1] + shu, U[2] + shu};
      const double cumin = std::min(Uc[0], std::min(Uc[1], Uc[2])), cumax = std::max(Uc[0], std::max(Uc[1], Uc[2]));
      const long jlo = std::max((long) std::ceil((cumin - g.u0) / g.du), 0L);
      const long jhi = std::min((long) std::floor((cumax - g.u0) / g.du), (long) g.nu - 1);
      if (jhi < jlo) continue;
      for (long sv = nlo_v; sv <= nhi_v; sv++) {
        const double shv = sv * Lv;
        double Wc[3] = {W[0] + shv, W[1] + shv, W[2] + shv};
        const double cwmin = std::min(Wc[0], std::min(Wc[1], Wc[2]));
        const double cwmax = std::max(Wc[0], std::max(Wc[1], Wc[2]));
        const long klo = std::max((long) std::ceil((cwmin - g.v0) / g.dv), 0L);
        const long khi = std::min((long) std::floor((cwmax - g.v0) / g.dv), (long) g.nv - 1);
        for (long j = jlo; j <= jhi; j++)
          for (long k = klo; k <= khi; k++) {
            const int line = (int) (j * g.nv + k);
            if (want && !(*want)[line]) continue;
            double t;
            int sign;
            if (RBCGeom::axis_line_crossing(Uc, Wc, A, id, g.u0 + j * g.du, g.v0 + k * g.dv, t, sign))
              out.push_back({line, t, sign});
          }
      }
    }
  }
}

int RBCGel::chords(std::vector<Crossing> &cr, int nlines, double La, const std::vector<char> *want,
                   std::vector<Chord> &out)
{
  // by line, then by position modulo La (stable: geometry._sorted_crossings)
  std::vector<double> tm(cr.size());
  std::vector<long> depth0(nlines, 0);
  std::vector<int> count(nlines + 1, 0);
  for (size_t i = 0; i < cr.size(); i++) {
    const double fl = std::floor(cr[i].t / La);
    double w = cr[i].t - fl * La;
    if (w >= La) w -= La;
    tm[i] = w;
    depth0[cr[i].line] -= cr[i].sign * (long) fl;
    count[cr[i].line + 1]++;
  }
  for (int l = 0; l < nlines; l++) count[l + 1] += count[l];
  std::vector<size_t> idx(cr.size());
  {
    std::vector<int> pos(count.begin(), count.end() - 1);
    for (size_t i = 0; i < cr.size(); i++) idx[pos[cr[i].line]++] = i;
  }
  int bad = 0;
  for (int l = 0; l < nlines; l++) {
    if (want && !(*want)[l]) continue;
    const int b = count[l], e = count[l + 1];
    if (b == e) {
      out.push_back({l, La, 0.0, true});
      if (depth0[l] != 0) bad++;
      continue;
    }
    std::stable_sort(idx.begin() + b, idx.begin() + e, [&](size_t p, size_t q) { return tm[p] < tm[q]; });
    long dep = depth0[l], tot = 0;
    bool neg = depth0[l] < 0;
    for (int r = b; r < e; r++) {
      const size_t i = idx[r];
      dep += cr[i].sign;
      tot += cr[i].sign;
      neg = neg || dep < 0;
      const double tn = (r == e - 1) ? tm[idx[b]] + La : tm[idx[r + 1]];
      const double seg = tn - tm[i];
      if (dep == 0 && seg > 0.0) out.push_back({l, seg, tm[i], false});
    }
    if (tot != 0 || neg) bad++;
  }
  return bad;
}

/* ---------------------------------------------------------------------- */

RBCGel::ContactGaps::ContactGaps(const Mesh &m, const double *L_, double distance_, double spacing,
                                 const std::vector<double> *zq) :
    distance(distance_), ncellsampled(0)
{
  for (int k = 0; k < 3; k++) L[k] = L_[k];
  const int nc = m.ncells();
  auto wrap = [&](double v, int k) {
    double w = v - std::floor(v / L[k]) * L[k];
    return w >= L[k] ? w - L[k] : w;
  };
  // the longest edge of the first cell: the sampling step and the reach of the near faces
  double emax = 1.0;
  if (nc) {
    emax = 0.0;
    for (size_t f = 0; f < m.face.size(); f++) {
      if (m.fcell[f] != 0) continue;
      for (int e = 0; e < 3; e++) {
        const double *p = &m.x[3 * m.face[f][e]], *q = &m.x[3 * m.face[f][(e + 1) % 3]];
        const double d[3] = {p[0] - q[0], p[1] - q[1], p[2] - q[2]};
        emax = std::max(emax, std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]));
      }
    }
  }
  const int msub = std::max(1, (int) std::ceil(emax / spacing));
  // the faces that can hold a sample within the farthest search (1.25 distance) of a query point
  // (all if no zq, else only those near the planes z = zq)
  const double band = 1.25 * distance * (1.0 + 1e-9) + 1e-9;
  const size_t nv = m.vcell.size();
  std::vector<char> inband(m.face.size(), 1), vband(nv, zq ? 0 : 1);
  if (zq) {
    for (size_t f = 0; f < m.face.size(); f++) {
      const int *id = m.face[f].data();
      const double z0 = std::min(m.x[3 * id[0] + 2], std::min(m.x[3 * id[1] + 2], m.x[3 * id[2] + 2]));
      const double z1 = std::max(m.x[3 * id[0] + 2], std::max(m.x[3 * id[1] + 2], m.x[3 * id[2] + 2]));
      bool in = false;
      for (double z : *zq) {
        // the periodic image of z nearest the face's range
        const double mid = 0.5 * (z0 + z1);
        const double zi = z + L[2] * std::round((mid - z) / L[2]);
        const double gap = zi < z0 ? z0 - zi : (zi > z1 ? zi - z1 : 0.0);
        if (gap <= band) {
          in = true;
          break;
        }
      }
      inband[f] = in;
      if (in)
        for (int k = 0; k < 3; k++) vband[id[k]] = 1;
    }
  }
  // near vertices: within distance + 2 emax of a vertex of another cell (periodic), of the band faces
  std::vector<char> near(nv, 0);
  std::vector<double> wx(3 * nv);
  for (size_t i = 0; i < nv; i++)
    for (int k = 0; k < 3; k++) wx[3 * i + k] = wrap(m.x[3 * i + k], k);
  auto pdist2 = [&](const double *p, const double *q) {
    double s2 = 0.0;
    for (int k = 0; k < 3; k++) {
      double d = std::fabs(p[k] - q[k]);
      if (d > 0.5 * L[k]) d = L[k] - d;
      s2 += d * d;
    }
    return s2;
  };
  if (nc > 1 && distance > 0.0) {
    const double r = distance + 2.0 * emax;
    int vb[3];
    double vs[3];
    for (int k = 0; k < 3; k++) {
      vb[k] = std::max(1, std::min(256, (int) std::floor(L[k] / r)));
      vs[k] = L[k] / vb[k];
    }
    std::vector<int> head((size_t) vb[0] * vb[1] * vb[2], -1), next(nv, -1);
    std::vector<std::array<int, 3>> vbin(nv);
    for (size_t i = 0; i < nv; i++) {
      for (int k = 0; k < 3; k++) vbin[i][k] = std::min((int) (wx[3 * i + k] / vs[k]), vb[k] - 1);
      const size_t h = ((size_t) vbin[i][0] * vb[1] + vbin[i][1]) * vb[2] + vbin[i][2];
      next[i] = head[h];
      head[h] = (int) i;
    }
    std::vector<int> offs[3];
    for (int k = 0; k < 3; k++) {
      if (vb[k] == 1) offs[k] = {0};
      else if (vb[k] == 2) offs[k] = {0, 1};
      else offs[k] = {-1, 0, 1};
    }
    const double r2 = r * r;
    for (size_t i = 0; i < nv; i++)
      if (vband[i])
      for (int ox : offs[0])
        for (int oy : offs[1])
          for (int oz : offs[2]) {
            const int bx = (vbin[i][0] + ox + vb[0]) % vb[0], by = (vbin[i][1] + oy + vb[1]) % vb[1],
                      bz = (vbin[i][2] + oz + vb[2]) % vb[2];
            for (int j = head[((size_t) bx * vb[1] + by) * vb[2] + bz]; j >= 0; j = next[j]) {
              if (near[i]) break;
              if (m.vcell[j] == m.vcell[i]) continue;
              if (pdist2(&wx[3 * i], &wx[3 * j]) <= r2) near[i] = 1;
            }
          }
  }
  // samples of the near faces, binned at >= distance / 2
  std::vector<double> wts;
  RBCGeom::triangle_sample_weights(msub, wts);
  const size_t nw = wts.size() / 3;
  std::vector<char> sampled(nc, 0);
  std::vector<double> sx;
  std::vector<int> sc;
  {
    size_t nnear = 0;
    for (size_t f = 0; f < m.face.size(); f++) {
      const int *id = m.face[f].data();
      nnear += inband[f] && (near[id[0]] || near[id[1]] || near[id[2]]);
    }
    sx.reserve(3 * nw * nnear);
    sc.reserve(nw * nnear);
  }
  for (size_t f = 0; f < m.face.size(); f++) {
    const int *id = m.face[f].data();
    if (!inband[f] || (!near[id[0]] && !near[id[1]] && !near[id[2]])) continue;
    sampled[m.fcell[f]] = 1;
    for (size_t w = 0; w < nw; w++) {
      double p[3];
      RBCGeom::triangle_point(&wts[3 * w], &m.x[3 * id[0]], &m.x[3 * id[1]], &m.x[3 * id[2]], p);
      for (int k = 0; k < 3; k++) sx.push_back(wrap(p[k], k));
      sc.push_back(m.fcell[f]);
    }
  }
  for (int c = 0; c < nc; c++) ncellsampled += sampled[c];
  // bins of >= distance/4 (at most 128 per edge) for the nearest-sample searches, sorted by cell inside a
  // bin (the samples are generated in cell order: a stable counting sort by bin keeps it)
  reach = 0.75 * distance;
  for (int k = 0; k < 3; k++) {
    nb[k] = distance > 0.0 ? std::max(1, std::min(128, (int) std::floor(L[k] / (0.25 * distance)))) : 1;
    s[k] = L[k] / nb[k];
  }
  smin = std::min(s[0], std::min(s[1], s[2]));
  const size_t nbins = (size_t) nb[0] * nb[1] * nb[2];
  const size_t ns = sc.size();
  std::vector<size_t> sbin(ns);
  start.assign(nbins + 1, 0);
  for (size_t p = 0; p < ns; p++) {
    sbin[p] = ((size_t) bin(sx[3 * p], 0) * nb[1] + bin(sx[3 * p + 1], 1)) * nb[2] + bin(sx[3 * p + 2], 2);
    start[sbin[p] + 1]++;
  }
  for (size_t b = 0; b < nbins; b++) start[b + 1] += start[b];
  px.resize(3 * ns);
  pcell.resize(ns);
  runend.resize(ns);
  {
    std::vector<int> pos(start.begin(), start.end() - 1);
    for (size_t p = 0; p < ns; p++) {
      const int r = pos[sbin[p]]++;
      for (int k = 0; k < 3; k++) px[3 * r + k] = sx[3 * p + k];
      pcell[r] = sc[p];
    }
  }
  for (size_t b = 0; b < nbins; b++)
    for (int r = start[b + 1]; r-- > start[b];)
      runend[r] = (r + 1 < start[b + 1] && pcell[r + 1] == pcell[r]) ? runend[r + 1] : r + 1;
  // Chebyshev distance in bins to the nearest bin with samples, up to chebmax (beyond: chebmax + 1), by
  // repeated dilation; a point of a bin at Chebyshev distance c is at least (c - 1) smin from every sample
  chebmax = std::min(250, (int) std::ceil(reach / smin) + 2);
  cheb.assign(nbins, (unsigned char) (chebmax + 1));
  {
    std::vector<char> reached(nbins, 0), tmp(nbins);
    for (size_t b = 0; b < nbins; b++)
      if (start[b + 1] > start[b]) {
        reached[b] = 1;
        cheb[b] = 0;
      }
    for (int it = 1; it <= chebmax; it++) {
      // dilate by one bin along x, y, z in turn (27-neighbourhood), periodic
      for (int k = 0; k < 3; k++) {
        if (nb[k] == 1) continue;
        const size_t stride = k == 0 ? (size_t) nb[1] * nb[2] : (k == 1 ? (size_t) nb[2] : 1);
        tmp = reached;
        for (size_t h = 0; h < nbins; h++) {
          if (!reached[h]) continue;
          const int i = (int) ((h / stride) % nb[k]);
          const size_t up = i + 1 < nb[k] ? h + stride : h - (size_t) (nb[k] - 1) * stride;
          const size_t dn = i > 0 ? h - stride : h + (size_t) (nb[k] - 1) * stride;
          tmp[up] = tmp[dn] = 1;
        }
        reached.swap(tmp);
      }
      for (size_t b = 0; b < nbins; b++)
        if (reached[b] && cheb[b] > it) cheb[b] = (unsigned char) it;
    }
  }
  // coarse bins: the two nearest distinct cells of every bin in Chebyshev distance, up to lmax, by
  // repeated dilation keeping the two best distinct cells (exact for the two nearest: a cell among the
  // two nearest of a bin is among the two nearest of every bin on a shortest path to it); a point of a
  // bin at Chebyshev distance c from the samples of a cell is at least (c - 1) csmin from them
  for (int k = 0; k < 3; k++) {
    cnb[k] = distance > 0.0 ? std::max(1, std::min(64, (int) std::floor(L[k] / (0.5 * distance)))) : 1;
    cs[k] = L[k] / cnb[k];
  }
  csmin = std::min(cs[0], std::min(cs[1], cs[2]));
  lmax = std::min(250, (int) std::ceil(1.25 * distance / csmin) + 1);
  const size_t ncb = (size_t) cnb[0] * cnb[1] * cnb[2];
  const unsigned char lfar = (unsigned char) (lmax + 1);
  ca.assign(ncb, -1);
  cb.assign(ncb, -1);
  da.assign(ncb, lfar);
  db.assign(ncb, lfar);
  std::vector<int> ta, tb;
  std::vector<unsigned char> tda, tdb;
  // offer cell c at distance dc to coarse bin h (of the t* arrays)
  auto offer = [&](size_t h, int c, unsigned char dc) {
    if (c < 0) return;
    if (c == ta[h]) {
      if (dc < tda[h]) tda[h] = dc;
    } else if (c == tb[h]) {
      if (dc < tdb[h]) tdb[h] = dc;
    } else if (ta[h] < 0 || dc < tda[h]) {
      tb[h] = ta[h];
      tdb[h] = tda[h];
      ta[h] = c;
      tda[h] = dc;
    } else if (tb[h] < 0 || dc < tdb[h]) {
      tb[h] = c;
      tdb[h] = dc;
    }
    if (tb[h] >= 0 && tdb[h] < tda[h]) {
      std::swap(ta[h], tb[h]);
      std::swap(tda[h], tdb[h]);
    }
  };
  ta = ca;
  tb = cb;
  tda = da;
  tdb = db;
  for (size_t p = 0; p < ns; p++) {
    size_t h = 0;
    for (int k = 0; k < 3; k++) h = h * cnb[k] + std::max(0, std::min((int) (px[3 * p + k] / cs[k]), cnb[k] - 1));
    offer(h, pcell[p], 0);
  }
  for (int it = 1; it <= lmax; it++) {
    // one Chebyshev step (27-neighbourhood) as steps along x, y, z: what arrives is at distance it
    for (int k = 0; k < 3; k++) {
      if (cnb[k] == 1) continue;
      const size_t stride = k == 0 ? (size_t) cnb[1] * cnb[2] : (k == 1 ? (size_t) cnb[2] : 1);
      ca = ta;
      cb = tb;
      da = tda;
      db = tdb;
      for (size_t h = 0; h < ncb; h++) {
        if (ca[h] < 0) continue;
        const int i = (int) ((h / stride) % cnb[k]);
        const size_t up = i + 1 < cnb[k] ? h + stride : h - (size_t) (cnb[k] - 1) * stride;
        const size_t dn = i > 0 ? h - stride : h + (size_t) (cnb[k] - 1) * stride;
        offer(up, ca[h], (unsigned char) it);
        offer(up, cb[h], (unsigned char) it);
        offer(dn, ca[h], (unsigned char) it);
        offer(dn, cb[h], (unsigned char) it);
      }
    }
  }
  ca.swap(ta);
  cb.swap(tb);
  da.swap(tda);
  db.swap(tdb);
  // the searches reach at most 1.5 distance: the bin offsets within it, by increasing lower bound
  const double rmax = 1.5 * distance * (1.0 + 1e-9);
  int kk[3];
  sorted_search = true;
  for (int k = 0; k < 3; k++) {
    kk[k] = (int) std::ceil(rmax / s[k]);
    if (2 * kk[k] + 1 > nb[k]) sorted_search = false;
  }
  if (sorted_search) {
    std::vector<std::pair<double, std::array<int, 3>>> lst;
    for (int ox = -kk[0]; ox <= kk[0]; ox++)
      for (int oy = -kk[1]; oy <= kk[1]; oy++)
        for (int oz = -kk[2]; oz <= kk[2]; oz++) {
          const int o[3] = {ox, oy, oz};
          double lb = 0.0;
          for (int k = 0; k < 3; k++) {
            const double d = std::max(std::abs(o[k]) - 1, 0) * s[k];
            lb += d * d;
          }
          if (lb < rmax * rmax) lst.push_back({lb, {ox, oy, oz}});
        }
    std::stable_sort(lst.begin(), lst.end(),
                     [](const std::pair<double, std::array<int, 3>> &a, const std::pair<double, std::array<int, 3>> &b) {
                       return a.first < b.first;
                     });
    for (const auto &e : lst) {
      offs.push_back(e.second);
      offlb.push_back(e.first * (1.0 - 1e-12));
    }
  }
}

int RBCGel::ContactGaps::bin(double x, int k) const
{
  return std::max(0, std::min((int) (x / s[k]), nb[k] - 1));
}

double RBCGel::ContactGaps::memory() const
{
  return (double) px.capacity() * sizeof(double) + (double) (pcell.capacity() + runend.capacity()) * sizeof(int) +
      (double) start.capacity() * sizeof(int) + (double) cheb.capacity() +
      (double) offs.capacity() * (3 * sizeof(int) + sizeof(double));
}

// the smallest squared periodic distance below bound2 from q (wrapped, in bin b) to a sample of a cell
// other than skip (-1: any); cell = its cell, or -1 if none
double RBCGel::ContactGaps::nearest(const double *q, const int *b, int skip, double bound2, int &cell) const
{
  cell = -1;
  double best = bound2;
  auto scan = [&](size_t h) {
    for (int p = start[h]; p < start[h + 1]; p++) {
      if (pcell[p] == skip) {
        p = runend[p] - 1;
        continue;
      }
      double s2 = 0.0;
      for (int k = 0; k < 3; k++) {
        double d = std::fabs(px[3 * p + k] - q[k]);
        if (d > 0.5 * L[k]) d = L[k] - d;
        s2 += d * d;
      }
      if (s2 < best) {
        best = s2;
        cell = pcell[p];
      }
    }
  };
  if (sorted_search) {
    // offsets by increasing lower bound: stop at the first that cannot hold a closer sample
    double f[3];
    for (int k = 0; k < 3; k++) f[k] = q[k] - b[k] * s[k];    // position of q in its bin
    for (size_t i = 0; i < offs.size(); i++) {
      if (offlb[i] >= best) break;
      const int *o = offs[i].data();
      double lb = 0.0;
      for (int k = 0; k < 3; k++) {
        const double d = o[k] > 0 ? o[k] * s[k] - f[k] : (o[k] < 0 ? f[k] - (o[k] + 1) * s[k] : 0.0);
        if (d > 0.0) lb += d * d;
      }
      if (lb * (1.0 - 1e-12) >= best) continue;
      const int cx = (b[0] + o[0] + nb[0]) % nb[0], cy = (b[1] + o[1] + nb[1]) % nb[1], cz = (b[2] + o[2] + nb[2]) % nb[2];
      scan(((size_t) cx * nb[1] + cy) * nb[2] + cz);
    }
    return best;
  }
  // a box of a few bins along some edge: every bin
  for (int cx = 0; cx < nb[0]; cx++)
    for (int cy = 0; cy < nb[1]; cy++)
      for (int cz = 0; cz < nb[2]; cz++) scan(((size_t) cx * nb[1] + cy) * nb[2] + cz);
  return best;
}

long RBCGel::ContactGaps::classify(const double *q0, double h, bool &in, Near &prev, double moved) const
{
  in = false;
  const Near last = prev;
  prev = Near();
  if (ncellsampled < 2 || !(distance > 0.0)) return std::numeric_limits<long>::max() / 4;
  const double margin = 1e-9 * std::max(1.0, distance), half = 0.5 * distance;
  auto steps = [&](double room) { return room > 0.0 ? (long) std::floor(room / h) : 0L; };
  double q[3];
  int b[3];
  for (int k = 0; k < 3; k++) {
    double w = q0[k] - std::floor(q0[k] / L[k]) * L[k];
    q[k] = w >= L[k] ? w - L[k] : w;
    b[k] = bin(q[k], k);
  }
  // far from every sample: d1 >= (c - 1) smin >= distance/2 here, and at the next points within the excess
  const int c = cheb[((size_t) b[0] * nb[1] + b[1]) * nb[2] + b[2]];
  const double lbd = c >= 1 ? (c - 1) * smin * (1.0 - 1e-12) : 0.0;
  if (lbd >= half) return steps(lbd - half - margin);
  // d1 and d2 are 1-Lipschitz: at most their values 'moved' before plus 'moved' (searches bounded by that)
  auto bounded = [&](double known, double dflt) {
    const double b1 = known + moved + margin;
    return b1 < dflt ? b1 : dflt;
  };
  int c1, c2;
  double bound = bounded(last.d1, reach);
  double d1s = nearest(q, b, -1, bound * bound, c1);
  if (c1 < 0 && bound < reach) d1s = nearest(q, b, -1, reach * reach, c1);    // round-off: search in full
  if (c1 < 0) return steps(reach - half - margin);
  const double d1 = std::sqrt(d1s);
  prev.d1 = d1;
  // d1 >= distance/2: d1 + d2 >= distance (pores.ContactGaps.nearest_two examines only d1 < distance/2)
  if (d1 >= half) return steps(d1 - half - margin);
  // no other cell near: d2 >= (c - 1) csmin, c the coarse Chebyshev distance to the nearest other cell
  {
    size_t hc = 0;
    for (int k = 0; k < 3; k++) hc = hc * cnb[k] + std::max(0, std::min((int) (q[k] / cs[k]), cnb[k] - 1));
    const int co = ca[hc] == c1 ? db[hc] : da[hc];
    const double lb2 = co >= 1 ? (co - 1) * csmin * (1.0 - 1e-12) : 0.0;
    if (d1 + lb2 >= distance) return steps(0.5 * (d1 + lb2 - distance - margin));
  }
  // the nearest sample of another cell, looked for up to distance/4 beyond the gap rule's reach
  const double r2 = distance - d1 + 0.25 * distance;
  bound = bounded(last.d2, r2);
  double d2s = nearest(q, b, c1, bound * bound, c2);
  if (c2 < 0 && bound < r2) d2s = nearest(q, b, c1, r2 * r2, c2);
  const double f = c2 < 0 ? d1 + r2 : d1 + std::sqrt(d2s);
  if (c2 >= 0) prev.d2 = std::sqrt(d2s);
  if (c2 >= 0 && f < distance) {
    in = true;
    return steps(0.5 * (distance - f - margin));
  }
  return steps(0.5 * (f - distance - margin));
}
