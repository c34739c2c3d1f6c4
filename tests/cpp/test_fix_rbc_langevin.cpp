/* ----------------------------------------------------------------------
   fix rbc/langevin: a rigid motion of a cell feels gamma only, the
   internal friction acts on the velocities less the least-squares rigid
   fit of each cell (computed here independently, by 6x6 normal
   equations), with cells across periodic boundaries and split over two
   ranks; fluctuation-dissipation: internal, translational and rotational
   temperatures at kBT; a restart continues the same trajectory
   (counter-based noise); bad input.
------------------------------------------------------------------------- */

#include "rbc_testing.h"
#include "rbc_test_mesh.h"

#include "fix.h"
#include "modify.h"

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

using namespace LAMMPS_NS;
using rbctest::Lammps;

namespace {

const double L = 6.0;

struct System {
  rbctest::Mesh m1, m2;
  std::vector<rbctest::Cell> cells;
  rbctest::DataOptions opt;
  System()
  {
    m1 = rbctest::subdivide(rbctest::icosahedron(1.0));
    m2 = m1;
    rbctest::perturb(m1, 0.08, 7u);
    rbctest::perturb(m2, 0.08, 99u);
    rbctest::stretch(m2, 1.0, 0.8, 0.6);
    // cell 3 straddles the x, y and z boundaries; cell 7 the x = L/2 rank boundary
    cells = {{&m1, {0.2, 5.9, 0.1}, 3}, {&m2, {3.0, 2.8, 3.2}, 7}};
    opt.L = L;
    opt.face_types = false;
  }
  int natoms() const { return m1.nv() + m2.nv(); }
  // unwrapped position of atom index a (0-based, cell by cell)
  void position(int a, double *y) const
  {
    const rbctest::Cell &c = a < m1.nv() ? cells[0] : cells[1];
    const auto &p = a < m1.nv() ? m1.x[a] : m2.x[a - m1.nv()];
    for (int k = 0; k < 3; k++) y[k] = p[k] + c.center[k];
  }
};
const System &sys()
{
  static System s;
  return s;
}

// velocities: per cell a rigid motion V + w x (y - c) plus, with amp > 0, a random field
std::vector<double> velocities(double amp)
{
  const System &s = sys();
  const double V[2][3] = {{0.3, -0.2, 0.1}, {-0.1, 0.05, 0.4}}, W[2][3] = {{0.2, 0.5, -0.3}, {-0.4, 0.1, 0.25}};
  std::vector<double> v(3 * s.natoms());
  rbctest::XorShift rnd;
  for (int a = 0; a < s.natoms(); a++) {
    const int c = a < s.m1.nv() ? 0 : 1;
    double y[3], r[3];
    s.position(a, y);
    for (int k = 0; k < 3; k++) r[k] = y[k] - s.cells[c].center[k];
    const double *w = W[c];
    const double wr[3] = {w[1] * r[2] - w[2] * r[1], w[2] * r[0] - w[0] * r[2], w[0] * r[1] - w[1] * r[0]};
    for (int k = 0; k < 3; k++) v[3 * a + k] = V[c][k] + wr[k] + amp * (rnd() - 0.5);
  }
  return v;
}

std::string data(const std::vector<double> &v)
{
  std::ostringstream s;
  s.precision(17);
  s << rbctest::data_file(sys().cells, sys().opt) << "\nVelocities\n\n";
  for (size_t a = 0; a < v.size() / 3; a++) s << a + 1 << " " << v[3 * a] << " " << v[3 * a + 1] << " " << v[3 * a + 2] << "\n";
  return s.str();
}

void setup(Lammps &l, const std::string &fix, const std::vector<double> &v, const std::string &bonds = "zero")
{
  const std::string path = rbctest::write_shared("langevin.data", data(v));
  l.script(std::string("units lj\natom_style molecular\natom_modify map array\nboundary p p p\n") +
           (rbctest::nprocs(l.lmp->world) == 2 ? "processors 2 1 1\n" : "") + "read_data " + path +
           "\nangle_style zero\nangle_coeff *\ndihedral_style zero\ndihedral_coeff *\ncomm_modify cutoff 2.5\n"
           "pair_style zero 1.0\npair_coeff * *\n" +
           (bonds == "zero" ? "bond_style zero\nbond_coeff *\n" : "bond_style harmonic\nbond_coeff * 50.0 0.62\n") +
           fix + "\n");
}

// the internal part of w (3 per atom, one cell: atoms first..first+n-1): w less its least-squares rigid fit
// V + omega x (y - y0), by the 6x6 normal equations, long double Gauss-Jordan
std::vector<long double> internal_part(const std::vector<double> &w, int first, int n)
{
  const System &s = sys();
  std::vector<std::array<long double, 3>> r(n);
  for (int a = 0; a < n; a++) {
    double y[3];
    s.position(first + a, y);
    for (int k = 0; k < 3; k++) r[a][k] = y[k];
  }
  // columns of A for atom a: d/dV = I, d/domega of omega x r = -[r]x
  auto col = [&](int a, int j, int k) -> long double {    // A[(a,k), j]
    if (j < 3) return j == k ? 1.0L : 0.0L;
    const int m = j - 3;    // (e_m x r)_k
    const long double e[3] = {m == 0 ? 1.0L : 0.0L, m == 1 ? 1.0L : 0.0L, m == 2 ? 1.0L : 0.0L};
    const long double c[3] = {e[1] * r[a][2] - e[2] * r[a][1], e[2] * r[a][0] - e[0] * r[a][2],
                              e[0] * r[a][1] - e[1] * r[a][0]};
    return c[k];
  };
  long double M[6][7] = {};
  for (int a = 0; a < n; a++)
    for (int k = 0; k < 3; k++)
      for (int i = 0; i < 6; i++) {
        for (int j = 0; j < 6; j++) M[i][j] += col(a, i, k) * col(a, j, k);
        M[i][6] += col(a, i, k) * w[3 * (first + a) + k];
      }
  for (int i = 0; i < 6; i++) {
    int p = i;
    for (int q = i + 1; q < 6; q++)
      if (fabsl(M[q][i]) > fabsl(M[p][i])) p = q;
    for (int j = 0; j < 7; j++) std::swap(M[i][j], M[p][j]);
    for (int q = 0; q < 6; q++) {
      if (q == i) continue;
      const long double f = M[q][i] / M[i][i];
      for (int j = 0; j < 7; j++) M[q][j] -= f * M[i][j];
    }
  }
  long double p[6];
  for (int i = 0; i < 6; i++) p[i] = M[i][6] / M[i][i];
  std::vector<long double> out(3 * n);
  for (int a = 0; a < n; a++)
    for (int k = 0; k < 3; k++) {
      long double fit = 0;
      for (int j = 0; j < 6; j++) fit += col(a, j, k) * p[j];
      out[3 * a + k] = w[3 * (first + a) + k] - fit;
    }
  return out;
}

double fixvec(Lammps &l, int i)
{
  return l.lmp->modify->fix[l.lmp->modify->find_fix("lang")]->compute_vector(i);
}

}    // namespace

