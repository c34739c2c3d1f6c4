/* ----------------------------------------------------------------------
   USER-RBC package for LAMMPS: erythrocyte membranes and suspensions.
   This software is distributed under the GNU General Public License.

   Cells (molecules) of a group and their per-cell face reductions; see
   rbc_cells.h.
------------------------------------------------------------------------- */

#include "rbc_cells.h"

#include "comm.h"
#include "error.h"
#include "memory.h"
#include "update.h"

#include <algorithm>
#include <cstring>
#include <mpi.h>

using namespace LAMMPS_NS;

/* ---------------------------------------------------------------------- */

RBCCells::RBCCells(LAMMPS *_lmp, const std::string &_style, int _groupbit) :
    Pointers(_lmp), style(_style), groupbit(_groupbit), maxmol(0), facelist_build(-1)
{
}

/* ----------------------------------------------------------------------
   the faces this rank visits: every angle-list entry whose 2nd atom is
   owned and in a cell of the group (rbc_cells.h)
------------------------------------------------------------------------- */

void RBCCells::build_facelist()
{
  int **anglelist = neighbor->anglelist;
  const int nanglelist = neighbor->nanglelist;

  facelist.clear();
  for (int n = 0; n < nanglelist; n++) {
    const int *a = anglelist[n];
    const int cell = cell_of_entry(a[1]);
    if (cell >= 0) facelist.push_back({a[0], a[1], a[2], cell, a[3]});
  }
  facelist_build = neighbor->ncalls;
}

/* ----------------------------------------------------------------------
   records hashed to ranks: out[p] goes to rank p; returns what this rank
   received (collective)
------------------------------------------------------------------------- */

std::vector<tagint> RBCCells::exchange(const std::vector<std::vector<tagint>> &out)
{
  return RBCMesh::exchange(lmp, out);
}

std::vector<tagint> RBCMesh::exchange(LAMMPS *lmp, const std::vector<std::vector<tagint>> &out)
{
  MPI_Comm world = lmp->world;
  const int nprocs = lmp->comm->nprocs;
  std::vector<int> scount(nprocs), rcount(nprocs), sdispl(nprocs, 0), rdispl(nprocs, 0);
  for (int p = 0; p < nprocs; p++) scount[p] = (int) out[p].size();
  MPI_Alltoall(scount.data(), 1, MPI_INT, rcount.data(), 1, MPI_INT, world);
  int ns = 0, nr = 0;
  for (int p = 0; p < nprocs; p++) {
    sdispl[p] = ns;
    rdispl[p] = nr;
    ns += scount[p];
    nr += rcount[p];
  }
  std::vector<tagint> sbuf(std::max(ns, 1)), rbuf(std::max(nr, 1));
  for (int p = 0; p < nprocs; p++) std::copy(out[p].begin(), out[p].end(), sbuf.begin() + sdispl[p]);
  MPI_Alltoallv(sbuf.data(), scount.data(), sdispl.data(), MPI_LMP_TAGINT, rbuf.data(), rcount.data(),
                rdispl.data(), MPI_LMP_TAGINT, world);
  rbuf.resize(nr);
  return rbuf;
}

/* ---------------------------------------------------------------------- */

void RBCCells::error_all_if(bool mine, const std::string &msg)
{
  RBCMesh::error_all_if(lmp, mine, msg);
}

void RBCMesh::error_all_if(LAMMPS *lmp, bool mine, const std::string &msg)
{
  MPI_Comm world = lmp->world;
  Comm *comm = lmp->comm;
  int flag = mine ? comm->me : comm->nprocs;
  int first;
  MPI_Allreduce(&flag, &first, 1, MPI_INT, MPI_MIN, world);
  if (first == comm->nprocs) return;
  int len = (comm->me == first) ? (int) msg.size() : 0;
  MPI_Bcast(&len, 1, MPI_INT, first, world);
  std::vector<char> buf(len + 1, '\0');
  if (comm->me == first) std::copy(msg.begin(), msg.end(), buf.begin());
  MPI_Bcast(buf.data(), len, MPI_CHAR, first, world);
  lmp->error->all(FLERR, std::string(buf.data()));
}

