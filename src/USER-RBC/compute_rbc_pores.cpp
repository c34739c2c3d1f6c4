/* ----------------------------------------------------------------------
   USER-RBC package for LAMMPS: erythrocyte membranes and suspensions.
   This software is distributed under the GNU General Public License.

   Compute rbc/pores: the chord (pore-size) analysis of
   python/userrbc/gel/pores.py (pore_chords, summarise) in the run:
   nslices xy slices at constant z, in each nlines lines along x and
   nlines along y at golden-ratio-offset positions; the chords are the
   arcs of the periodic lines outside every cell (exact crossings with
   the faces, geometry.line_crossings) and outside the contact gaps (the
   sum of the distances to the two nearest different cells below gap,
   from face samples at spacing <= gap_spacing, the chords classified at
   points gap_resolution apart; a circular line cut by gaps has its first
   and last pieces merged).  Lines that meet no cell (nor a gap) are
   counted apart (spanning).

   Parallel: the cell meshes are gathered on every rank (RBCGel::Mesh),
   the lines dealt out in slice order over the ranks (each rank samples
   only the faces near its slices), and the chords gathered and reduced
   in line order, so any number of ranks gives the same numbers.
------------------------------------------------------------------------- */

#include "compute_rbc_pores.h"

#include "comm.h"
#include "domain.h"
#include "error.h"
#include "memory.h"
#include "update.h"

#include "rbc_args.h"
#include "rbc_cells.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>

using namespace LAMMPS_NS;

static const char *STYLE = "Compute rbc/pores";
// the line offsets of pores._OFF: tiny irrational fractions of a spacing off the half-way positions
static const double OFF0 = 0.5 + 1e-4 * (std::sqrt(5.0) - 1.0) / 2.0;
static const double OFF1 = 0.5 + 1e-4 * (std::sqrt(2.0) - 1.0);

ComputeRBCPores::ComputeRBCPores(LAMMPS *_lmp, int narg, char **arg) :
    Compute(_lmp, narg, arg), cells(nullptr), nslices(10), nlines(100), nbins(0), gap_spacing(0.1),
    gap_resolution(0.05), hmax(0.0), checked(0), computed_step(-1), mem(0.0)
{
  // the Python default: contact.gap_distance() = (26/7)^(1/6) sigma, sigma = 0.6 um
  gap = std::pow(26.0 / 7.0, 1.0 / 6.0) * 0.6;
  int iarg = 3;
  auto need = [&](int n, const char *what) {
    if (iarg + n >= narg) error->all(FLERR, "{}: '{}' needs {}", STYLE, arg[iarg], what);
  };
  while (iarg < narg) {
    if (strcmp(arg[iarg], "nslices") == 0) {
      need(1, "a value (number of xy slices)");
      nslices = (int) RBCArgs::integer(FLERR, lmp, STYLE, "nslices", arg[iarg + 1], 1, 100000);
      iarg += 2;
    } else if (strcmp(arg[iarg], "nlines") == 0) {
      need(1, "a value (lines per direction and slice)");
      nlines = (int) RBCArgs::integer(FLERR, lmp, STYLE, "nlines", arg[iarg + 1], 1, 100000);
      iarg += 2;
    } else if (strcmp(arg[iarg], "gap") == 0) {
      need(1, "a distance (0 = no contact gaps) or 'sigma <sigma>'");
      if (strcmp(arg[iarg + 1], "sigma") == 0) {
        need(2, "'sigma <sigma>'");
        const double sigma = RBCArgs::number(FLERR, lmp, STYLE, "gap sigma", arg[iarg + 2], RBCArgs::positive());
        gap = std::pow(26.0 / 7.0, 1.0 / 6.0) * sigma;
        iarg += 3;
      } else {
        gap = RBCArgs::number(FLERR, lmp, STYLE, "gap", arg[iarg + 1], RBCArgs::nonneg());
        iarg += 2;
      }
    } else if (strcmp(arg[iarg], "gap_spacing") == 0) {
      need(1, "a value");
      gap_spacing = RBCArgs::number(FLERR, lmp, STYLE, "gap_spacing", arg[iarg + 1], RBCArgs::positive());
      iarg += 2;
    } else if (strcmp(arg[iarg], "gap_resolution") == 0) {
      need(1, "a value");
      gap_resolution = RBCArgs::number(FLERR, lmp, STYLE, "gap_resolution", arg[iarg + 1], RBCArgs::positive());
      iarg += 2;
    } else if (strcmp(arg[iarg], "bins") == 0) {
      need(1, "a value (histogram bins)");
      nbins = (int) RBCArgs::integer(FLERR, lmp, STYLE, "bins", arg[iarg + 1], 1, 1000000);
      iarg += 2;
    } else if (strcmp(arg[iarg], "hmax") == 0) {
      need(1, "a value (upper end of the histogram)");
      hmax = RBCArgs::number(FLERR, lmp, STYLE, "hmax", arg[iarg + 1], RBCArgs::positive());
      iarg += 2;
    } else {
      error->all(FLERR,
                 "Unknown compute rbc/pores keyword '{}' (nslices, nlines, gap, gap_spacing, gap_resolution, bins, "
                 "hmax)",
                 arg[iarg]);
    }
  }
  if ((double) nslices * nlines * 2.0 > 1e8)
    error->all(FLERR, "{}: {} slices x {} lines x 2 directions is too many lines", STYLE, nslices, nlines);
  if (gap > 0.0 && gap_spacing > gap)
    error->all(FLERR, "{}: gap_spacing {} is larger than the gap distance {}: the distances to the membranes would "
               "be off by more than the gap", STYLE, gap_spacing, gap);
  // the histogram: bins of 0.25 up to the largest box edge unless given (a chord is at most a box edge)
  if (!domain->box_exist) error->all(FLERR, "{} needs a simulation box", STYLE);
  const double lmax = std::max(domain->xprd, std::max(domain->yprd, domain->zprd));
  if (hmax <= 0.0) hmax = 0.25 * std::ceil(lmax / 0.25);
  if (nbins == 0) nbins = std::max(1, (int) std::lround(hmax / 0.25));
  array_flag = 1;
  size_array_rows = nbins;
  size_array_cols = NCOLS;
  extarray = 0;
  vector_flag = 1;
  size_vector = NVEC;
  extvector = 0;
  vector = new double[size_vector];
  for (int i = 0; i < size_vector; i++) vector[i] = 0.0;
  memory->create(array, nbins, NCOLS, "rbc/pores:array");
  for (int b = 0; b < nbins; b++) array[b][0] = array[b][1] = array[b][2] = 0.0;
  cells = new RBCCells(lmp, STYLE, groupbit);
}

