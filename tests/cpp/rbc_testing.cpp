/* USER-RBC test harness (see rbc_testing.h) */

#include "rbc_testing.h"

#include "atom.h"
#include "domain.h"
#include "input.h"
#include "library.h"
#include "update.h"

#ifdef RBC_REGISTER_STYLES
#include "rbc_registry.h"
#endif

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <sys/stat.h>
#include <unistd.h>

using namespace LAMMPS_NS;

namespace {
bool screen_to_stderr = false;
}

namespace rbctest {

int rank(MPI_Comm comm)
{
  int r;
  MPI_Comm_rank(comm, &r);
  return r;
}

int nprocs(MPI_Comm comm)
{
  int n;
  MPI_Comm_size(comm, &n);
  return n;
}

void errors_to_stderr(bool on)
{
  screen_to_stderr = on;
}

Lammps::Lammps(MPI_Comm comm)
{
  const char *argv[] = {"rbctest", "-log", "none", "-echo", "none", "-screen", "none", "-nocite", nullptr};
  lmp = new LAMMPS(8, (char **) argv, comm);
  // RBC_TEST_VERBOSE=1 in the environment: LAMMPS's screen output (and its ERROR lines) to stderr
  screen_borrowed = screen_to_stderr || std::getenv("RBC_TEST_VERBOSE") != nullptr;
  if (screen_borrowed) lmp->screen = stderr;
#ifdef RBC_REGISTER_STYLES
  RBC::register_styles(lmp);
#endif
}

Lammps::~Lammps()
{
  if (screen_borrowed) lmp->screen = nullptr;
  delete lmp;
}

void Lammps::cmd(const std::string &line)
{
  lmp->input->one(line);
}

void Lammps::script(const std::string &text)
{
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    auto p = line.find_first_not_of(" \t");
    if (p == std::string::npos || line[p] == '#') continue;
    lmp->input->one(line);
  }
}

void Lammps::evaluate()
{
  if (!thermo_ready_) {
    cmd("compute rbc_test_vir all pressure NULL virial");
    thermo_ready_ = true;
  }
  cmd("thermo_style custom step pe c_rbc_test_vir[1] c_rbc_test_vir[2] c_rbc_test_vir[3] "
      "c_rbc_test_vir[4] c_rbc_test_vir[5] c_rbc_test_vir[6]");
  cmd("thermo_modify norm no");
  cmd("run 0 post no");
  pe_ = lammps_get_thermo(lmp, (char *) "pe");
  auto *p = (double *) lammps_extract_compute(lmp, (char *) "rbc_test_vir", LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR);
  const double vol = lmp->domain->xprd * lmp->domain->yprd * lmp->domain->zprd;
  for (int k = 0; k < 6; k++) virial_[k] = p[k] * vol;
}

bigint Lammps::natoms() const
{
  return lmp->atom->natoms;
}

std::vector<double> Lammps::gather(const char *name)
{
  std::vector<double> out(3 * natoms());
  lammps_gather_atoms(lmp, (char *) name, 1, 3, out.data());
  return out;
}

void Lammps::set_position(tagint id, const double *x)
{
  char buf[256];
  snprintf(buf, sizeof(buf), "set atom %lld x %.17g y %.17g z %.17g", (long long) id, x[0], x[1], x[2]);
  cmd(buf);
}

std::string tmpdir()
{
  static std::string dir;
  if (dir.empty()) {
    long pid = (rank() == 0) ? (long) getpid() : 0;
    MPI_Bcast(&pid, 1, MPI_LONG, 0, MPI_COMM_WORLD);
    dir = "rbc_test_tmp." + std::to_string(pid);
    if (rank() == 0) mkdir(dir.c_str(), 0755);
    MPI_Barrier(MPI_COMM_WORLD);
  }
  return dir;
}

std::string write_file(const std::string &name, const std::string &text)
{
  const std::string path = tmpdir() + "/" + name;
  MPI_Barrier(MPI_COMM_WORLD);    // nobody may still be reading an earlier version of the file
  if (rank() == 0) {
    std::ofstream out(path);
    out << text;
  }
  MPI_Barrier(MPI_COMM_WORLD);
  return path;
}

