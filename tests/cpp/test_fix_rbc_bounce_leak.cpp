/* ----------------------------------------------------------------------
   fix rbc/bounce leak test (issue "Cells in fluid", impermeable membranes):
   a deformable red cell (template rbc_500, healthy membrane: wlc/pow,
   rbc/bend, rbc/areavolume) with cytosol inside, in SDPD plasma in a
   periodic box, coupled by rbc/coupling (no slip) and driven through the
   fluid by fix rbc/sediment; 10^4 steps in all.  Every fluid particle is
   classified inside/outside the cell's closed surface (winding number, the
   particle's periodic image nearest to the cell) at the start and at the
   end: none may change side.  The total momentum during the sedimentation
   run (zero total force) stays constant to round-off.  Runs on 1 and 2
   ranks (ctest .np1/.np2).
------------------------------------------------------------------------- */

#include "rbc_testing.h"

#include "fix.h"
#include "library.h"
#include "modify.h"

#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

using namespace LAMMPS_NS;
using rbctest::Lammps;
using rbctest::template_faces;
using rbctest::variable;

namespace {

const int NV = 500;             // vertices of the cell (atom IDs 1..NV)
const double BOX = 10.0;        // box edge (um)
const double DENSITY = 2.0;     // fluid particles per um^3 (deck: 3; reduced for CI)
const int NRELAX = 500;         // steps of nve/limit after the random insertion
const int NSED = 9500;          // steps of sedimentation (NRELAX + NSED = 10^4)

// per atom ID > NV: 1 if inside the cell (winding number of its closed surface; the cell unwrapped around
// its centre of mass, the particle as its image nearest to it: the cell radius is below BOX/2)
std::vector<int> inside_cell(Lammps &l, const std::vector<std::array<int, 3>> &faces)
{
  const double c[3] = {variable(l, "cmx"), variable(l, "cmy"), variable(l, "cmz")};
  return rbctest::inside_closed_surface(l.gather("x"), NV, faces, c, BOX);
}

std::vector<double> total_momentum(Lammps &l)
{
  const auto v = l.gather("v");    // all masses 1
  std::vector<double> p(3, 0.0);
  for (size_t i = 0; i < v.size(); i++) p[i % 3] += v[i];
  return p;
}

double fix_value(Lammps &l, const char *id, int k)
{
  return l.lmp->modify->fix[l.lmp->modify->find_fix(id)]->compute_vector(k);
}

}    // namespace