/* ---------------------------------------------------------------------- */

int RBCCells::cell_of_sparse(tagint mol) const
{
  auto it = std::lower_bound(molid.begin(), molid.end(), mol);
  if (it == molid.end() || *it != mol) return -1;
  return (int) (it - molid.begin());
}

/* ----------------------------------------------------------------------
   cell list, reference atoms and requirements
------------------------------------------------------------------------- */

void RBCCells::init()
{
  if (!atom->molecule_flag)
    error->all(FLERR,
               "{} requires atoms with molecule IDs (atom_style molecular or full): every cell is one "
               "molecule",
               style);
  if (atom->nangles == 0)
    error->all(FLERR,
               "{}: the system has no angles; the faces of every cell must be given as angles (i, j, k), "
               "counter-clockwise seen from outside",
               style);
  if (force->angle == nullptr)
    error->all(FLERR,
               "{} needs an angle style so that LAMMPS lists the cell faces (angles): use e.g. "
               "'angle_style zero' and 'angle_coeff *'",
               style);

  const int nlocal = atom->nlocal;
  const int *mask = atom->mask;
  const tagint *molecule = atom->molecule;
  const tagint *tag = atom->tag;

  // molecule ID 0 is not a cell
  tagint bad = MAXTAGINT, allbad;
  for (int i = 0; i < nlocal; i++)
    if ((mask[i] & groupbit) && molecule[i] == 0) bad = std::min(bad, tag[i]);
  MPI_Allreduce(&bad, &allbad, 1, MPI_LMP_TAGINT, MPI_MIN, world);
  if (allbad != MAXTAGINT)
    error->all(FLERR,
               "{}: atom {} is in the group but has molecule ID 0; every membrane vertex needs the molecule "
               "ID of its cell",
               style, allbad);

  // sorted unique molecule IDs over all ranks
  std::vector<tagint> mine;
  for (int i = 0; i < nlocal; i++)
    if (mask[i] & groupbit) mine.push_back(molecule[i]);
  std::sort(mine.begin(), mine.end());
  mine.erase(std::unique(mine.begin(), mine.end()), mine.end());
  int nmine = (int) mine.size();
  std::vector<int> counts(comm->nprocs), displs(comm->nprocs, 0);
  MPI_Allgather(&nmine, 1, MPI_INT, counts.data(), 1, MPI_INT, world);
  int ntotal = 0;
  for (int p = 0; p < comm->nprocs; p++) {
    displs[p] = ntotal;
    ntotal += counts[p];
  }
  std::vector<tagint> all(std::max(ntotal, 1));
  MPI_Allgatherv(mine.data(), nmine, MPI_LMP_TAGINT, all.data(), counts.data(), displs.data(), MPI_LMP_TAGINT,
                 world);
  all.resize(ntotal);
  std::sort(all.begin(), all.end());
  all.erase(std::unique(all.begin(), all.end()), all.end());
  molid = all;
  if (molid.empty()) error->all(FLERR, "{}: the group contains no atoms, hence no cells", style);
  const int nc = ncells();
  facelist_build = -1;    // groups or molecule IDs may have changed since the last run

  maxmol = molid.back();
  dense.clear();
  if (maxmol <= 4 * (tagint) nc + 1024) {
    dense.assign(maxmol + 1, -1);
    for (int c = 0; c < nc; c++) dense[molid[c]] = c;
  }

  // reference atom (smallest ID) and atom count of every cell
  std::vector<tagint> rt(nc, MAXTAGINT), lt(nc, 0);
  std::vector<bigint> na(nc, 0);
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    const int c = cell_of(molecule[i]);
    rt[c] = std::min(rt[c], tag[i]);
    lt[c] = std::max(lt[c], tag[i]);
    na[c]++;
  }
  reftag.assign(nc, 0);
  lasttag.assign(nc, 0);
  MPI_Allreduce(lt.data(), lasttag.data(), nc, MPI_LMP_TAGINT, MPI_MAX, world);
  natoms.assign(nc, 0);
  MPI_Allreduce(rt.data(), reftag.data(), nc, MPI_LMP_TAGINT, MPI_MIN, world);
  MPI_Allreduce(na.data(), natoms.data(), nc, MPI_LMP_BIGINT, MPI_SUM, world);
  ref.assign(3 * nc, 0.0);
  area.assign(nc, 0.0);
  volume.assign(nc, 0.0);
  nfaces.assign(nc, 0);
  mass.assign(nc, 0.0);
  com.assign(3 * nc, 0.0);
}

