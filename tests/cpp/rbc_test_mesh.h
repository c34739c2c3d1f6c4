/* ----------------------------------------------------------------------
   USER-RBC tests: small closed triangulated membranes built in the test
   (icosahedron, subdivided icosahedra), their edges and dihedrals in the
   mesh conventions of rbc_mesh_geometry.h, LAMMPS data files with one or
   more cells (periodic images wrapped into the box), and an independent
   long-double reference of area, volume and bending energy.
------------------------------------------------------------------------- */

#ifndef RBC_TEST_MESH_H
#define RBC_TEST_MESH_H

#include "rbc_testing.h"

#include <mpi.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace rbctest {

// write_file() after a barrier: a rank still reading the previous file (e.g. a MPI_COMM_SELF
// instance on rank 1) must not see rank 0 overwrite it; call collectively on MPI_COMM_WORLD
inline std::string write_shared(const std::string &name, const std::string &text)
{
  MPI_Barrier(MPI_COMM_WORLD);
  return write_file(name, text);
}

struct Mesh {
  std::vector<std::array<double, 3>> x;
  std::vector<std::array<int, 3>> faces;        // counter-clockwise seen from outside, 0-based
  std::vector<std::array<int, 2>> edges;        // sorted pairs
  std::vector<std::array<int, 4>> dihedrals;    // (i1, i2, i3, i4): F1 = (i1,i2,i3), F2 = (i4,i3,i2)
  int nv() const { return (int) x.size(); }
};

inline void orient_outward(Mesh &m)
{
  for (auto &f : m.faces) {
    const auto &a = m.x[f[0]], &b = m.x[f[1]], &c = m.x[f[2]];
    double u[3], v[3], n[3], cen[3];
    for (int k = 0; k < 3; k++) {
      u[k] = b[k] - a[k];
      v[k] = c[k] - a[k];
      cen[k] = (a[k] + b[k] + c[k]) / 3.0;
    }
    n[0] = u[1] * v[2] - u[2] * v[1];
    n[1] = u[2] * v[0] - u[0] * v[2];
    n[2] = u[0] * v[1] - u[1] * v[0];
    if (n[0] * cen[0] + n[1] * cen[1] + n[2] * cen[2] < 0) std::swap(f[1], f[2]);
  }
}

inline void build_topology(Mesh &m)
{
  // directed edge (a -> b) -> third vertex of the face containing it
  std::map<std::pair<int, int>, int> opp;
  for (const auto &f : m.faces)
    for (int k = 0; k < 3; k++) opp[{f[k], f[(k + 1) % 3]}] = f[(k + 2) % 3];
  m.edges.clear();
  m.dihedrals.clear();
  for (const auto &p : opp) {
    const int a = p.first.first, b = p.first.second;
    if (a > b) continue;
    m.edges.push_back({a, b});
    // F1 contains a -> b: (i1, a, b); F2 contains b -> a: (i4, b, a)
    m.dihedrals.push_back({p.second, a, b, opp.at({b, a})});
  }
}

