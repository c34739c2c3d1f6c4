/* -*- c++ -*- ----------------------------------------------------------
   USER-RBC package for LAMMPS: erythrocyte membranes and suspensions.
   Argument checking shared by every USER-RBC style: a numeric argument is
   parsed, checked to be a number, finite (1e400 overflows to inf) and in
   its range; otherwise the run stops with a message that names the style,
   the argument and the value given, e.g.

     Bond wlc/pow: persistence length p must be a finite number, got '1e400'
     Fix rbc/sediment: viscosity eta must be > 0, got 0

   Arguments are parsed identically on every rank, so the errors are
   collective (Error::all).

   Also the runtime guard every USER-RBC pair style calls after its force
   loop (forces_finite): a non-finite force stops the run naming the
   style, the step and the atom.
------------------------------------------------------------------------- */

#ifndef LMP_RBC_ARGS_H
#define LMP_RBC_ARGS_H

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "lammps.h"
#include "update.h"
#include "lmptype.h"
#include "utils.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>

namespace LAMMPS_NS {
namespace RBCArgs {

  // an interval of admissible values; an infinite bound means none
  struct Range {
    double lo, hi;
    bool lo_open, hi_open;
  };

  inline Range any() { return {-HUGE_VAL, HUGE_VAL, true, true}; }
  inline Range positive() { return {0.0, HUGE_VAL, true, true}; }    // > 0
  inline Range nonneg() { return {0.0, HUGE_VAL, false, true}; }     // >= 0
  inline Range interval(double lo, double hi, bool lo_open, bool hi_open) { return {lo, hi, lo_open, hi_open}; }

  inline bool contains(const Range &r, double v)
  {
    if (std::isfinite(r.lo) && (r.lo_open ? !(v > r.lo) : !(v >= r.lo))) return false;
    if (std::isfinite(r.hi) && (r.hi_open ? !(v < r.hi) : !(v <= r.hi))) return false;
    return true;
  }

  // "> 0", ">= 0", "< 1", "in (0, 1]"
  inline std::string describe(const Range &r)
  {
    auto num = [](double x) {
      std::string s = std::to_string(x);    // fixed notation; trim trailing zeros
      if (s.find('.') != std::string::npos) {
        s.erase(s.find_last_not_of('0') + 1);
        if (s.back() == '.') s.pop_back();
      }
      if (s == "-0") s = "0";
      return s;
    };
    const bool hasl = std::isfinite(r.lo), hash = std::isfinite(r.hi);
    if (hasl && hash)
      return std::string("in ") + (r.lo_open ? "(" : "[") + num(r.lo) + ", " + num(r.hi) + (r.hi_open ? ")" : "]");
    if (hasl) return std::string(r.lo_open ? "> " : ">= ") + num(r.lo);
    if (hash) return std::string(r.hi_open ? "< " : "<= ") + num(r.hi);
    return "finite";
  }

  // a floating-point argument of 'style' (e.g. "Bond wlc/pow") named 'name', given as 'text'
  inline double number(const char *file, int line, LAMMPS *lmp, const std::string &style, const std::string &name,
                       const char *text, const Range &r = any())
  {
    const std::string s = text ? text : "";
    if (!utils::is_double(s))
      lmp->error->all(file, line, "{}: {} must be a number, got '{}'", style, name, s);
    const double v = std::strtod(s.c_str(), nullptr);
    if (!std::isfinite(v))
      lmp->error->all(file, line, "{}: {} must be a finite number, got '{}' (it overflows to {})", style, name, s, v);
    if (!contains(r, v))
      lmp->error->all(file, line, "{}: {} must {} {}, got {}", style, name,
                      (std::isfinite(r.lo) && std::isfinite(r.hi)) ? "lie" : "be", describe(r), v);
    return v;
  }

  // an integer argument in [lo, hi] (hi = MAXSMALLINT: no upper bound but int's)
  inline bigint integer(const char *file, int line, LAMMPS *lmp, const std::string &style, const std::string &name,
                        const char *text, bigint lo, bigint hi)
  {
    const std::string s = text ? text : "";
    // no upper bound but the type's: "an integer >= lo"
    const std::string range = (hi == MAXSMALLINT) ? fmt::format("an integer >= {}", lo)
                                                                          : fmt::format("an integer in {}..{}", lo, hi);
    if (!utils::is_integer(s)) lmp->error->all(file, line, "{}: {} must be {}, got '{}'", style, name, range, s);
    errno = 0;
    const long long v = std::strtoll(s.c_str(), nullptr, 10);
    if (errno == ERANGE || v > hi)
      lmp->error->all(file, line, "{}: {} must be an integer in {}..{}, got {}", style, name, lo, hi, s);
    if (v < lo) lmp->error->all(file, line, "{}: {} must be {}, got {}", style, name, range, s);
    return (bigint) v;
  }