/* ----------------------------------------------------------------------
   reference point of every cell = current unwrapped position of its
   reference atom
------------------------------------------------------------------------- */

void RBCCells::update_reference()
{
  const int nc = ncells();
  const int nlocal = atom->nlocal;
  std::vector<double> buf(4 * nc, 0.0), sum(4 * nc, 0.0);
  for (int c = 0; c < nc; c++) {
    const int i = atom->map(reftag[c]);
    if (i >= 0 && i < nlocal) {
      unwrap(i, &buf[4 * c]);
      buf[4 * c + 3] = 1.0;
    }
  }
  MPI_Allreduce(buf.data(), sum.data(), 4 * nc, MPI_DOUBLE, MPI_SUM, world);
  for (int c = 0; c < nc; c++) {
    if (sum[4 * c + 3] != 1.0)
      error->all(FLERR, "{}: reference atom {} of molecule {} is missing (lost atoms?)", style, reftag[c],
                 molid[c]);
    ref[3 * c] = sum[4 * c];
    ref[3 * c + 1] = sum[4 * c + 1];
    ref[3 * c + 2] = sum[4 * c + 2];
  }
}

/* ----------------------------------------------------------------------
   A = sum of face areas, V = sum of (1/6) y1 . (y2 x y3) per cell
------------------------------------------------------------------------- */

namespace {
struct AreaVolumeSum {
  std::vector<double> &buf;
  void operator()(int cell, int, int, int, int, const double *y1, const double *y2, const double *y3)
  {
    buf[2 * cell] += RBCGeom::triangle_area(y1, y2, y3);
    buf[2 * cell + 1] += RBCGeom::tetra_volume(y1, y2, y3);
  }
};
}    // namespace

void RBCCells::reduce_area_volume()
{
  const int nc = ncells();
  std::vector<double> buf(2 * nc, 0.0), sum(2 * nc, 0.0);
  AreaVolumeSum visit{buf};
  for_each_face(visit);
  MPI_Allreduce(buf.data(), sum.data(), 2 * nc, MPI_DOUBLE, MPI_SUM, world);
  bool finite = true;
  for (int c = 0; c < nc; c++) {
    area[c] = sum[2 * c];
    volume[c] = sum[2 * c + 1];
    finite = finite && std::isfinite(area[c] + volume[c]);
  }
  if (!finite) nonfinite_cell();
}

/* ----------------------------------------------------------------------
   a cell with non-finite area or volume: name the cell, the step and the
   first atom of it with a non-finite position, velocity or force
   (collective, error path only)
------------------------------------------------------------------------- */