TEST(FixRBCBounceLeak, CellWithCytosolInPlasmaTenThousandSteps)
{
  const std::string root = RBC_TEST_SOURCE_DIR;
  const std::string mol = root + "/potentials/rbc_500.mol";
  const auto faces = template_faces(mol);
  ASSERT_EQ(faces.size(), 996u);
  const int nfluid = (int) std::lround(DENSITY * BOX * BOX * BOX);

  Lammps l;
  char box[64];
  snprintf(box, sizeof(box), "region box block 0 %g 0 %g 0 %g\n", BOX, BOX, BOX);
  l.script(std::string("units lj\natom_style molecular\natom_modify map array\nboundary p p p\nnewton on\n") +
           (rbctest::nprocs(l.lmp->world) == 2 ? "processors 2 1 1\n" : "") + box +
           "create_box 3 box bond/types 1494 angle/types 996 dihedral/types 1 extra/bond/per/atom 7 "
           "extra/angle/per/atom 4 extra/dihedral/per/atom 7 extra/special/per/atom 41\n"
           "molecule c " + mol + "\n"
           "create_atoms 0 single 5.1 4.9 5.0 mol c 1 rotate 35 1 0.5 0 units box\n"
           "mass * 1.0\n");

  // fluid: random positions (same sequence on every rank) at least 0.4 from the vertices and 0.3 from each
  // other; those inside the cell are cytosol (type 3), the others plasma (type 2)
  const auto xv = l.gather("x");
  std::vector<double> xf;
  std::vector<int> tf;
  {
    rbctest::XorShift rnd;
    auto dist2 = [](const double *a, const double *b) {
      double r2 = 0.0;
      for (int k = 0; k < 3; k++) {
        double d = a[k] - b[k];
        d -= BOX * std::round(d / BOX);
        r2 += d * d;
      }
      return r2;
    };
    for (int tries = 0; (int) tf.size() < nfluid && tries < 50 * nfluid; tries++) {
      const double p[3] = {BOX * rnd(), BOX * rnd(), BOX * rnd()};
      bool ok = true;
      for (int i = 0; i < NV && ok; i++) ok = dist2(p, &xv[3 * i]) > 0.16;
      for (size_t i = 0; i < tf.size() && ok; i++) ok = dist2(p, &xf[3 * i]) > 0.09;
      if (!ok) continue;
      xf.insert(xf.end(), p, p + 3);
      tf.push_back(2);
    }
  }
  ASSERT_GT((int) tf.size(), nfluid * 9 / 10);
  l.script("variable cmx equal xcm(memb,x)\nvariable cmy equal xcm(memb,y)\nvariable cmz equal xcm(memb,z)\n"
           "group memb type 1\n");
  {
    // classify with the same winding-number test as at the end: put them in, then retype
    lammps_create_atoms(l.lmp, (int) tf.size(), nullptr, tf.data(), xf.data(), nullptr, nullptr, 0);
  }
  ASSERT_EQ(l.natoms(), (bigint) (NV + tf.size()));
  auto in0 = inside_cell(l, faces);
  std::string ids;
  int ncyto = 0;
  for (size_t id = NV + 1; id < in0.size(); id++)
    if (in0[id]) {
      ids += " " + std::to_string(id);
      ncyto++;
    }
  ASSERT_GT(ncyto, 50) << "no fluid inside the cell";
  l.cmd("group cyto id" + ids);
  l.script("echo none\ninclude " + root + "/potentials/rbc_params.in\n"
           "variable rho_m equal ${rbc_nv}/${rbc_A0}\n"
           "pair_style hybrid/overlay sdpd/fluid ${rbc_kBT} 4711 rbc/coupling ${rbc_kBT} 4712\n"
           "pair_coeff 1 1 none\n"
           "pair_coeff 2 2 sdpd/fluid ${rbc_eta} 0.0 1.5 eos 100.0 2.0 7 90.0\n"
           "pair_coeff 3 3 sdpd/fluid ${rbc_eta} 0.0 1.5 eos 100.0 2.0 7 90.0\n"
           "pair_coeff 2 3 sdpd/fluid ${rbc_eta} 0.0 1.5\n"
           "pair_coeff 1 2 rbc/coupling noslip ${rbc_eta} 2.0 ${rho_m} 1.0\n"
           "pair_coeff 1 3 rbc/coupling noslip ${rbc_eta} 2.0 ${rho_m} 1.0\n"
           "comm_modify vel yes cutoff 2.5\nneighbor 0.3 bin\nneigh_modify every 1 delay 0 check yes\n"
           "bond_style wlc/pow\ninclude " + root + "/potentials/rbc_500.coeffs\n"
           "angle_style zero\nangle_coeff *\n"
           "dihedral_style rbc/bend\ndihedral_coeff 1 ${rbc_kb} ${rbc_theta0}\n"
           "fix av memb rbc/areavolume ka ${rbc_ka} kd ${rbc_kd} kv ${rbc_kv} area ${rbc_A0} volume ${rbc_V0} "
           "faces " + root + "/potentials/rbc_500.faces\n"
           "timestep 0.002\n");
  l.script("set group cyto type 3\ngroup fluid type 2 3\ngroup plasma type 2\n"
           "velocity all create 1.0 5511 mom yes rot no dist gaussian loop geom\n"
           "fix wall fluid rbc/bounce memb\n"
           "fix int all nve/limit 0.05\n");
  l.cmd("run " + std::to_string(NRELAX) + " post no");
  const auto p0 = total_momentum(l);
  l.script("unfix int\nfix int all nve\nfix sed memb rbc/sediment 0.05 fluid plasma\n");
  l.cmd("run " + std::to_string(NSED) + " post no");
  const auto p1 = total_momentum(l);
  const auto in1 = inside_cell(l, faces);

  int left = 0, entered = 0, nin = 0;
  for (size_t id = NV + 1; id < in0.size(); id++) {
    nin += in0[id];
    if (in0[id] && !in1[id]) left++;
    if (!in0[id] && in1[id]) entered++;
  }
  const double nb = fix_value(l, "wall", 1);
  if (rbctest::rank() == 0)
    printf("rbc/bounce leak test (%d ranks): %d fluid particles, %d inside the cell; %d steps, %g bounces; "
           "%d left the cell, %d entered it; momentum change over the sedimentation run %.3e %.3e %.3e\n",
           rbctest::nprocs(), (int) (in0.size() - NV - 1), nin, NRELAX + NSED, nb, left, entered, p1[0] - p0[0],
           p1[1] - p0[1], p1[2] - p0[2]);
  EXPECT_GT(nb, 1000.0);
  EXPECT_EQ(left, 0);
  EXPECT_EQ(entered, 0);
  for (int k = 0; k < 3; k++) EXPECT_NEAR(p1[k], p0[k], 1e-9) << "total momentum " << k;
}
