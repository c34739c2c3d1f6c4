/* -*- c++ -*- ----------------------------------------------------------
   USER-RBC package for LAMMPS: erythrocyte membranes and suspensions.
   This software is distributed under the GNU General Public License.

   In-situ gel analysis shared by compute rbc/shape, compute
   rbc/clusters and compute rbc/pores, by the definitions of the Python analysis
   (python/userrbc/gel/shape.py, percolation.py, contact.py):

   - per-cell vertex centroid and gyration tensor, reduced over ranks;
     every cell must lie within half a box edge of its centroid (the cell
     frame: a vertex at x is taken at its image nearest the centroid);
   - cell contacts (a, b, n): some vertex of cell a and some vertex of
     cell b closer than the contact distance, found on each rank between
     its owned vertices and its owned and ghost vertices, with the image
     shift n (the image of b displaced by -n L touches a), gathered to
     every rank, sorted and unique;
   - clusters (connected components; label 0 = the largest, ties by the
     lowest cell index) and their wrapping vectors (net image shift of the
     cycles of the contact graph; a cluster percolates along x when one of
     them has a non-zero x component);
   - for compute rbc/pores (python/userrbc/gel/pores.py, geometry.py):
     the cell meshes gathered on every rank, the crossings of lines
     parallel to a box axis with them, the chords outside the cells, and
     the contact gaps between two different cells.
------------------------------------------------------------------------- */

#ifndef LMP_RBC_GEL_H
#define LMP_RBC_GEL_H

#include "lmptype.h"

#include <array>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

namespace LAMMPS_NS {
class LAMMPS;
class RBCCells;

namespace RBCGel {

  // when two cells are in contact (python/userrbc/gel/contact.py): vertex pairs closer than distance
  // (0: never); from the adhesion potential: r* = (26/7)^(1/6) sigma if the LJ potential has a well
  // (eps > 0 and rc > 2^(1/6) sigma), capped at rc
  struct ContactRule {
    double distance = 0.0;
    std::string describe;
  };
  ContactRule lj_rule(double eps, double sigma, double rc);
  // parse the values after a 'contact' keyword at arg[iarg]: "<distance>" or "lj <eps> <sigma> <rc>";
  // returns the number of values consumed
  int parse_contact(LAMMPS *lmp, const std::string &style, int narg, char **arg, int iarg, ContactRule &rule);

  using Edge = std::array<int, 5>;    // cells a < b and the image shift n

  struct Frame {
    std::vector<double> centroid;    // 3 per cell, in the unwrapped frame of the cell's reference atom
    std::vector<double> gyration;    // 6 per cell: xx yy zz xy xz yz
    std::vector<bigint> nvert;       // vertices per cell
  };
  // collective: centroids and gyration tensors of the group's cells (cells->update_reference() first)
  void centroid_gyration(LAMMPS *lmp, RBCCells *cells, int groupbit, const std::string &style, Frame &fr);
  // collective: every contact of the group's cells, on every rank
  std::vector<Edge> contacts(LAMMPS *lmp, RBCCells *cells, int groupbit, const std::string &style,
                             const Frame &fr, double distance);

  // cluster label of each of n cells from undirected pairs (0 = largest cluster, then by decreasing size,
  // ties by the lowest cell index); sizes[label]
  std::vector<int> cluster_labels(int n, const std::vector<std::array<int, 2>> &pairs, std::vector<int> &sizes);
  // wrapping vectors (sign-normalised, sorted, unique) of every cluster label
  std::vector<std::vector<std::array<int, 3>>> wrapping(int n, const std::vector<Edge> &edges,
                                                        const std::vector<int> &labels, int nlabels);
  // rank of a set of integer 3-vectors (the dimension of the wrapping: 1 strand, 2 sheet, 3 network)
  int rank(const std::vector<std::array<int, 3>> &w);
  // nematic order S of unit axes: largest eigenvalue of Q = <(3 n n - I)/2>
  double nematic(const std::vector<std::array<double, 3>> &axes);


  // ------------------------------------------------------------------ pores (compute rbc/pores)
  // python/userrbc/gel/pores.py and geometry.py

  // collective: every rank's values concatenated in rank order, on every rank
  std::vector<double> allgather(LAMMPS *lmp, const std::vector<double> &mine);

  // every vertex and face of the group's cells, on every rank, in an order independent of the
  // domain decomposition: vertices sorted by (cell, atom ID), faces by (cell, atom IDs)
  struct Mesh {
    std::vector<double> x;                    // 3 per vertex: (x - boxlo) + image L (unwrapped, the dump's frame)
    std::vector<int> vcell;                   // cell of each vertex
    std::vector<tagint> tag;                  // atom ID of each vertex
    std::vector<int> first;                   // first vertex of each cell, ncells + 1 entries
    std::vector<std::array<int, 3>> face;     // vertex indices, counter-clockwise seen from outside
    std::vector<int> fcell;                   // cell of each face
    int ncells() const { return first.empty() ? 0 : (int) first.size() - 1; }
  };
  // collective: gather the vertices (positions at this step) and, if faces_too, the faces (the angles);
  // stops with an error if an edge of a face is longer than half a box edge in the unwrapped frame
  // (image flags that do not make the cell contiguous, or a cell larger than half the box)
  void gather_mesh(LAMMPS *lmp, RBCCells *cells, int groupbit, const std::string &style, Mesh &m, bool faces_too);