void RBCCells::nonfinite_cell()
{
  int c = 0;
  while (c < ncells() && std::isfinite(area[c] + volume[c])) c++;
  const int nlocal = atom->nlocal;
  double **x = atom->x, **v = atom->v, **f = atom->f;
  tagint bad = MAXTAGINT, gbad;
  int what = 0, gwhat;
  for (int i = 0; i < nlocal; i++) {
    if (!(atom->mask[i] & groupbit) || atom->molecule[i] != molid[c]) continue;
    const int w = !std::isfinite(x[i][0] + x[i][1] + x[i][2]) ? 1
        : !std::isfinite(v[i][0] + v[i][1] + v[i][2])       ? 2
        : !std::isfinite(f[i][0] + f[i][1] + f[i][2])       ? 3
                                                            : 0;
    if (w && atom->tag[i] < bad) {
      bad = atom->tag[i];
      what = w;
    }
  }
  MPI_Allreduce(&bad, &gbad, 1, MPI_LMP_TAGINT, MPI_MIN, world);
  if (gbad != bad) what = 0;
  MPI_Allreduce(&what, &gwhat, 1, MPI_INT, MPI_MAX, world);
  const char *kind[4] = {"", "position", "velocity", "force"};
  if (gbad != MAXTAGINT)
    error->all(FLERR,
               "{}: molecule {} has area {} and volume {} at step {}: atom {} has a non-finite {} (a style "
               "produced a NaN/inf force: check that every coefficient is finite and in range, and the time step)",
               style, molid[c], area[c], volume[c], update->ntimestep, gbad, kind[gwhat]);
  error->all(FLERR,
             "{}: molecule {} has area {} and volume {} at step {} (non-finite): check that every coefficient is "
             "finite and in range, and the time step",
             style, molid[c], area[c], volume[c], update->ntimestep);
}

/* ----------------------------------------------------------------------
   mass and center of mass per cell, in the cell frame (unwrapped
   coordinates), wrapped into the box
------------------------------------------------------------------------- */

void RBCCells::reduce_com()
{
  const int nc = ncells();
  const int nlocal = atom->nlocal;
  const int *mask = atom->mask;
  const int *type = atom->type;
  const tagint *molecule = atom->molecule;
  const double *rmass = atom->rmass;
  const double *tmass = atom->mass;
  std::vector<double> buf(4 * nc, 0.0), sum(4 * nc, 0.0);
  double d[3], u[3];
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    const int c = cell_of(molecule[i]);
    if (c < 0) continue;
    const double m = rmass ? rmass[i] : tmass[type[i]];
    unwrap(i, u);
    RBCGeom::sub(u, &ref[3 * c], d);
    buf[4 * c] += m * d[0];
    buf[4 * c + 1] += m * d[1];
    buf[4 * c + 2] += m * d[2];
    buf[4 * c + 3] += m;
  }
  MPI_Allreduce(buf.data(), sum.data(), 4 * nc, MPI_DOUBLE, MPI_SUM, world);
  for (int c = 0; c < nc; c++) {
    mass[c] = sum[4 * c + 3];
    double r[3];
    for (int k = 0; k < 3; k++) r[k] = ref[3 * c + k] + (mass[c] > 0.0 ? sum[4 * c + k] / mass[c] : 0.0);
    domain->remap(r);
    for (int k = 0; k < 3; k++) com[3 * c + k] = r[k];
  }
}

/* ----------------------------------------------------------------------
   topology and orientation checks (collective, after neighbor build)
------------------------------------------------------------------------- */

namespace {
struct EdgeCollect {
  const tagint *tag;
  std::vector<bigint> &nf;
  std::vector<std::vector<tagint>> &out;    // per destination rank: (a, b, mol, dir) with a < b
  const std::vector<tagint> &molid;
  int nprocs;
  void add(tagint p, tagint q, tagint mol)
  {
    const tagint a = std::min(p, q), b = std::max(p, q);
    const int dest = (int) (((bigint) a * 7919 + (bigint) b) % nprocs);
    std::vector<tagint> &v = out[dest];
    v.push_back(a);
    v.push_back(b);
    v.push_back(mol);
    v.push_back(p < q ? 1 : -1);
  }
  void operator()(int cell, int i1, int i2, int i3, int, const double *, const double *, const double *)
  {
    nf[cell]++;
    add(tag[i1], tag[i2], molid[cell]);
    add(tag[i2], tag[i3], molid[cell]);
    add(tag[i3], tag[i1], molid[cell]);
  }
};

// extent of every cell in the cell frame, in fractions of the periodic box vectors: a cell whose image
// flags do not make it contiguous has two faces whose copies of a shared vertex differ by a box vector
struct FrameExtent {
  std::vector<double> &lo, &hi;    // 3 per cell
  const double *h_inv;
  int triclinic;
  void operator()(int cell, int, int, int, int, const double *y1, const double *y2, const double *y3)
  {
    for (const double *y : {y1, y2, y3}) {
      double s[3];
      if (triclinic) {
        s[0] = h_inv[0] * y[0] + h_inv[5] * y[1] + h_inv[4] * y[2];
        s[1] = h_inv[1] * y[1] + h_inv[3] * y[2];
        s[2] = h_inv[2] * y[2];
      } else
        for (int k = 0; k < 3; k++) s[k] = y[k] * h_inv[k];
      for (int k = 0; k < 3; k++) {
        lo[3 * cell + k] = std::min(lo[3 * cell + k], s[k]);
        hi[3 * cell + k] = std::max(hi[3 * cell + k], s[k]);
      }
    }
  }
};
}    // namespace