// regular icosahedron with circumradius R
inline Mesh icosahedron(double R = 1.0)
{
  Mesh m;
  const double t = (1.0 + std::sqrt(5.0)) / 2.0, s = R / std::sqrt(1.0 + t * t);
  const double v[12][3] = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                           {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  for (auto &p : v) m.x.push_back({p[0] * s, p[1] * s, p[2] * s});
  m.faces = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
             {11, 10, 2}, {10, 7, 6}, {7, 1, 8},   {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
             {3, 8, 9},  {4, 9, 5},  {2, 4, 11},  {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  orient_outward(m);
  build_topology(m);
  return m;
}

// loop subdivision without smoothing: every face into four, new vertices on the sphere of radius R
inline Mesh subdivide(const Mesh &in, double R = 1.0)
{
  Mesh m;
  m.x = in.x;
  std::map<std::pair<int, int>, int> mid;
  auto midpoint = [&](int a, int b) {
    auto key = std::make_pair(std::min(a, b), std::max(a, b));
    auto it = mid.find(key);
    if (it != mid.end()) return it->second;
    std::array<double, 3> p;
    double r = 0;
    for (int k = 0; k < 3; k++) {
      p[k] = 0.5 * (m.x[a][k] + m.x[b][k]);
      r += p[k] * p[k];
    }
    r = std::sqrt(r);
    for (int k = 0; k < 3; k++) p[k] *= R / r;
    m.x.push_back(p);
    mid[key] = (int) m.x.size() - 1;
    return (int) m.x.size() - 1;
  };
  for (const auto &f : in.faces) {
    const int a = midpoint(f[0], f[1]), b = midpoint(f[1], f[2]), c = midpoint(f[2], f[0]);
    m.faces.push_back({f[0], a, c});
    m.faces.push_back({f[1], b, a});
    m.faces.push_back({f[2], c, b});
    m.faces.push_back({a, b, c});
  }
  build_topology(m);
  return m;
}

// deterministic pseudo-random displacements of relative size amp (keeps orientation)
inline void perturb(Mesh &m, double amp, unsigned seed = 12345u)
{
  unsigned s = seed;
  auto rnd = [&s]() {
    s = s * 1664525u + 1013904223u;
    return ((s >> 8) & 0xffffff) / double(0x1000000) - 0.5;
  };
  for (auto &p : m.x)
    for (int k = 0; k < 3; k++) p[k] *= 1.0 + 2.0 * amp * rnd();
}

// anisotropic scaling (an ellipsoid: faces keep their orientation)
inline void stretch(Mesh &m, double sx, double sy, double sz)
{
  for (auto &p : m.x) {
    p[0] *= sx;
    p[1] *= sy;
    p[2] *= sz;
  }
}

struct Cell {
  const Mesh *mesh;
  double center[3];
  long mol;
};

struct DataOptions {
  double L = 6.0;              // cubic box [0, L)
  int bond_types = 1;          // bond type = 1 + edge % bond_types
  bool face_types = true;      // angle type = face index + 1 (stress-free), else 1
  int dihedral_types = 1;      // dihedral type = 1 + edge % dihedral_types
  bool with_bonds = true;
  std::string style = "molecular";
  bool zero_images = false;    // write image flags 0 (wrong for cells across a boundary)
};

inline double wrap(double v, double L)
{
  v = std::fmod(v, L);
  if (v < 0) v += L;
  if (v >= L) v -= L;
  return v;
}

// LAMMPS data file: atom IDs 1.. cell by cell, coordinates wrapped into the box with the image flags of
// the unwrapped positions (every cell contiguous, as write_data writes it); zero_images: all flags 0
// instead (cells straddling a boundary are then not contiguous: an input error)
inline std::string data_file(const std::vector<Cell> &cells, const DataOptions &o = DataOptions())
{
  long na = 0, nb = 0, nang = 0, nd = 0;
  for (const auto &c : cells) {
    na += c.mesh->nv();
    nb += (long) c.mesh->edges.size();
    nang += (long) c.mesh->faces.size();
    nd += (long) c.mesh->dihedrals.size();
  }
  int nfaces = 0;
  for (const auto &c : cells) nfaces = std::max(nfaces, (int) c.mesh->faces.size());
  std::ostringstream s;
  s.precision(17);
  s << "USER-RBC test membranes\n\n" << na << " atoms\n";
  if (o.with_bonds) s << nb << " bonds\n";
  s << nang << " angles\n" << nd << " dihedrals\n1 atom types\n";
  if (o.with_bonds) s << o.bond_types << " bond types\n";
  s << (o.face_types ? nfaces : 1) << " angle types\n" << o.dihedral_types << " dihedral types\n\n";
  s << "0 " << o.L << " xlo xhi\n0 " << o.L << " ylo yhi\n0 " << o.L << " zlo zhi\n\nMasses\n\n1 1.0\n\n";
  s << "Atoms # " << o.style << "\n\n";
  long id = 1;
  for (const auto &c : cells)
    for (const auto &p : c.mesh->x) {
      s << id++ << " " << c.mol << " 1";
      long img[3];
      for (int k = 0; k < 3; k++) {
        const double v = p[k] + c.center[k];
        const double w = wrap(v, o.L);
        img[k] = std::lround((v - w) / o.L);    // v = w + img * L as closely as doubles allow
        s << " " << w;
      }
      for (int k = 0; k < 3; k++) s << " " << (o.zero_images ? 0L : img[k]);
      s << "\n";
    }
  long off = 0, n = 1;
  if (o.with_bonds) {
    s << "\nBonds\n\n";
    for (const auto &c : cells) {
      for (size_t e = 0; e < c.mesh->edges.size(); e++)
        s << n++ << " " << 1 + (long) e % o.bond_types << " " << off + c.mesh->edges[e][0] + 1 << " "
          << off + c.mesh->edges[e][1] + 1 << "\n";
      off += c.mesh->nv();
    }
  }
  s << "\nAngles\n\n";
  off = 0;
  n = 1;
  for (const auto &c : cells) {
    for (size_t f = 0; f < c.mesh->faces.size(); f++) {
      const auto &F = c.mesh->faces[f];
      s << n++ << " " << (o.face_types ? (long) f + 1 : 1L) << " " << off + F[0] + 1 << " " << off + F[1] + 1 << " "
        << off + F[2] + 1 << "\n";
    }
    off += c.mesh->nv();
  }
  s << "\nDihedrals\n\n";
  off = 0;
  n = 1;
  for (const auto &c : cells) {
    for (size_t e = 0; e < c.mesh->dihedrals.size(); e++) {
      const auto &D = c.mesh->dihedrals[e];
      s << n++ << " " << 1 + (long) e % o.dihedral_types;
      for (int k = 0; k < 4; k++) s << " " << off + D[k] + 1;
      s << "\n";
    }
    off += c.mesh->nv();
  }
  return s.str();
}

// ---------------------------------------------------------------- independent reference (long double)
typedef std::array<long double, 3> V3;
inline V3 v3sub(const V3 &a, const V3 &b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
inline V3 v3cross(const V3 &a, const V3 &b)
{
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
inline long double v3dot(const V3 &a, const V3 &b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
inline long double v3norm(const V3 &a) { return sqrtl(v3dot(a, a)); }

// positions of the atoms of one cell (IDs first..first+nv-1, 1-based) from gathered coordinates,
// unwrapped by the minimum image relative to the cell's first atom
inline std::vector<V3> cell_positions(const std::vector<double> &x, long first, int nv, double L)
{
  std::vector<V3> y(nv);
  const long double L_ = L;
  for (int i = 0; i < nv; i++)
    for (int k = 0; k < 3; k++) {
      long double d = (long double) x[3 * (first - 1 + i) + k] - (long double) x[3 * (first - 1) + k];
      d -= L_ * roundl(d / L_);
      y[i][k] = (long double) x[3 * (first - 1) + k] + d;
    }
  return y;
}

inline long double face_area(const std::vector<V3> &y, const std::array<int, 3> &f)
{
  return 0.5L * v3norm(v3cross(v3sub(y[f[1]], y[f[0]]), v3sub(y[f[2]], y[f[0]])));
}
inline long double mesh_area(const std::vector<V3> &y, const Mesh &m)
{
  long double a = 0;
  for (const auto &f : m.faces) a += face_area(y, f);
  return a;
}
inline long double mesh_volume(const std::vector<V3> &y, const Mesh &m)
{
  long double v = 0;
  for (const auto &f : m.faces) v += v3dot(y[f[0]], v3cross(y[f[1]], y[f[2]])) / 6.0L;
  return v;
}
// signed angle between outward normals, by the definition (not by the code's formula)
inline long double bend_angle(const std::vector<V3> &y, const std::array<int, 4> &d)
{
  const V3 n1 = v3cross(v3sub(y[d[1]], y[d[0]]), v3sub(y[d[2]], y[d[0]]));
  const V3 n2 = v3cross(v3sub(y[d[2]], y[d[3]]), v3sub(y[d[1]], y[d[3]]));
  const V3 e = v3sub(y[d[2]], y[d[1]]);
  return atan2l(v3dot(v3cross(n1, n2), e) / v3norm(e), v3dot(n1, n2));
}

}    // namespace rbctest

#endif
