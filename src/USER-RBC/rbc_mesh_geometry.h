/* -*- c++ -*- ----------------------------------------------------------
   USER-RBC package for LAMMPS: erythrocyte membranes and suspensions.
   This software is distributed under the GNU General Public License.

   Geometry of triangulated membranes, kept apart from any energy (as in
   Mirheo's membrane kernels): triangle normal, area and its gradient,
   signed volume of the tetrahedron (origin, face) and its gradient, the
   signed dihedral angle between two faces and its gradient.

   Mesh conventions (shared with the template generator, python/userrbc):
   - a face (i, j, k) is counter-clockwise seen from outside, i.e. the
     area vector N = (xj - xi) x (xk - xi) = 2 A n points outward;
   - a dihedral (i1, i2, i3, i4) has the shared edge i2-i3 and the faces
     F1 = (i1, i2, i3) and F2 = (i4, i3, i2), both counter-clockwise.

   All functions take plain double[3] and are inline; positions passed
   to one call must belong to one periodic image (callers apply the
   minimum-image convention).
------------------------------------------------------------------------- */

#ifndef LMP_RBC_MESH_GEOMETRY_H
#define LMP_RBC_MESH_GEOMETRY_H

#include <cmath>

namespace LAMMPS_NS {
namespace RBCGeom {

  // ---------------------------------------------------------------- vectors
  inline void sub(const double *a, const double *b, double *c)
  {
    c[0] = a[0] - b[0];
    c[1] = a[1] - b[1];
    c[2] = a[2] - b[2];
  }
  inline void add(const double *a, const double *b, double *c)
  {
    c[0] = a[0] + b[0];
    c[1] = a[1] + b[1];
    c[2] = a[2] + b[2];
  }
  inline double dot(const double *a, const double *b)
  {
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  }
  inline void cross(const double *a, const double *b, double *c)
  {
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
  }
  inline double norm(const double *a)
  {
    return std::sqrt(dot(a, a));
  }
  inline void scale(double s, const double *a, double *c)
  {
    c[0] = s * a[0];
    c[1] = s * a[1];
    c[2] = s * a[2];
  }

  // ---------------------------------------------------------------- triangles

  // area vector N = (x2 - x1) x (x3 - x1) = 2 A n (outward for a
  // counter-clockwise face); returns |N| = 2 A
  inline double triangle_normal(const double *x1, const double *x2, const double *x3, double *N)
  {
    double a[3], b[3];
    sub(x2, x1, a);
    sub(x3, x1, b);
    cross(a, b, N);
    return norm(N);
  }

  inline double triangle_area(const double *x1, const double *x2, const double *x3)
  {
    double N[3];
    return 0.5 * triangle_normal(x1, x2, x3, N);
  }

  // area A and dA/dx_i = (1/2) n x (x_k - x_j) for (i, j, k) cyclic;
  // returns A, or 0 without touching g* when the triangle is degenerate
  inline double triangle_area_gradient(const double *x1, const double *x2, const double *x3, double *g1,
                                       double *g2, double *g3)
  {
    double N[3], e[3];
    const double twoA = triangle_normal(x1, x2, x3, N);
    if (!(twoA > 0.0)) return 0.0;
    double n[3];
    scale(1.0 / twoA, N, n);
    sub(x3, x2, e);
    cross(n, e, g1);
    sub(x1, x3, e);
    cross(n, e, g2);
    sub(x2, x1, e);
    cross(n, e, g3);
    for (int k = 0; k < 3; k++) {
      g1[k] *= 0.5;
      g2[k] *= 0.5;
      g3[k] *= 0.5;
    }
    return 0.5 * twoA;
  }

  // ---------------------------------------------------------------- volumes

  // signed volume of the tetrahedron (0, x1, x2, x3) = x1 . (x2 x x3) / 6:
  // summed over the counter-clockwise faces of a closed surface it is the
  // enclosed volume (divergence theorem), independent of the origin
  inline double tetra_volume(const double *x1, const double *x2, const double *x3)
  {
    double c[3];
    cross(x2, x3, c);
    return dot(x1, c) / 6.0;
  }