  // lines parallel to box axis 'axis' at transverse positions u_j = u0 + j du (j < nu), v_k = v0 + k dv
  // (k < nv), (u, v) = the axes (axis+1) % 3, (axis+2) % 3; line index j nv + k (geometry.LineGrid: a
  // step is 1 when there is only one line along it)
  struct LineGrid {
    int axis;
    double u0, du;
    int nu;
    double v0, dv;
    int nv;
    LineGrid(int ax, double u0_, double du_, int nu_, double v0_, double dv_, int nv_) :
        axis(ax), u0(u0_), du(nu_ > 1 ? du_ : 1.0), nu(nu_), v0(v0_), dv(nv_ > 1 ? dv_ : 1.0), nv(nv_)
    {
    }
    int n() const { return nu * nv; }
    double u(int line) const { return u0 + (line / nv) * du; }
    double v(int line) const { return v0 + (line % nv) * dv; }
  };
  struct Crossing {
    int line;
    double t;    // axial position in the cell's unwrapped frame (not reduced modulo L)
    int sign;    // +1 entering a cell towards +axis, -1 leaving
  };
  // every crossing of the lines of g (only those with want[line] != 0 if want) with the faces of m,
  // every face replicated by the periodic shifts that bring it over the grid (geometry.line_crossings)
  void line_crossings(const Mesh &m, const double *L, const LineGrid &g, const std::vector<char> *want,
                      std::vector<Crossing> &out);
  struct Chord {
    int line;
    double length, start;    // start in [0, L_axis)
    bool spanning;           // the line crosses no cell: one chord of the box length
  };
  // the chords (arcs of the periodic lines outside every cell) from the crossings (geometry.chords);
  // lines with want[line] != 0 (all if no want); returns the number of bad lines (crossing signs that do
  // not add up to 0, or a negative depth: an open or inverted surface)
  int chords(std::vector<Crossing> &crossings, int nlines, double La, const std::vector<char> *want,
             std::vector<Chord> &out);

  // the contact gaps of pores.ContactGaps: a point is in a gap when the sum of its distances to the two
  // nearest different cells is below 'distance'; distances to the barycentric samples at spacing <=
  // 'spacing' (m = ceil(longest edge of the first cell / spacing)) of the faces with a vertex within
  // distance + 2 x that edge of a vertex of another cell (the only faces that can hold the nearest points
  // of a gap point); periodic box L.  The samples are binned at >= distance/2.
  class ContactGaps {
   public:
    // zq: only points in the planes z = zq will be asked about (the faces far from them are left out)
    ContactGaps(const Mesh &m, const double *L, double distance, double spacing,
                const std::vector<double> *zq = nullptr);
    // is q in a contact gap (d1 + d2 < distance)?
    bool contains(const double *q) const
    {
      bool in;
      Near n;
      classify(q, 1.0, in, n, 0.0);
      return in;
    }
    // the same, and how many of the next points at spacing h along any straight line from q are
    // certainly classified alike: d1 and the second-nearest distance d2 are 1-Lipschitz, so d1 + d2 changes
    // by at most 2h from one point to the next (skips only where the margin exceeds 1e-9 distance)
    // prev: d1 and d2 found at a point 'moved' before on the same line (upper bounds d + moved here; +inf
    // when unknown), updated
    struct Near {
      double d1 = HUGE_VAL, d2 = HUGE_VAL;
    };
    long classify(const double *q, double h, bool &in, Near &prev, double moved) const;
    bool empty() const { return ncellsampled < 2; }
    size_t nsamples() const { return pcell.size(); }
    double memory() const;

   private:
    double L[3], s[3], distance, reach, smin;
    int nb[3], ncellsampled, chebmax;
    bool sorted_search;                          // the offsets below cover distinct bins
    std::vector<double> px;                      // 3 per sample, wrapped into [0, L)
    std::vector<int> pcell;                      // cell of each sample
    std::vector<int> runend;                     // end of the run of samples of the same cell in its bin
    std::vector<int> start;                      // samples of bin b: start[b] .. start[b+1]
    std::vector<unsigned char> cheb;             // Chebyshev distance (in bins, capped) to a bin with samples
    // coarse bins (>= distance/2): the two nearest distinct cells in Chebyshev distance (coarse bins,
    // capped at lmax + 1), cells ca, cb (-1: none) at distances da <= db
    int cnb[3], lmax;
    double cs[3], csmin;
    std::vector<int> ca, cb;
    std::vector<unsigned char> da, db;
    std::vector<std::array<int, 3>> offs;        // bin offsets by increasing lower bound of the distance
    std::vector<double> offlb;                   // that lower bound (squared), for any point of the bin
    int bin(double x, int k) const;
    double nearest(const double *q, const int *b, int skip, double bound2, int &cell) const;
  };

}    // namespace RBCGel
}    // namespace LAMMPS_NS

#endif
