/* -*- c++ -*- ----------------------------------------------------------
   USER-RBC package for LAMMPS: erythrocyte membranes and suspensions.
   This software is distributed under the GNU General Public License.

   In-situ gel analysis shared by compute rbc/shape and compute
   rbc/clusters, by the definitions of the Python analysis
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
     them has a non-zero x component).
------------------------------------------------------------------------- */

#ifndef LMP_RBC_GEL_H
#define LMP_RBC_GEL_H

#include "lmptype.h"

#include <array>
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

}    // namespace RBCGel
}    // namespace LAMMPS_NS

#endif