TEST(FixRBCLangevin, RigidMotionFeelsGammaOnly)
{
  // no noise (kBT = 0): the force is the friction alone; a rigid motion of each cell feels -gamma v
  const double g = 0.7;
  const auto v = velocities(0.0);
  Lammps l;
  setup(l, "fix lang all rbc/langevin 0.0 4242 gamma 0.7 internal 25.0", v);
  l.cmd("run 0");
  const auto f = l.gather("f");
  double worst = 0.0;
  for (size_t k = 0; k < v.size(); k++) worst = std::max(worst, std::fabs(f[k] + g * v[k]));
  EXPECT_LT(worst, 1e-11) << "a rigid motion felt the internal friction";
  EXPECT_LT(fixvec(l, 0), 1e-20) << "internal temperature of a rigid motion";
}

TEST(FixRBCLangevin, InternalFrictionActsOnTheNonRigidPart)
{
  const double g = 0.7, gi = 25.0;
  const auto v = velocities(0.6);
  Lammps l;
  setup(l, "fix lang all rbc/langevin 0.0 4242 gamma 0.7 internal 25.0", v);
  l.cmd("run 0");
  const auto f = l.gather("f");
  const int n1 = sys().m1.nv(), n2 = sys().m2.nv();
  const auto u1 = internal_part(v, 0, n1), u2 = internal_part(v, n1, n2);
  double worst = 0.0, scale = 0.0;
  for (int a = 0; a < n1 + n2; a++)
    for (int k = 0; k < 3; k++) {
      const long double u = a < n1 ? u1[3 * a + k] : u2[3 * (a - n1) + k];
      const double ref = (double) (-g * v[3 * a + k] - gi * u);
      worst = std::max(worst, std::fabs(f[3 * a + k] - ref));
      scale = std::max(scale, std::fabs(ref));
    }
  EXPECT_LT(worst, 1e-10 * scale) << "internal friction differs from -gamma_int (v - rigid fit)";
  // the internal temperature is the kinetic energy of that internal part over 3N - 6 per cell
  long double ke = 0;
  for (auto x : u1) ke += 0.5L * x * x;
  for (auto x : u2) ke += 0.5L * x * x;
  EXPECT_NEAR(fixvec(l, 0), (double) (2 * ke / (3.0L * (n1 + n2) - 12)), 1e-10);
}