double fd_force(Lammps &l, tagint id, int dim, double h)
{
  auto x = l.gather("x");
  double x0[3] = {x[3 * (id - 1)], x[3 * (id - 1) + 1], x[3 * (id - 1) + 2]};
  auto energy_at = [&](double d) {
    double xx[3] = {x0[0], x0[1], x0[2]};
    xx[dim] += d;
    l.set_position(id, xx);
    l.evaluate();
    return l.pe();
  };
  const double e1p = energy_at(h), e1m = energy_at(-h), e2p = energy_at(2 * h), e2m = energy_at(-2 * h);
  l.set_position(id, x0);
  l.evaluate();
  return -(8.0 * (e1p - e1m) - (e2p - e2m)) / (12.0 * h);
}

double check_fd_forces(Lammps &l, const std::vector<double> &f, tagint first, tagint last, tagint stride,
                       double tol, double h)
{
  double fmax = 0.0;
  for (double v : f) fmax = std::max(fmax, std::fabs(v));
  double worst = 0.0;
  for (tagint id = first; id <= last; id += stride)
    for (int d = 0; d < 3; d++) {
      const double fd = fd_force(l, id, d, h);
      const double an = f[3 * (id - 1) + d];
      const double err = std::fabs(fd - an) / std::max(std::fabs(an), 1e-3 * fmax);
      worst = std::max(worst, err);
      EXPECT_LT(err, tol) << "atom " << id << " dim " << d << " fd " << fd << " analytic " << an;
    }
  return worst;
}

double relerr(double a, double b, double floor)
{
  const double s = std::max(std::max(std::fabs(a), std::fabs(b)), floor);
  return std::fabs(a - b) / s;
}

double variable(Lammps &l, const char *name)
{
  auto *val = (double *) lammps_extract_variable(l.lmp, (char *) name, nullptr);
  const double v = *val;
  lammps_free(val);
  return v;
}

std::vector<std::array<int, 3>> template_faces(const std::string &molfile)
{
  std::vector<std::array<int, 3>> f;
  std::ifstream in(molfile);
  std::string line;
  bool on = false;
  while (std::getline(in, line)) {
    if (line.rfind("Angles", 0) == 0) {
      on = true;
      continue;
    }
    if (on && line.rfind("Dihedrals", 0) == 0) break;
    if (!on) continue;
    std::istringstream s(line);
    int id, t, a, b, c;
    if (s >> id >> t >> a >> b >> c) f.push_back({a, b, c});
  }
  return f;
}

std::vector<int> inside_closed_surface(const std::vector<double> &x, int nv,
                                       const std::vector<std::array<int, 3>> &faces, const double *c,
                                       double box)
{
  const int n = (int) (x.size() / 3);
  auto nearest = [&](int id, double *p) {
    for (int k = 0; k < 3; k++) {
      double d = x[3 * (id - 1) + k] - c[k];
      d -= box * std::round(d / box);
      p[k] = c[k] + d;
    }
  };
  std::vector<double> y(3 * (size_t) nv);
  for (int id = 1; id <= nv; id++) nearest(id, &y[3 * (id - 1)]);
  std::vector<int> in(n + 1, 0);
  for (int id = nv + 1; id <= n; id++) {
    double p[3];
    nearest(id, p);
    // solid angle of each face seen from p (Van Oosterom & Strackee), summed: 4 pi inside, 0 outside
    double omega = 0;
    for (const auto &f : faces) {
      double r[3][3], len[3];
      for (int m = 0; m < 3; m++) {
        for (int k = 0; k < 3; k++) r[m][k] = y[3 * (f[m] - 1) + k] - p[k];
        len[m] = std::sqrt(r[m][0] * r[m][0] + r[m][1] * r[m][1] + r[m][2] * r[m][2]);
      }
      const double trip = r[0][0] * (r[1][1] * r[2][2] - r[1][2] * r[2][1]) -
          r[0][1] * (r[1][0] * r[2][2] - r[1][2] * r[2][0]) + r[0][2] * (r[1][0] * r[2][1] - r[1][1] * r[2][0]);
      auto dot = [&](int a, int b) { return r[a][0] * r[b][0] + r[a][1] * r[b][1] + r[a][2] * r[b][2]; };
      const double den = len[0] * len[1] * len[2] + dot(0, 1) * len[2] + dot(0, 2) * len[1] + dot(1, 2) * len[0];
      omega += 2.0 * std::atan2(trip, den);
    }
    in[id] = (omega / (4.0 * M_PI) > 0.5) ? 1 : 0;
  }
  return in;
}

}    // namespace rbctest