  // a value computed from the arguments (e.g. a ratio or a derived modulus) must be finite
  inline void finite(const char *file, int line, LAMMPS *lmp, const std::string &style, const std::string &what,
                     double v)
  {
    if (!std::isfinite(v))
      lmp->error->all(file, line, "{}: {} is not finite ({}): check the coefficients", style, what, v);
  }

  // a pair cutoff (at init_one, when the box exists) must be smaller than the largest box edge: a larger
  // one breaks LAMMPS's neighbour binning ("Cannot use neighbor bins - box size << cutoff", which does not
  // name the style) and spans several periodic images
  inline void cutoff_fits_box(const char *file, int line, LAMMPS *lmp, const std::string &style, int i, int j,
                              double cut)
  {
    const Domain *d = lmp->domain;
    const double lmax = std::max(d->xprd, std::max(d->yprd, d->dimension == 3 ? d->zprd : 0.0));
    if (cut > lmax)
      lmp->error->all(file, line,
                      "{}: cutoff {} of type pair {} {} exceeds the box ({} x {} x {}): neighbour binning fails and "
                      "the cutoff spans several periodic images; use a cutoff smaller than the box",
                      style, cut, i, j, d->xprd, d->yprd, d->zprd);
  }

  // runtime guard, called by a pair style at the end of its compute(): a non-finite force on an owned atom
  // (or, with newton on, on a ghost, before reverse communication adds it to its owner) stops the run with
  // the style, the step and the atom.  Pair styles run first in a step, so the force array holds this
  // style's forces (and those of earlier, already checked sub-styles of a hybrid) only.  One pass sums all
  // components (NaN and inf propagate); only when the sum is not finite are the atoms searched.  Cost: about
  // 1 ns per owned and ghost atom (measured 0.9-1.0 ns on the development machine) per style, against
  // 1.3 us per particle for a whole step of the suspension deck.  Not collective: Error::one on the rank that holds the atom.
  inline void forces_finite(const char *file, int line, LAMMPS *lmp, const std::string &style)
  {
    Atom *atom = lmp->atom;
    double **f = atom->f;
    const int n = atom->nlocal + (lmp->force->newton_pair ? atom->nghost : 0);
    double s = 0.0;
    for (int i = 0; i < n; i++) s += f[i][0] + f[i][1] + f[i][2];
    if (std::isfinite(s)) return;
    int i = 0;
    while (i < n && std::isfinite(f[i][0]) && std::isfinite(f[i][1]) && std::isfinite(f[i][2])) i++;
    if (i == n) return;    // a finite sum overflowed: every force is finite
    // the cause: an atom (owned or ghost) with a non-finite position or velocity, if there is one
    double **x = atom->x, **v = atom->v;
    const int nall = atom->nlocal + atom->nghost;
    const int nv = lmp->comm->ghost_velocity ? nall : atom->nlocal;    // ghost velocities only if communicated
    std::string why;
    for (int k = 0; k < nall && why.empty(); k++) {
      if (!std::isfinite(x[k][0] + x[k][1] + x[k][2]))
        why = fmt::format(": atom {} has a non-finite position ({} {} {}), i.e. it went bad at an earlier step; "
                          "check that every coefficient is finite and in range, and the time step",
                          atom->tag[k], x[k][0], x[k][1], x[k][2]);
      else if (v && k < nv && !std::isfinite(v[k][0] + v[k][1] + v[k][2]))
        why = fmt::format(": atom {} has a non-finite velocity ({} {} {}); check the velocity commands and "
                          "variables, every coefficient, and the time step",
                          atom->tag[k], v[k][0], v[k][1], v[k][2]);
    }
    if (why.empty())
      why = fmt::format(" (position {} {} {}): check this style's coefficients, atoms on top of each other, and the "
                        "time step",
                        x[i][0], x[i][1], x[i][2]);
    lmp->error->one(file, line, "{}: non-finite force ({} {} {}) on atom {} at step {}{}", style, f[i][0], f[i][1],
                    f[i][2], atom->tag[i], lmp->update->ntimestep, why);
  }

}    // namespace RBCArgs
}    // namespace LAMMPS_NS

#endif