void RBCCells::check_surfaces()
{
  const int nc = ncells();
  const int nprocs = comm->nprocs;
  const int *mask = atom->mask;
  const tagint *tag = atom->tag;
  const tagint *molecule = atom->molecule;
  int **anglelist = neighbor->anglelist;
  const int nanglelist = neighbor->nanglelist;

  // 1. faces entirely in the group and in one molecule
  std::string msg;
  for (int n = 0; n < nanglelist && msg.empty(); n++) {
    const int i[3] = {anglelist[n][0], anglelist[n][1], anglelist[n][2]};
    int in = 0;
    for (int k = 0; k < 3; k++)
      if (mask[i[k]] & groupbit) in++;
    if (in == 0) continue;
    if (in < 3)
      msg = fmt::format("{}: face (angle) {} {} {} is only partly in the group: all three atoms of a face "
                        "must belong to the group",
                        style, tag[i[0]], tag[i[1]], tag[i[2]]);
    else if (molecule[i[0]] != molecule[i[1]] || molecule[i[0]] != molecule[i[2]])
      msg = fmt::format("{}: face (angle) {} {} {} joins atoms of different molecules {} {} {}: a face must "
                        "lie in one cell",
                        style, tag[i[0]], tag[i[1]], tag[i[2]], molecule[i[0]], molecule[i[1]],
                        molecule[i[2]]);
  }
  error_all_if(!msg.empty(), msg);

  // 2. face counts and directed edges, hashed to ranks by edge
  update_reference();
  std::vector<bigint> nf(nc, 0);
  std::vector<std::vector<tagint>> out(nprocs);
  EdgeCollect collect{tag, nf, out, molid, nprocs};
  for_each_face(collect);
  MPI_Allreduce(nf.data(), nfaces.data(), nc, MPI_LMP_BIGINT, MPI_SUM, world);
  for (int c = 0; c < nc; c++)
    if (nfaces[c] == 0)
      error->all(FLERR,
                 "{}: molecule {} has no faces: the faces of a cell must be angles (i, j, k), counter-clockwise "
                 "seen from outside",
                 style, molid[c]);

  const std::vector<tagint> rbuf = exchange(out);

  // 3. every edge in exactly two faces, traversed in opposite directions; the edge ends, hashed to
  // ranks by vertex, count the distinct vertices of every cell
  const int nedge = (int) rbuf.size() / 4;
  std::vector<std::vector<tagint>> vout(nprocs);
  std::vector<bigint> ne(nc, 0);
  std::vector<int> order(nedge);
  for (int e = 0; e < nedge; e++) order[e] = e;
  std::sort(order.begin(), order.end(), [&rbuf](int p, int q) {
    if (rbuf[4 * p] != rbuf[4 * q]) return rbuf[4 * p] < rbuf[4 * q];
    return rbuf[4 * p + 1] < rbuf[4 * q + 1];
  });
  msg.clear();
  for (int s = 0; s < nedge && msg.empty();) {
    int t = s;
    const tagint a = rbuf[4 * order[s]], b = rbuf[4 * order[s] + 1], mol = rbuf[4 * order[s] + 2];
    while (t < nedge && rbuf[4 * order[t]] == a && rbuf[4 * order[t] + 1] == b) t++;
    const int count = t - s;
    if (count == 1)
      msg = fmt::format("{}: the surface of molecule {} is not closed: edge {}-{} belongs to only one face "
                        "(every edge must be shared by exactly two faces)",
                        style, mol, a, b);
    else if (count > 2)
      msg = fmt::format("{}: the surface of molecule {} is not a closed manifold: edge {}-{} is shared by {} "
                        "faces (every edge must be shared by exactly two faces)",
                        style, mol, a, b, count);
    else if (rbuf[4 * order[s] + 3] == rbuf[4 * order[s + 1] + 3])
      msg = fmt::format("{}: inconsistent face orientation in molecule {}: both faces sharing edge {}-{} run "
                        "through it in the same direction (every face must be counter-clockwise seen from "
                        "outside)",
                        style, mol, a, b);
    if (count == 2) {
      const int c = cell_of(mol);
      if (c >= 0) ne[c]++;
      for (tagint v : {a, b}) {
        std::vector<tagint> &o = vout[(int) (v % nprocs)];
        o.push_back(v);
        o.push_back(mol);
      }
    }
    s = t;
  }
  error_all_if(!msg.empty(), msg);

  // 3b. one molecule = one closed surface: a closed, oriented surface made of k pieces of genus 0 has
  // Euler characteristic V - E + F = 2k (a cell: 2)
  {
    std::vector<tagint> vr = exchange(vout);
    const int nv = (int) vr.size() / 2;
    std::vector<std::pair<tagint, tagint>> vm(nv);
    for (int k = 0; k < nv; k++) vm[k] = {vr[2 * k], vr[2 * k + 1]};
    std::sort(vm.begin(), vm.end());
    vm.erase(std::unique(vm.begin(), vm.end()), vm.end());
    std::vector<bigint> nvc(nc, 0), gnv(nc, 0), gne(nc, 0);
    for (const auto &p : vm) {
      const int c = cell_of(p.second);
      if (c >= 0) nvc[c]++;
    }
    MPI_Allreduce(nvc.data(), gnv.data(), nc, MPI_LMP_BIGINT, MPI_SUM, world);
    MPI_Allreduce(ne.data(), gne.data(), nc, MPI_LMP_BIGINT, MPI_SUM, world);
    for (int c = 0; c < nc; c++) {
      const bigint chi = gnv[c] - gne[c] + nfaces[c];
      if (chi == 2) continue;
      if (chi > 2 && chi % 2 == 0)
        error->all(FLERR,
                   "{}: molecule {} is {} separate closed surfaces, not one cell (V - E + F = {} - {} + {} = {}; "
                   "one closed cell surface has 2): give every cell its own molecule ID",
                   style, molid[c], chi / 2, gnv[c], gne[c], nfaces[c], chi);
      error->all(FLERR,
                 "{}: the surface of molecule {} is not one closed surface of a cell (sphere-like): V - E + F = "
                 "{} - {} + {} = {}, expected 2 (a surface with handles, or several surfaces)",
                 style, molid[c], gnv[c], gne[c], nfaces[c], chi);
    }
  }

  // 4. contiguous cells: every periodic extent shorter than the box (exact test of the image flags:
  // inconsistent flags put two copies of a vertex one box vector apart)
  {
    std::vector<double> lo(3 * nc, 1e300), hi(3 * nc, -1e300), glo(3 * nc), ghi(3 * nc);
    FrameExtent ext{lo, hi, domain->h_inv, domain->triclinic};
    for_each_face(ext);
    MPI_Allreduce(lo.data(), glo.data(), 3 * nc, MPI_DOUBLE, MPI_MIN, world);
    MPI_Allreduce(hi.data(), ghi.data(), 3 * nc, MPI_DOUBLE, MPI_MAX, world);
    const int per[3] = {domain->xperiodic, domain->yperiodic, domain->zperiodic};
    const char *axis = domain->triclinic ? "abc" : "xyz";
    for (int c = 0; c < nc; c++)
      for (int k = 0; k < 3; k++)
        if (per[k] && ghi[3 * c + k] - glo[3 * c + k] >= 1.0 - 1e-6)
          error->all(FLERR,
                     "{}: molecule {} spans {:.6g} periodic box lengths along {} in unwrapped coordinates: its "
                     "image flags do not make the cell contiguous (give each atom the image flags of its "
                     "unwrapped position in the data file, as write_data and the userrbc builders do) or the "
                     "cell touches its own periodic image",
                     style, molid[c], ghi[3 * c + k] - glo[3 * c + k], axis[k]);
  }

  // 5. consistently oriented closed surfaces: outward iff V > 0
  reduce_area_volume();
  for (int c = 0; c < nc; c++)
    if (!(volume[c] > 0.0))
      error->all(FLERR,
                 "{}: molecule {} has volume {:.8g} <= 0: its faces are oriented inward (every face (i, j, k) "
                 "must be counter-clockwise seen from outside)",
                 style, molid[c], volume[c]);

  // 6. no two cells on top of each other
  check_overlaps();
}

