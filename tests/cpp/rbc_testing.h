/* ----------------------------------------------------------------------
   USER-RBC test harness: in-process LAMMPS instances for GoogleTest.
   Works against the installed LAMMPS (styles registered at start-up,
   errors checked by death tests) and against in-tree builds (styles
   compiled in, errors checked through LAMMPS exceptions).
------------------------------------------------------------------------- */

#ifndef RBC_TESTING_H
#define RBC_TESTING_H

#include "lammps.h"
#include "lmptype.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <mpi.h>

#include <array>
#include <functional>
#include <string>
#include <vector>

#if RBC_LAMMPS_EXCEPTIONS
#include "exceptions.h"
#endif

namespace rbctest {

int rank(MPI_Comm comm = MPI_COMM_WORLD);
int nprocs(MPI_Comm comm = MPI_COMM_WORLD);

// a LAMMPS instance with every USER-RBC style available
class Lammps {
 public:
  explicit Lammps(MPI_Comm comm = MPI_COMM_WORLD);
  ~Lammps();
  Lammps(const Lammps &) = delete;
  Lammps &operator=(const Lammps &) = delete;

  void cmd(const std::string &line);
  void script(const std::string &text);    // several lines

  // run 0 and read back total potential energy and the virial W_ab = sum r_a f_b
  // (order xx yy zz xy xz yz), both unnormalised
  void evaluate();
  double pe() const { return pe_; }
  std::array<double, 6> virial() const { return virial_; }

  // per-atom 3-vectors ordered by atom ID (IDs must be 1..N), on every rank
  std::vector<double> gather(const char *name);
  void set_position(LAMMPS_NS::tagint id, const double *x);
  LAMMPS_NS::bigint natoms() const;

  LAMMPS_NS::LAMMPS *lmp;
  bool screen_borrowed = false;    // lmp->screen is stderr (errors_to_stderr or RBC_TEST_VERBOSE)

 private:
  double pe_ = 0.0;
  std::array<double, 6> virial_{};
  bool thermo_ready_ = false;
};

// directory for test files, shared by all ranks of MPI_COMM_WORLD
std::string tmpdir();
// write text to tmpdir()/name on rank 0 (then barrier); returns the path
std::string write_file(const std::string &name, const std::string &text);

// central finite-difference force -dE/dx on atom id, component dim,
// fourth-order stencil; energy() must re-evaluate the system
double fd_force(Lammps &l, LAMMPS_NS::tagint id, int dim, double h);

// finite-difference check of the gathered forces f (3 per atom) of atoms first, first + stride, ...
// <= last: every component must satisfy |fd - f| / max(|f|, 1e-3 max|f|) < tol (one EXPECT per
// component, naming the atom); returns the largest relative error
double check_fd_forces(Lammps &l, const std::vector<double> &f, LAMMPS_NS::tagint first, LAMMPS_NS::tagint last,
                       LAMMPS_NS::tagint stride = 1, double tol = 1e-6, double h = 1e-4);

// route LAMMPS screen output to stderr (death tests match stderr)
void errors_to_stderr(bool on);

double relerr(double a, double b, double floor = 1e-300);

// value of an equal-style LAMMPS variable
double variable(Lammps &l, const char *name);

// the faces (i, j, k) of a molecule template: its "Angles" section
std::vector<std::array<int, 3>> template_faces(const std::string &molfile);

// per atom ID (index 0..n, n = x.size()/3): 1 if atom ID > nv lies inside the closed surface of the
// cell of atom IDs 1..nv (winding number of the faces); the cell is unwrapped around the point c and
// every atom taken as its image nearest to c in the cubic periodic box of edge box (the cell radius
// must be below box/2)
std::vector<int> inside_closed_surface(const std::vector<double> &x, int nv,
                                       const std::vector<std::array<int, 3>> &faces, const double *c,
                                       double box);

}    // namespace rbctest

// expect that running body stops LAMMPS with an error whose message matches regex
namespace rbctest {
// xorshift64 (Marsaglia 2003): a reproducible stream of doubles in [0, 1) for test inputs
struct XorShift {
  unsigned long long s = 88172645463325252ULL;
  double operator()()
  {
    s ^= s << 13;
    s ^= s >> 7;
    s ^= s << 17;
    return (double) (s >> 11) * (1.0 / 9007199254740992.0);
  }
};

inline void expect_error(const std::function<void()> &body, const std::string &regex)
{
#if RBC_LAMMPS_EXCEPTIONS
  bool thrown = false;
  try {
    body();
  } catch (LAMMPS_NS::LAMMPSException &e) {
    thrown = true;
    EXPECT_THAT(std::string(e.what()), ::testing::ContainsRegex(regex));
  }
  EXPECT_TRUE(thrown) << "expected a LAMMPS error matching: " << regex;
#else
  EXPECT_DEATH(
      {
        errors_to_stderr(true);
        body();
      },
      regex);
#endif
}
}    // namespace rbctest

// error tests run on one rank only (death tests cannot fork an MPI job)
#define RBC_SERIAL_ONLY()                                                               \
  if (rbctest::nprocs() > 1) GTEST_SKIP() << "error cases are checked on 1 rank"

#endif
