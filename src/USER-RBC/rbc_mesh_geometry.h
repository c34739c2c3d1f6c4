/* -*- c++ -*- ----------------------------------------------------------
   USER-RBC package for LAMMPS: erythrocyte membranes and suspensions.
   This software is distributed under the GNU General Public License.

   Geometry of triangulated membranes, kept apart from any energy (as in
   Mirheo's membrane kernels): triangle normal, area and its gradient,
   signed volume of the tetrahedron (origin, face) and its gradient, the
   signed dihedral angle between two faces and its gradient; where a line
   parallel to a box axis crosses a triangle, and sample points of a
   triangle (compute rbc/pores).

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


  // ---------------------------------------------------------------- lines parallel to a box axis
  //
  // Where the line {(u, w) = (pu, pw)} parallel to a box axis crosses a triangle given by its
  // transverse coordinates u[3], w[3] (the axes (axis+1) % 3 and (axis+2) % 3), its axial coordinates
  // a[3] and global vertex ids id[3], by the definition of python/userrbc/gel/geometry.py
  // (line_crossings): a 2D point-in-triangle test in the projection along the line with the top-left
  // tie rule, so that a line through a shared edge or vertex of a closed surface is counted once.  The
  // edge functions are computed with the endpoint of lower vertex id first (two triangles sharing an
  // edge get exactly opposite values); a point on an edge belongs to the triangle for which that edge,
  // counter-clockwise, has direction (du, dw) with dw > 0 or (dw = 0 and du < 0).  Triangles seen
  // edge-on are skipped.  Returns false if the line misses, else the axial position t (barycentric
  // interpolation of a) and the sign: +1 where the line enters the surface moving towards +axis (the
  // outward normal has a negative axial component), -1 where it leaves.
  template <class Id>
  inline bool axis_line_crossing(const double *u, const double *w, const double *a, const Id *id, double pu,
                                 double pw, double &t, int &sign)
  {
    const double D = (u[1] - u[0]) * (w[2] - w[0]) - (w[1] - w[0]) * (u[2] - u[0]);
    if (!(D > 0.0) && !(D < 0.0)) return false;
    const double sD = D > 0.0 ? 1.0 : -1.0;
    static const int P[3] = {1, 2, 0}, Q[3] = {2, 0, 1};    // the edge opposite vertex r
    double e[3];
    for (int r = 0; r < 3; r++) {
      const int p = P[r], q = Q[r];
      const bool swap = id[p] > id[q];
      const int ip = swap ? q : p, iq = swap ? p : q;
      double ee = (u[iq] - u[ip]) * (pw - w[ip]) - (w[iq] - w[ip]) * (pu - u[ip]);
      if (swap) ee = -ee;    // the edge function of the directed edge p -> q
      const double eo = sD * ee;
      const double du = sD * (u[q] - u[p]), dw = sD * (w[q] - w[p]);
      const bool owned = dw > 0.0 || (dw == 0.0 && du < 0.0);
      if (!(eo > 0.0 || (eo == 0.0 && owned))) return false;
      e[r] = ee;
    }
    const double s = e[0] + e[1] + e[2];
    t = (e[0] / s) * a[0] + (e[1] / s) * a[1] + (e[2] / s) * a[2];
    sign = D > 0.0 ? -1 : 1;
    return true;
  }

  // ---------------------------------------------------------------- sampling a triangle
  //
  // barycentric weights of the points of a triangle on the lattice of step 1/m along its edges,
  // (m - i - j, i, j)/m for i = 0..m, j = 0..m-i, appended to w (3 per point; (m+1)(m+2)/2 points): at
  // spacing <= gap_spacing when m = ceil(longest edge / gap_spacing) (python/userrbc/gel/pores.py)
  template <class Vec> inline void triangle_sample_weights(int m, Vec &w)
  {
    for (int i = 0; i <= m; i++)
      for (int j = 0; j <= m - i; j++) {
        w.push_back(((double) m - (double) (i + j)) / m);
        w.push_back((double) i / m);
        w.push_back((double) j / m);
      }
  }
  // the point of weights b of the triangle (x1, x2, x3)
  inline void triangle_point(const double *b, const double *x1, const double *x2, const double *x3, double *p)
  {
    for (int k = 0; k < 3; k++) p[k] = b[0] * x1[k] + b[1] * x2[k] + b[2] * x3[k];
  }

}    // namespace RBCGeom
}    // namespace LAMMPS_NS

#endif