/* ----------------------------------------------------------------------
   cells on top of each other at the start (collective): centres closer
   than a quarter of the smaller cell's radius (largest vertex distance
   from its centre) -- far inside any cell, so never a legal contact;
   O(ncells^2) once per run setup
------------------------------------------------------------------------- */

void RBCCells::check_overlaps()
{
  const int nc = ncells();
  if (nc < 2) return;
  reduce_com();
  const int nlocal = atom->nlocal;
  const int *mask = atom->mask;
  const tagint *molecule = atom->molecule;
  double **x = atom->x;
  std::vector<double> rmax(nc, 0.0), grmax(nc, 0.0);
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    const int c = cell_of(molecule[i]);
    if (c < 0) continue;
    double d[3];
    RBCGeom::sub(x[i], &com[3 * c], d);
    domain->minimum_image(d);
    rmax[c] = std::max(rmax[c], RBCGeom::norm(d));
  }
  MPI_Allreduce(rmax.data(), grmax.data(), nc, MPI_DOUBLE, MPI_MAX, world);
  for (int a = 0; a < nc; a++)
    for (int b = a + 1; b < nc; b++) {
      double d[3];
      RBCGeom::sub(&com[3 * a], &com[3 * b], d);
      domain->minimum_image(d);
      const double r = RBCGeom::norm(d), rmin = std::min(grmax[a], grmax[b]);
      if (r < 0.25 * rmin)
        error->all(FLERR,
                   "{}: molecules {} and {} overlap at the start: their centres are {:.4g} apart, inside both cells "
                   "(radii {:.4g} and {:.4g}); place the cells apart (e.g. with python -m userrbc suspension)",
                   style, molid[a], molid[b], r, grmax[a], grmax[b]);
    }
}