// RBC_TEST_LABELS: physics
TEST(FixRBCLangevin, TemperaturesAtKBT)
{
  // harmonic edges (a stressed but stable network), kBT = 1.3: time averages of the internal, translational
  // and rotational temperatures over 100 tau (the cells' velocities decorrelate in m_cell/(N gamma) = 0.5 tau:
  // about 200 samples of 6 rigid degrees of freedom, a 4 % statistical error of the rigid temperatures)
  Lammps l;
  setup(l, "fix lang all rbc/langevin 1.3 777 gamma 2.0 internal 4.0\nfix nve all nve\ntimestep 0.005",
        velocities(0.0), "harmonic");
  l.cmd("run 2000");
  l.cmd("reset_timestep 0");
  l.cmd("fix avt2 all ave/time 10 2000 20000 f_lang[1] f_lang[2] f_lang[3]");
  l.cmd("run 20000");
  Fix *avt = l.lmp->modify->fix[l.lmp->modify->find_fix("avt2")];
  const double Ti = avt->compute_vector(0), Tt = avt->compute_vector(1), Tr = avt->compute_vector(2);
  EXPECT_NEAR(Ti, 1.3, 0.03 * 1.3) << "internal temperature";
  EXPECT_NEAR(Tt, 1.3, 0.2 * 1.3) << "translational temperature of the cells";
  EXPECT_NEAR(Tr, 1.3, 0.2 * 1.3) << "rotational temperature of the cells";
}

TEST(FixRBCLangevin, RestartContinuesTheSameTrajectory)
{
  const std::string fix = "fix lang all rbc/langevin 1.0 91 gamma 0.5 internal 4.0\nfix nve all nve\ntimestep 0.005";
  std::vector<double> x_straight, x_restarted;
  {
    Lammps l;
    setup(l, fix, velocities(0.1), "harmonic");
    l.cmd("run 100");
    l.cmd("write_restart " + rbctest::tmpdir() + "/langevin.restart");
    l.cmd("run 100");
    x_straight = l.gather("x");
  }
  {
    Lammps l;
    l.script(std::string(rbctest::nprocs(l.lmp->world) == 2 ? "processors 2 1 1\n" : "") + "read_restart " +
             rbctest::tmpdir() + "/langevin.restart\ncomm_modify cutoff 2.5\npair_style zero 1.0\npair_coeff * *\n"
             "bond_style harmonic\nbond_coeff * 50.0 0.62\n" + fix);
    l.cmd("run 100");
    x_restarted = l.gather("x");
  }
  double worst = 0.0;
  for (size_t k = 0; k < x_straight.size(); k++) worst = std::max(worst, std::fabs(x_straight[k] - x_restarted[k]));
  EXPECT_LT(worst, 1e-9);
}

TEST(FixRBCLangevin, BadInput)
{
  RBC_SERIAL_ONLY();
  const auto v = velocities(0.0);
  struct Case {
    const char *fix, *regex;
  } cases[] = {
      {"fix lang all rbc/langevin 1.0 5 gamma", "too few arguments"},
      {"fix lang all rbc/langevin 1.0 5 friction 0.5", "expected keyword 'gamma'"},
      {"fix lang all rbc/langevin -1.0 5 gamma 0.5", "temperature kBT must be >= 0"},
      {"fix lang all rbc/langevin 1.0 0 gamma 0.5", "seed must be an integer in 1"},
      {"fix lang all rbc/langevin 1.0 5 gamma -0.5", "friction gamma must be >= 0"},
      {"fix lang all rbc/langevin 1.0 5 gamma 0.5 internal nan", "internal friction gamma_int must be a number, got .nan."},
      {"fix lang all rbc/langevin 1.0 5 gamma 0 internal 0", "both zero"},
      {"fix lang all rbc/langevin 1.0 5 gamma 0.5 viscous 2", "Unknown fix rbc/langevin keyword 'viscous'"},
      {"fix lang all rbc/langevin 1e300 5 gamma 1e300", "noise amplitude .* is not finite"},
  };
  for (const auto &c : cases) {
    SCOPED_TRACE(c.fix);
    rbctest::expect_error(
        [&] {
          Lammps l;
          setup(l, c.fix, v);
        },
        c.regex);
  }
  rbctest::expect_error(
      [&] {
        Lammps l;
        setup(l, "fix lang all rbc/langevin 1.0 5 gamma 0.5\nrun_style respa 2 2", v);
        l.cmd("run 0");
      },
      "does not support run_style respa");
}