ComputeRBCPores::~ComputeRBCPores()
{
  delete cells;
  delete[] vector;
  memory->destroy(array);
}

void ComputeRBCPores::init()
{
  if (domain->triclinic) error->all(FLERR, "{} needs an orthogonal box", STYLE);
  if (domain->dimension != 3) error->all(FLERR, "{} needs a 3d system", STYLE);
  if (!domain->xperiodic || !domain->yperiodic || !domain->zperiodic)
    error->all(FLERR, "{} needs a box periodic along x, y and z (the lines are periodic)", STYLE);
  cells->init();
  checked = 0;
  computed_step = -1;
  if (comm->me == 0)
    utils::logmesg(lmp,
                   "{}: {} slices x {} lines x 2 directions, contact gaps {}, histogram {} bins up to {}\n", STYLE,
                   nslices, nlines,
                   gap > 0.0 ? fmt::format("below {:.6g} (samples at <= {}, points {} apart)", gap, gap_spacing,
                                           gap_resolution)
                             : std::string("off"),
                   nbins, hmax);
}

/* ---------------------------------------------------------------------- */

void ComputeRBCPores::evaluate()
{
  if (computed_step == update->ntimestep) return;
  bool faces_too = false;
  if (!checked) {
    cells->check_surfaces();
    checked = 1;
    faces_too = true;
  }
  RBCGel::gather_mesh(lmp, cells, groupbit, STYLE, mesh, faces_too);
  const double L[3] = {domain->xprd, domain->yprd, domain->zprd};
  const int nc = mesh.ncells();
  const int me = comm->me, nprocs = comm->nprocs;
  const int nper = nslices * nlines;
  // the lines dealt out in slice order (slice, direction, line), a contiguous range per rank: a rank
  // needs the face samples near its own slices only
  const bigint total_lines = 2 * (bigint) nper;
  const bigint mylo = total_lines * me / nprocs, myhi = total_lines * (me + 1) / nprocs;
  auto ordinal = [&](int d, int line) -> bigint {
    const int slice = d == 0 ? line % nslices : line / nlines;
    const int pos = d == 0 ? line / nslices : line % nlines;
    return ((bigint) slice * 2 + d) * nlines + pos;
  };
  const double dz = L[2] / nslices;
  std::vector<double> zmine;
  for (int k = 0; k < nslices; k++) {
    const bigint a = (bigint) k * 2 * nlines, b = a + 2 * (bigint) nlines;
    if (a < myhi && b > mylo) zmine.push_back(OFF1 * dz + k * (nslices > 1 ? dz : 1.0));
  }
  std::unique_ptr<RBCGel::ContactGaps> gaps;
  if (gap > 0.0 && nc > 1 && !zmine.empty())
    gaps.reset(new RBCGel::ContactGaps(mesh, L, gap, gap_spacing, &zmine));

  // this rank's chords (global line, length, spanning) and per-line gap records (global line, gap
  // length, chords entirely in gaps, chords cut by gaps)
  std::vector<double> crec, lrec;
  int bad = 0;
  for (int d = 0; d < 2; d++) {
    const double dl = L[d == 0 ? 1 : 0] / nlines;
    // lines along x: u = y (nlines), v = z (slices); along y: u = z (slices), v = x (nlines)
    const RBCGel::LineGrid g = d == 0 ? RBCGel::LineGrid(0, OFF0 * dl, dl, nlines, OFF1 * dz, dz, nslices)
                                      : RBCGel::LineGrid(1, OFF1 * dz, dz, nslices, OFF0 * dl, dl, nlines);
    std::vector<char> want(g.n(), 0);
    for (int l = 0; l < g.n(); l++) {
      const bigint o = ordinal(d, l);
      want[l] = o >= mylo && o < myhi;
    }
    std::vector<RBCGel::Crossing> cr;
    RBCGel::line_crossings(mesh, L, g, &want, cr);
    std::vector<RBCGel::Chord> ch;
    bad += RBCGel::chords(cr, g.n(), L[d], &want, ch);
    // chords are in line order; split each at the contact gaps (pores.split_at_gaps)
    size_t c0 = 0;
    while (c0 < ch.size()) {
      const int line = ch[c0].line;
      size_t c1 = c0;
      while (c1 < ch.size() && ch[c1].line == line) c1++;
      const double gl = (double) (d * nper + line);
      const double pos = d == 0 ? g.u(line) : g.v(line), zz = d == 0 ? g.v(line) : g.u(line);
      double glen_line = 0.0;
      int ngap = 0, ncut = 0;
      for (size_t c = c0; c < c1; c++) {
        const RBCGel::Chord &k = ch[c];
        if (!gaps) {
          crec.insert(crec.end(), {gl, k.length, k.spanning ? 1.0 : 0.0});
          continue;
        }
        const long m = std::max(1L, (long) std::ceil(k.length / gap_resolution));
        const double h = k.length / m;
        double glen = 0.0;
        std::vector<double> s0, s1;    // the pieces outside the gaps: [start + jb h, start + (je + 1) h]
        bool prev_gap = true;
        double p[3];
        p[1 - d] = pos;
        p[2] = zz;
        long jb = 0;
        long same = -1;    // the next 'same' points are classified as the last one computed
        bool in = false;
        RBCGel::ContactGaps::Near near;
        long jlast = 0;
        for (long j = 0; j < m; j++) {
          if (same > 0) {
            same--;
          } else {
            p[d] = k.start + (j + 0.5) * h;
            same = gaps->empty() ? m : gaps->classify(p, h, in, near, (j - jlast) * h);
            jlast = j;
          }
          if (in) glen += h;
          if (!in && prev_gap) jb = j;
          if (!in && j == m - 1) {
            s0.push_back(k.start + jb * h);
            s1.push_back(k.start + (j + 1) * h);
          } else if (in && !prev_gap) {
            s0.push_back(k.start + jb * h);
            s1.push_back(k.start + j * h);
          }
          prev_gap = in;
        }
        std::vector<double> le(s0.size());
        for (size_t q = 0; q < s0.size(); q++) le[q] = s1[q] - s0[q];
        const double tol = 1e-9 * std::max(1.0, k.length);
        if (glen >= k.length - tol) ngap++;
        else if (glen > 0.0) ncut++;
        glen_line += glen;
        // a circle cut by gaps: its piece at the start of the line and its piece at the end are one
        size_t first = 0;
        if (k.spanning && le.size() > 1 && glen > 0.0) {
          auto isclose = [](double a, double b) { return std::fabs(a - b) <= 1e-8 + 1e-5 * std::fabs(b); };
          if (isclose(s0.front(), k.start) && isclose(s1.back(), k.start + k.length)) {
            le.back() += le.front();
            first = 1;
          }
        }
        const bool span = k.spanning && !(glen > 0.0);
        for (size_t q = first; q < le.size(); q++) crec.insert(crec.end(), {gl, le[q], span ? 1.0 : 0.0});
      }
      if (glen_line > 0.0 || ngap || ncut) lrec.insert(lrec.end(), {gl, glen_line, (double) ngap, (double) ncut});
      c0 = c1;
    }
  }

  // gather and reduce in line order (the same sums on any number of ranks)
  const std::vector<double> call = RBCGel::allgather(lmp, crec), lall = RBCGel::allgather(lmp, lrec);
  int badall = 0;
  MPI_Allreduce(&bad, &badall, 1, MPI_INT, MPI_SUM, world);
  const size_t nch = call.size() / 3, nlr = lall.size() / 4;
  std::vector<size_t> order(nch);
  for (size_t i = 0; i < nch; i++) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return call[3 * a] < call[3 * b]; });
  std::vector<size_t> lorder(nlr);
  for (size_t i = 0; i < nlr; i++) lorder[i] = i;
  std::stable_sort(lorder.begin(), lorder.end(), [&](size_t a, size_t b) { return lall[4 * a] < lall[4 * b]; });

  double sum = 0.0, sumx = 0.0, sumy = 0.0, sumall = 0.0, void_len = 0.0;
  long n = 0, nx = 0, ny = 0, nspan = 0;
  for (size_t r = 0; r < nch; r++) {
    const double *c = &call[3 * order[r]];
    const bool alongx = c[0] < nper;
    void_len += c[1];
    sumall += c[1];
    if (c[2] != 0.0) {
      nspan++;
      continue;
    }
    n++;
    sum += c[1];
    if (alongx) {
      nx++;
      sumx += c[1];
    } else {
      ny++;
      sumy += c[1];
    }
  }
  const double mean = n ? sum / n : 0.0;
  double var = 0.0;
  // histogram (numpy.histogram with edges i hmax/nbins; the last bin includes its upper edge)
  const double w = hmax / nbins;
  std::vector<double> cnt(nbins, 0.0);
  long nout = 0, nin = 0;
  for (size_t r = 0; r < nch; r++) {
    const double *c = &call[3 * order[r]];
    if (c[2] != 0.0) continue;
    var += (c[1] - mean) * (c[1] - mean);
    const double l = c[1];
    if (!(l >= 0.0) || l > nbins * w) {
      nout++;
      continue;
    }
    int b = std::min((int) (l / w), nbins - 1);
    while (b > 0 && l < b * w) b--;
    while (b < nbins - 1 && l >= (b + 1) * w) b++;
    cnt[b] += 1.0;
    nin++;
  }
  double glen = 0.0, ngap = 0.0, ncut = 0.0;
  for (size_t r = 0; r < nlr; r++) {
    const double *c = &lall[4 * lorder[r]];
    glen += c[1];
    ngap += c[2];
    ncut += c[3];
  }
  const double nl = 2.0 * nper;
  const double total = (double) nper * L[0] + (double) nper * L[1];
  vector[0] = mean;
  vector[1] = (double) n;
  vector[2] = (double) nspan;
  vector[3] = nl;
  vector[4] = void_len;
  vector[5] = void_len / std::max(1L, n);
  vector[6] = nspan / nl;
  vector[7] = void_len / total;
  vector[8] = glen / total;
  vector[9] = ngap;
  vector[10] = ncut;
  vector[11] = nx ? sumx / nx : 0.0;
  vector[12] = ny ? sumy / ny : 0.0;
  vector[13] = nch ? sumall / nch : 0.0;
  vector[14] = n ? std::sqrt(var / n) : 0.0;
  vector[15] = badall;
  vector[16] = gap;
  vector[17] = (double) nout;
  for (int b = 0; b < nbins; b++) {
    const double lo = b * w, hi = (b + 1) * w;
    array[b][0] = 0.5 * (lo + hi);
    array[b][1] = nin ? cnt[b] / (nin * (hi - lo)) : 0.0;
    array[b][2] = cnt[b];
  }
  mem = (double) mesh.x.capacity() * sizeof(double) + (double) mesh.face.capacity() * 3 * sizeof(int) +
      (gaps ? gaps->memory() : 0.0);
  computed_step = update->ntimestep;
}

void ComputeRBCPores::compute_vector()
{
  invoked_vector = update->ntimestep;
  evaluate();
}

void ComputeRBCPores::compute_array()
{
  invoked_array = update->ntimestep;
  evaluate();
}

double ComputeRBCPores::memory_usage()
{
  return mem + (double) nbins * NCOLS * sizeof(double);
}