/* ----------------------------------------------------------------------
   dihedrals against the faces (collective): records keyed by edge, sent
   to one rank per edge; every dihedral (i1, i2, i3, i4) whose edge i2-i3
   has faces must name them, (i1, i2, i3) and (i4, i3, i2); one dihedral
   per edge
------------------------------------------------------------------------- */

namespace {
// record: a < b (edge), kind (0 face, 1 dihedral), mol, p, q, r
//   face (directed edge u -> v, opposite vertex w): p = u, q = w, r = 0
//   dihedral (i1, i2, i3, i4): p = i2, q = i1, r = i4
void add_edge_record(std::vector<std::vector<tagint>> &out, tagint u, tagint v, tagint kind, tagint mol, tagint p,
                     tagint q, tagint r)
{
  const int nprocs = (int) out.size();
  const tagint a = std::min(u, v), b = std::max(u, v);
  const int dest = (int) (((bigint) a * 7919 + (bigint) b) % nprocs);
  const tagint rec[7] = {a, b, kind, mol, p, q, r};
  out[dest].insert(out[dest].end(), rec, rec + 7);
}
}    // namespace

std::string RBCMesh::check_dihedrals(LAMMPS *lmp, const std::string &style, const std::vector<tagint> &faces,
                                     const std::vector<tagint> &dihedrals, bool every_edge, bool faces_known,
                                     bigint &nofaces)
{
  const int nprocs = lmp->comm->nprocs;
  std::vector<std::vector<tagint>> out(nprocs);
  for (size_t k = 0; k + 3 < faces.size(); k += 4) {
    const tagint *t = &faces[k];
    for (int e = 0; e < 3; e++) add_edge_record(out, t[e], t[(e + 1) % 3], 0, t[3], t[e], t[(e + 2) % 3], 0);
  }
  for (size_t k = 0; k + 4 < dihedrals.size(); k += 5) {
    const tagint *d = &dihedrals[k];
    add_edge_record(out, d[1], d[2], 1, d[4], d[1], d[0], d[3]);
  }
  const std::vector<tagint> rbuf = RBCMesh::exchange(lmp, out);   // qualified: with <utility> in scope ADL also finds std::exchange (C++14)

  const int nrec = (int) rbuf.size() / 7;
  std::vector<int> order(nrec);
  for (int e = 0; e < nrec; e++) order[e] = e;
  const tagint *R = rbuf.data();
  std::sort(order.begin(), order.end(), [R](int p, int q) {
    for (int k = 0; k < 3; k++)
      if (R[7 * p + k] != R[7 * q + k]) return R[7 * p + k] < R[7 * q + k];
    return R[7 * p + 4] < R[7 * q + 4];
  });
  std::string msg;
  nofaces = 0;
  for (int s = 0; s < nrec && msg.empty();) {
    const tagint a = R[7 * order[s]], b = R[7 * order[s] + 1], mol = R[7 * order[s] + 3];
    int t = s;
    std::vector<const tagint *> fc, dh;
    while (t < nrec && R[7 * order[t]] == a && R[7 * order[t] + 1] == b) {
      const tagint *r = R + 7 * order[t];
      (r[2] == 0 ? fc : dh).push_back(r);
      t++;
    }
    s = t;
    if (fc.empty()) {
      nofaces += (bigint) dh.size();
      const tagint *r = dh[0];
      if (faces_known)
        msg = fmt::format("{}: dihedral {} {} {} {} of molecule {}: {}-{} is not an edge of any face (angle) of "
                          "the cell",
                          style, r[5], r[4], r[4] == a ? b : a, r[6], mol, a, b);
    } else if (dh.empty()) {
      if (every_edge)
        msg = fmt::format("{}: edge {}-{} of molecule {} has no dihedral: every edge needs exactly one dihedral "
                          "(i1, i2, i3, i4) with faces (i1, i2, i3) and (i4, i3, i2)",
                          style, a, b, mol);
    } else if (dh.size() > 1) {
      msg = fmt::format("{}: edge {}-{} of molecule {} has {} dihedrals: every edge needs exactly one", style, a,
                        b, mol, dh.size());
    } else if (fc.size() == 2) {
      const tagint *r = dh[0];
      const tagint i2 = r[4], i3 = (i2 == a) ? b : a, i1 = r[5], i4 = r[6];
      const tagint *f2 = (fc[0][4] == i2) ? fc[0] : fc[1];    // the face running i2 -> i3
      const tagint *f3 = (fc[0][4] == i2) ? fc[1] : fc[0];    // the face running i3 -> i2
      if (f2[4] != i2 || f3[4] != i3 || f2[5] != i1 || f3[5] != i4)
        msg = fmt::format("{}: dihedral {} {} {} {} of molecule {} does not match the faces of edge {}-{}: "
                          "(i1, i2, i3) and (i4, i3, i2) must be faces of the cell, counter-clockwise seen from "
                          "outside, i.e. the dihedral {} {} {} {}",
                          style, i1, i2, i3, i4, mol, a, b, f2[5], i2, i3, f3[5]);
    }
  }
  return msg;
}