  // ---------------------------------------------------------------- dihedral angle
  //
  // theta = signed angle between the outward normals n1 of F1 = (1,2,3)
  // and n2 of F2 = (4,3,2), e = x3 - x2 the shared edge:
  //   cos theta = n1 . n2,   sin theta = (n1 x n2) . e/|e|,   theta in (-pi, pi]
  // theta > 0: convex edge (the surface turns away from the outward normal,
  // as everywhere on a sphere); theta < 0: concave (the dimples of a
  // discocyte); theta = 0: flat.  With phi the IUPAC dihedral angle of
  // (1,2,3,4) (trans = 180 deg, LAMMPS dihedral styles) theta = phi + pi (mod 2 pi).
  //
  // Gradients, with N1 = (x2-x1)x(x3-x1), N2 = (x3-x4)x(x2-x4):
  //   dtheta/dx1 = -|e| N1/|N1|^2,  dtheta/dx4 = -|e| N2/|N2|^2,
  //   dtheta/dx2 = (s1 - 1) dtheta/dx1 + s4 dtheta/dx4,
  //   dtheta/dx3 = -s1 dtheta/dx1 - (1 + s4) dtheta/dx4,
  //   s1 = (x1-x2).e/|e|^2,  s4 = (x4-x3).e/|e|^2
  // (Blondel & Karplus, J Comput Chem 17 (1996) 1132, rewritten for the
  // mesh normals).

  struct Dihedral {
    double cos_t, sin_t;    // cos and sin of theta
    double g1[3], g2[3], g3[3], g4[3];
    double vb1[3], vb2[3], vb3[3];    // x1-x2, x3-x2, x4-x3 (LAMMPS ev_tally)
  };

  // fills d (cos, sin, gradients); returns false if a face or the edge is
  // degenerate (zero area or zero length), leaving the gradients undefined
  inline bool dihedral_angle_gradient(const double *x1, const double *x2, const double *x3, const double *x4,
                                      Dihedral &d)
  {
    double a[3], b[3], N1[3], N2[3];
    sub(x1, x2, d.vb1);
    sub(x3, x2, d.vb2);
    sub(x4, x3, d.vb3);
    const double *e = d.vb2;
    // N1 = (x2-x1) x (x3-x1) = (x2-x1) x (x3-x2)
    scale(-1.0, d.vb1, a);
    cross(a, e, N1);
    // N2 = (x3-x4) x (x2-x4) = (x3-x4) x (x2-x3)
    scale(-1.0, d.vb3, a);
    scale(-1.0, e, b);
    cross(a, b, N2);
    const double n1sq = dot(N1, N1), n2sq = dot(N2, N2), esq = dot(e, e);
    if (!(n1sq > 0.0) || !(n2sq > 0.0) || !(esq > 0.0)) return false;
    const double elen = std::sqrt(esq);
    const double inv12 = 1.0 / std::sqrt(n1sq * n2sq);
    double c[3];
    cross(N1, N2, c);
    d.cos_t = dot(N1, N2) * inv12;
    d.sin_t = dot(c, e) * inv12 / elen;
    const double s1 = dot(d.vb1, e) / esq;
    const double s4 = dot(d.vb3, e) / esq;
    const double f1 = -elen / n1sq, f4 = -elen / n2sq;
    for (int k = 0; k < 3; k++) {
      d.g1[k] = f1 * N1[k];
      d.g4[k] = f4 * N2[k];
      d.g2[k] = (s1 - 1.0) * d.g1[k] + s4 * d.g4[k];
      d.g3[k] = -s1 * d.g1[k] - (1.0 + s4) * d.g4[k];
    }
    return true;
  }

  // theta alone (radians, in (-pi, pi]); 0 for degenerate input
  inline double dihedral_angle(const double *x1, const double *x2, const double *x3, const double *x4)
  {
    Dihedral d;
    if (!dihedral_angle_gradient(x1, x2, x3, x4, d)) return 0.0;
    return std::atan2(d.sin_t, d.cos_t);
  }

}    // namespace RBCGeom
}    // namespace LAMMPS_NS

#endif
