/* ----------------------------------------------------------------------
   Reliability: a table of malformed commands for twelve USER-RBC
   styles (bond wlc/pow, dihedral rbc/bend, fix rbc/julicher,
   fix rbc/areavolume, compute rbc/cell, compute rbc/pores, pair sdpd/fluid, sdpd/spin,
   rbc/adhesion, rbc/coupling, fix rbc/sediment, fix rbc/bounce): wrong
   argument counts, negative, out-of-range or non-numeric coefficients,
   missing groups and variables, the wrong atom style, missing
   'comm_modify vel yes', missing angle/dihedral styles, unknown keywords.
   Each must stop LAMMPS with its own ERROR text (death test with the
   installed LAMMPS, exception in-tree), never crash.  A control test runs
   every base system with all styles set up correctly, so that the errors
   come from the bad command and not from the base system.
------------------------------------------------------------------------- */

#include "rbc_testing.h"

#include <fstream>
#include <sstream>
#include <string>

using rbctest::Lammps;

namespace {

enum Base { MOL, MOLFF, ATOMIC, SPHERE };

std::string base_script(Base b)
{
  const std::string root = RBC_TEST_SOURCE_DIR;
  switch (b) {
    case MOL:
    case MOLFF: {
      // one rbc_162 cell (molecule 1, type 1) and 60 fluid atoms (type 2), no styles yet
      std::string s = "units lj\natom_style molecular\natom_modify map array\nboundary p p p\n"
                      "region box block 0 10 0 10 0 10\n"
                      "create_box 2 box bond/types 480 angle/types 320 dihedral/types 1 extra/bond/per/atom 7 "
                      "extra/angle/per/atom 4 extra/dihedral/per/atom 7 extra/special/per/atom 41\n"
                      "molecule c " + root + "/potentials/rbc_162.mol\n"
                      "create_atoms 0 single 5 5 5 mol c 1 rotate 0 0 0 1 units box\n"
                      "create_atoms 2 random 60 4711 NULL\nmass * 1.0\n"
                      "group memb type 1\ngroup fluid type 2\nvariable half equal 0.5\n";
      if (b == MOLFF)
        s += "echo none\ninclude " + root + "/potentials/rbc_params.in\n"
             "bond_style wlc/pow\ninclude " + root + "/potentials/rbc_162.coeffs\n"
             "angle_style zero\nangle_coeff *\ndihedral_style rbc/bend\ndihedral_coeff 1 80.0 12.4\n"
             "pair_style zero 2.0\npair_coeff * *\ncomm_modify vel yes cutoff 3.0\n";
      return s;
    }
    case ATOMIC:
      return "units lj\natom_style atomic\natom_modify map array\nregion box block 0 10 0 10 0 10\n"
             "create_box 2 box\ncreate_atoms 1 random 40 11 NULL\ncreate_atoms 2 random 40 12 NULL\n"
             "mass * 1.0\ngroup memb type 1\ngroup fluid type 2\ncomm_modify vel yes\n"
             "pair_style zero 2.0\npair_coeff * *\n";
    case SPHERE:
      return "units lj\natom_style sphere\natom_modify map array\nregion box block 0 6 0 6 0 6\n"
             "create_box 1 box\ncreate_atoms 1 random 100 13 NULL\nset type 1 diameter 0.7\n"
             "set type 1 mass 1.0\ncomm_modify vel yes\n";
  }
  return "";
}

struct Case {
  const char *style;    // the style under test (for the report)
  Base base;
  const char *commands; // the malformed input (after the base system)
  const char *regex;    // the error text it must give
};

// clang-format off
const Case cases[] = {
  // ---- bond_style wlc/pow
  {"bond wlc/pow", MOLFF, "bond_coeff 1 1.0 0.0236 0.56", "Incorrect number of args for bond_style wlc/pow coefficients: got 4, expected 6 or 8"},
  {"bond wlc/pow", MOLFF, "bond_coeff 1 1.0 -0.02 0.56 0.4545 2", "persistence length p must be > 0, got -0.02"},
  {"bond wlc/pow", MOLFF, "bond_coeff 1 -1.0 0.02 0.56 0.4545 2", "Bond wlc/pow: kBT must be > 0, got -1"},
  {"bond wlc/pow", MOLFF, "bond_coeff 1 1.0 0.0236 0.56 1.5 2", "x0 = l0/lm must lie in \\(0, 1\\), got 1.5"},
  {"bond wlc/pow", MOLFF, "bond_coeff 1 1.0 0.0236 abc 0.4545 2", "Bond wlc/pow: rest length l0 must be a number, got 'abc'"},
  {"bond wlc/pow", MOLFF, "bond_coeff 1 1.0 0.0236 0.56 0.4545 2 kq 0.3", "Unknown bond_style wlc/pow keyword 'kq' in bond_coeff"},
  {"bond wlc/pow", MOLFF, "bond_style wlc/pow damping", "Unknown bond_style wlc/pow argument 'damping'"},
  {"bond wlc/pow", MOLFF, "bond_style wlc/pow viscosity 1.0 4.0", "bond_style wlc/pow viscosity needs 4 values \\(kBT gammaT gammaC seed\\), got 2"},
  {"bond wlc/pow", MOLFF, "bond_style wlc/pow viscosity 1.0 6.0 1.0 5", "3\\*gammaC must be >= gammaT"},
  {"bond wlc/pow", MOLFF, "bond_style wlc/pow viscosity 1.0 3.0 1.5 -5", "bond_style wlc/pow viscosity: seed must be an integer >= 1, got -5"},
  {"bond wlc/pow", MOLFF, "comm_modify vel no\nbond_style wlc/pow viscosity 1.0 3.0 1.5 5\ninclude " RBC_TEST_SOURCE_DIR "/potentials/rbc_162.coeffs\nrun 0",
   "bond_style wlc/pow viscosity needs ghost velocities: use 'comm_modify vel yes'"},
  {"bond wlc/pow", MOLFF, "bond_style wlc/pow viscosity", "bond_style wlc/pow viscosity needs 4 values \\(kBT gammaT gammaC seed\\), got 0"},
  // non-finite and derived-overflow coefficients (issue 19)
  {"bond wlc/pow", MOLFF, "bond_coeff 1 1.0 1e400 0.56 0.4545 2", "Bond wlc/pow: persistence length p must be a finite number, got '1e400'"},
  {"bond wlc/pow", MOLFF, "bond_coeff 1 1e400 0.0236 0.56 0.4545 2", "Bond wlc/pow: kBT must be a finite number, got '1e400'"},
  {"bond wlc/pow", MOLFF, "bond_coeff 1 1.0 0.0236 0.56 0.4545 2 kp 1e400", "Bond wlc/pow: kp must be a finite number, got '1e400'"},
  {"bond wlc/pow", MOLFF, "bond_coeff 1 1e300 1e-300 0.56 0.4545 2", "Bond wlc/pow: bond type 1: WLC prefactor kBT/p is not finite"},
  {"bond wlc/pow", MOLFF, "bond_style wlc/pow viscosity 1.0 1e400 1.5 5", "bond_style wlc/pow viscosity: gammaT must be a finite number, got '1e400'"},
  // runtime guards (issue 19): a non-finite position named with its atom and step; the time step suggested
  {"bond wlc/pow", MOLFF, "variable big atom 1e300*1e300\nset atom 5 vx v_big\nfix nve all nve\nneigh_modify delay 0 every 1000 check no\nrun 1 post no",
   "Bond wlc/pow: bond between atoms .* has length .* at step 1: atom 5 has a non-finite position"},
  {"bond wlc/pow", MOLFF, "set atom 5 x 9.9\nrun 0 post no",
   "overstretched at step 0: .*this early in the run, usually a time step too large for the membrane \\(dt = 0.005\\) or overlapping cells"},
  // ---- dihedral_style rbc/bend
  {"dihedral rbc/bend", MOLFF, "dihedral_style rbc/bend 5", "Unknown dihedral_style rbc/bend argument '5'"},
  {"dihedral rbc/bend", MOLFF, "dihedral_coeff 1 80.0", "Incorrect number of args for dihedral_style rbc/bend coefficients: got 2, expected 3"},
  {"dihedral rbc/bend", MOLFF, "dihedral_coeff 1 -1.0 6.9", "bending coefficient kb must be >= 0, got -1"},
  {"dihedral rbc/bend", MOLFF, "dihedral_coeff 1 80.0 200", "theta0 \\(degrees\\) must lie in \\(-180, 180\\], got 200"},
  {"dihedral rbc/bend", MOLFF, "dihedral_coeff 1 eighty 6.9", "Dihedral rbc/bend: bending coefficient kb must be a number, got 'eighty'"},
  {"dihedral rbc/bend", MOLFF, "dihedral_coeff 1 1e400 12.4", "Dihedral rbc/bend: bending coefficient kb must be a finite number, got '1e400'"},
  {"dihedral rbc/bend", MOLFF, "dihedral_coeff 1 80.0 nan", "Dihedral rbc/bend: theta0 \\(degrees\\) must be a number, got 'nan'"},
  // atom order against the faces (issue 19): out of order, on a non-edge, twice on one edge
  {"dihedral rbc/bend", MOLFF, "delete_bonds memb dihedral 1 remove\ncreate_bonds single/dihedral 1 1 5 2 4\nrun 0 post no",
   "Dihedral rbc/bend: dihedral 1 5 2 4 of molecule 1 does not match the faces of edge 2-5: .* i.e. the dihedral 10 5 2 1"},
  {"dihedral rbc/bend", MOLFF, "delete_bonds memb dihedral 1 remove\ncreate_bonds single/dihedral 1 1 3 4 2\nrun 0 post no",
   "Dihedral rbc/bend: dihedral 1 3 4 2 of molecule 1: 3-4 is not an edge of any face"},
  {"dihedral rbc/bend", MOLFF, "create_bonds single/dihedral 1 4 2 1 5\nrun 0 post no",
   "Dihedral rbc/bend: edge 1-2 of molecule 1 has 2 dihedrals"},
  // ---- fix rbc/julicher
  {"fix rbc/julicher", MOLFF, "fix j memb rbc/julicher", "Illegal fix rbc/julicher command: too few arguments"},
  {"fix rbc/julicher", MOLFF, "fix j memb rbc/julicher kappa -1", "bending rigidity kappa must be >= 0, got -1"},
  {"fix rbc/julicher", MOLFF, "fix j memb rbc/julicher kad 10 C0 0.1", "the bending rigidity 'kappa' is required"},
  {"fix rbc/julicher", MOLFF, "fix j memb rbc/julicher kappa 10 kad", "Missing value for fix rbc/julicher keyword 'kad'"},
  {"fix rbc/julicher", MOLFF, "fix j memb rbc/julicher kappa 10 kad -5", "area-difference modulus kad must be >= 0, got -5"},
  {"fix rbc/julicher", MOLFF, "fix j memb rbc/julicher kappa 10 stiff 2", "Unknown fix rbc/julicher keyword 'stiff'"},
  {"fix rbc/julicher", MOLFF, "fix j memb rbc/julicher kappa ten", "Fix rbc/julicher: bending rigidity kappa must be a number, got 'ten'"},
  {"fix rbc/julicher", MOL, "bond_style zero\nbond_coeff *\nangle_style zero\nangle_coeff *\npair_style zero 2.0\npair_coeff * *\nfix j memb rbc/julicher kappa 10\nrun 0",
   "Fix rbc/julicher needs a dihedral style so that LAMMPS lists the cell edges"},
  {"fix rbc/julicher", ATOMIC, "fix j memb rbc/julicher kappa 10\nrun 0", "Fix rbc/julicher requires atoms with molecule IDs"},
  {"fix rbc/julicher", MOLFF, "fix j memb rbc/julicher kappa 1e400", "Fix rbc/julicher: bending rigidity kappa must be a finite number, got '1e400'"},
  {"fix rbc/julicher", MOLFF, "fix j memb rbc/julicher kappa 10 kad 1e400", "Fix rbc/julicher: area-difference modulus kad must be a finite number, got '1e400'"},
  {"fix rbc/julicher", MOLFF, "fix j memb rbc/julicher kappa 10 C0 -1e400", "Fix rbc/julicher: spontaneous curvature C0 must be a finite number, got '-1e400'"},
  {"fix rbc/julicher", MOLFF, "fix j memb rbc/julicher kappa 10 DA0 1e999", "Fix rbc/julicher: DA0 \\(a value or 'initial'\\) must be a finite number, got '1e999'"},
  {"fix rbc/julicher", MOL, "bond_style zero\nbond_coeff *\nangle_style zero\nangle_coeff *\npair_style zero 2.0\npair_coeff * *\ndihedral_style zero\ndihedral_coeff *\nfix j memb rbc/julicher kappa 10\nvariable big atom 1e300*1e300\nset atom 5 vx v_big\nfix nve all nve\nneigh_modify delay 0 every 1000 check no\nrun 1 post no",
   "Fix rbc/julicher: degenerate edge at step 1: dihedral .* \\(atom 5 has a non-finite position"},
  // ---- fix rbc/areavolume
  {"fix rbc/areavolume", MOLFF, "fix av memb rbc/areavolume ka", "Illegal fix rbc/areavolume command: too few arguments"},
  {"fix rbc/areavolume", MOLFF, "fix av memb rbc/areavolume ka -1 kv 5", "Fix rbc/areavolume: ka must be >= 0, got -1"},
  {"fix rbc/areavolume", MOLFF, "fix av memb rbc/areavolume ka 1 area -3", "target area \\(a value or 'initial'\\) must be > 0, got -3"},
  {"fix rbc/areavolume", MOLFF, "fix av memb rbc/areavolume ka 0 kd 0", "at least one of ka, kd, kv must be given and > 0"},
  {"fix rbc/areavolume", MOLFF, "fix av memb rbc/areavolume ka 1 volume", "Missing value for fix rbc/areavolume keyword 'volume'"},
  {"fix rbc/areavolume", MOLFF, "fix av memb rbc/areavolume ka 1 kb 3", "Unknown fix rbc/areavolume keyword 'kb'"},
  {"fix rbc/areavolume", MOLFF, "fix av memb rbc/areavolume ka 1 face_offset -1", "face_offset must be an integer >= 0, got -1"},
  {"fix rbc/areavolume", MOLFF, "fix av memb rbc/areavolume kd 1 faces /no/such/file.faces\nrun 0", "cannot open faces file '/no/such/file.faces'"},
  {"fix rbc/areavolume", MOL, "bond_style zero\nbond_coeff *\npair_style zero 2.0\npair_coeff * *\nfix av memb rbc/areavolume ka 1\nrun 0",
   "Fix rbc/areavolume needs an angle style so that LAMMPS lists the cell faces"},
  {"fix rbc/areavolume", ATOMIC, "fix av memb rbc/areavolume ka 1\nrun 0", "Fix rbc/areavolume requires atoms with molecule IDs"},
  {"fix rbc/areavolume", MOLFF, "fix av memb rbc/areavolume ka 1e400", "Fix rbc/areavolume: ka must be a finite number, got '1e400'"},
  {"fix rbc/areavolume", MOLFF, "fix av memb rbc/areavolume ka 1 kv 1e400", "Fix rbc/areavolume: kv must be a finite number, got '1e400'"},
  {"fix rbc/areavolume", MOLFF, "fix av memb rbc/areavolume ka 1 area 1e400", "Fix rbc/areavolume: target area \\(a value or 'initial'\\) must be a finite number, got '1e400'"},
  {"fix rbc/areavolume", MOLFF, "fix av memb rbc/areavolume ka 1 face_offset 1.5", "Fix rbc/areavolume: face_offset must be an integer >= 0, got '1.5'"},
  {"fix rbc/areavolume", MOLFF, "change_box all x final 0 30 units box\ncreate_atoms 0 single 20 5 5 mol c 2 rotate 0 0 0 1 units box\nset atom 223*384 mol 1\ngroup memb type 1\nfix av memb rbc/areavolume ka 1 kv 1\nrun 0 post no",
   "Fix rbc/areavolume: molecule 1 is 2 separate closed surfaces, not one cell"},
  {"fix rbc/areavolume", MOLFF, "fix av memb rbc/areavolume kd 1 faces " RBC_TEST_SOURCE_DIR "/tests/cpp/data/rbc_162_shifted.faces\nrun 0 post no",
   "Fix rbc/areavolume: faces file '.*rbc_162_shifted.faces' does not match the mesh: face [0-9 ]+ of molecule 1 \\(atoms [0-9 ]+ of the molecule\\) has angle type [0-9]+, which the file gives to atoms [0-9 ]+ \\(a faces file of another template\\?\\)"},
  {"fix rbc/julicher", MOLFF, "create_atoms 0 single 5 5 5 mol c 2 rotate 90 1 0 0 units box\ngroup memb type 1\nfix j memb rbc/julicher kappa 10\nrun 0 post no",
   "Fix rbc/julicher: molecules 1 and 2 overlap at the start"},
  {"fix rbc/areavolume", MOL, "bond_style zero\nbond_coeff *\nangle_style zero\nangle_coeff *\npair_style zero 2.0\npair_coeff * *\nfix av memb rbc/areavolume ka 1 kv 1\nvariable big atom 1e300*1e300\nset atom 5 vx v_big\nfix nve all nve\nneigh_modify delay 0 every 1000 check no\nrun 1 post no",
   "Fix rbc/areavolume: face .* has a non-finite area: atom 5 has a non-finite position"},
  // ---- compute rbc/cell
  {"compute rbc/cell", MOLFF, "compute c memb rbc/cell extra", "unexpected argument 'extra'"},
  {"compute rbc/cell", ATOMIC, "compute c memb rbc/cell\nrun 0", "Compute rbc/cell requires atoms with molecule IDs"},
  {"compute rbc/cell", MOLFF, "group none empty\ncompute c none rbc/cell\nrun 0", "Compute rbc/cell: the group contains no atoms, hence no cells"},
  {"compute rbc/cell", MOLFF, "set atom 1 mol 0\ncompute c memb rbc/cell\nrun 0", "atom 1 is in the group but has molecule ID 0"},
  // set-up consistency (issue 19): two closed surfaces with one molecule ID, cells on top of each other,
  // a faces file of another template
  {"compute rbc/cell", MOLFF, "change_box all x final 0 30 units box\ncreate_atoms 0 single 20 5 5 mol c 2 rotate 0 0 0 1 units box\nset atom 223*384 mol 1\ngroup memb type 1\ncompute c memb rbc/cell\nthermo_style custom step c_c[1]\nrun 0 post no",
   "Compute rbc/cell: molecule 1 is 2 separate closed surfaces, not one cell \\(V - E \\+ F = 324 - 960 \\+ 640 = 4"},
  {"compute rbc/cell", MOLFF, "create_atoms 0 single 5 5 5 mol c 2 rotate 0 0 0 1 units box\ngroup memb type 1\ncompute c memb rbc/cell\nthermo_style custom step c_c[1]\nrun 0 post no",
   "Compute rbc/cell: molecules 1 and 2 overlap at the start: their centres are 0 apart"},
  {"compute rbc/cell", MOLFF, "create_atoms 0 single 5.3 5 5 mol c 2 rotate 30 0 0 1 units box\ngroup memb type 1\ncompute c memb rbc/cell\nthermo_style custom step c_c[1]\nrun 0 post no",
   "Compute rbc/cell: molecules 1 and 2 overlap at the start: their centres are 0.3 apart"},
  {"compute rbc/cell", MOL, "bond_style zero\nbond_coeff *\nangle_style zero\nangle_coeff *\npair_style zero 2.0\npair_coeff * *\ncompute c memb rbc/cell\nthermo_style custom step c_c[1]\nthermo 1\nvariable big atom 1e300*1e300\nset atom 5 vx v_big\nfix nve all nve\nneigh_modify delay 0 every 1000 check no\nrun 1 post no",
   "Compute rbc/cell: molecule 1 has area .* at step 1: atom 5 has a non-finite position"},
  // ---- compute rbc/pores
  {"compute rbc/pores", MOLFF, "compute p memb rbc/pores nlines 0", "Compute rbc/pores: nlines must be an integer in 1..100000, got 0"},
  {"compute rbc/pores", MOLFF, "compute p memb rbc/pores gap -1", "Compute rbc/pores: gap must be >= 0, got -1"},
  {"compute rbc/pores", MOLFF, "compute p memb rbc/pores gap_spacing abc", "Compute rbc/pores: gap_spacing must be a number, got 'abc'"},
  {"compute rbc/pores", MOLFF, "compute p memb rbc/pores bins", "Compute rbc/pores: 'bins' needs a value"},
  {"compute rbc/pores", MOLFF, "compute p memb rbc/pores holes 3", "Unknown compute rbc/pores keyword 'holes'"},
  {"compute rbc/pores", MOLFF, "compute p memb rbc/pores gap 0.2 gap_spacing 0.5", "Compute rbc/pores: gap_spacing 0.5 is larger than the gap distance 0.2"},
  {"compute rbc/pores", MOLFF, "compute p memb rbc/pores gap sigma 0", "Compute rbc/pores: gap sigma must be > 0, got 0"},
  {"compute rbc/pores", ATOMIC, "compute p memb rbc/pores\nrun 0", "Compute rbc/pores requires atoms with molecule IDs"},
  {"compute rbc/pores", MOLFF, "change_box all boundary p p f\ncompute p memb rbc/pores\nrun 0", "Compute rbc/pores needs a box periodic along x, y and z"},
  // ---- pair_style sdpd/fluid
  {"pair sdpd/fluid", MOLFF, "pair_style sdpd/fluid 1.0", "Incorrect number of args for pair_style sdpd/fluid: got 1, expected 2"},
  {"pair sdpd/fluid", MOLFF, "pair_style sdpd/fluid -1.0 5", "Pair style sdpd/fluid: kBT must be >= 0"},
  {"pair sdpd/fluid", MOLFF, "pair_style sdpd/fluid 1.0 0", "seed must be an integer in 1..4294967295, got 0"},
  {"pair sdpd/fluid", MOLFF, "pair_style sdpd/fluid 1.0 5\npair_coeff 2 2 1.0 0.0 1.5 eos 100 3 7", "Incorrect number of args for pair_style sdpd/fluid coefficients: got 9, expected 5 or 10"},
  {"pair sdpd/fluid", MOLFF, "pair_style sdpd/fluid 1.0 5\npair_coeff 2 2 1.0 0.0 1.5 eqs 100 3 7 90", "Unknown pair_coeff keyword 'eqs' for pair_style sdpd/fluid"},
  {"pair sdpd/fluid", MOLFF, "pair_style sdpd/fluid 1.0 5\npair_coeff 2 2 -1.0 0.0 1.5", "shear viscosity eta must be >= 0, got -1"},
  {"pair sdpd/fluid", MOLFF, "pair_style sdpd/fluid 1.0 5\npair_coeff 2 2 1.0 2.0 1.5", "bulk viscosity zeta = 2 exceeds 5/3 eta"},
  {"pair sdpd/fluid", MOLFF, "pair_style sdpd/fluid 1.0 5\npair_coeff 2 2 1.0 0.0 0", "kernel cutoff h must be > 0, got 0"},
  {"pair sdpd/fluid", MOLFF, "pair_style sdpd/fluid 1.0 5\npair_coeff 2 2 1.0 0.0 1.5 eos 100 0 7 90", "eos reference density d0 must be > 0, got 0"},
  {"pair sdpd/fluid", MOLFF, "pair_style sdpd/fluid 1.0 5\npair_coeff 1 2 1.0 0.0 1.5 eos 100 3 7 90", "'eos' sets the equation of state of a type and needs a like pair"},
  {"pair sdpd/fluid", MOLFF, "pair_style sdpd/fluid 1.0 5\npair_coeff 1 1 2.0 0.0 1.5 eos 100 3 7 90\npair_coeff 2 2 2.0 0.0 1.5 eos 100 3 7 90\nrun 0", "Pair sdpd/fluid coefficients for type pair 1 2 are not set \\(no mixing"},
  {"pair sdpd/fluid", MOLFF, "comm_modify vel no\npair_style sdpd/fluid 1.0 5\npair_coeff * * 1.0 0.0 1.5 eos 100 3 7 90\nrun 0",
   "requires ghost atoms to carry velocities: add 'comm_modify vel yes'"},
  {"pair sdpd/fluid", MOLFF, "pair_style sdpd/fluid 1.0 5\npair_coeff 2 2 1.0", "Incorrect number of args for pair_style sdpd/fluid coefficients: got 3, expected 5 or 10"},
  {"pair sdpd/fluid", MOLFF, "pair_style sdpd/fluid 1.0 5\npair_coeff 2 2 1.0 0.0 1.5 eos 100 3 7 1e400", "Pair sdpd/fluid: eos background pressure b \\(p\\(d0\\) = p0 - b >= 0, p0 = 100\\) must be a finite number, got '1e400'"},
  {"pair sdpd/fluid", MOLFF, "pair_style sdpd/fluid 1.0 5\npair_coeff 2 2 1.0 0.0 1.5 eos 100 3 7 150", "Pair sdpd/fluid: eos background pressure b \\(p\\(d0\\) = p0 - b >= 0, p0 = 100\\) must lie in \\[0, 100\\], got 150"},
  {"pair sdpd/fluid", MOLFF, "pair_style sdpd/fluid 1.0 5\npair_coeff 2 2 1.0 0.0 1.5 eos 100 3 7 -5", "eos background pressure b .* must lie in \\[0, 100\\], got -5"},
  {"pair sdpd/fluid", MOLFF, "pair_style sdpd/fluid 1e400 5", "Pair style sdpd/fluid: kBT must be a finite number, got '1e400'"},
  {"pair sdpd/fluid", MOLFF, "pair_style sdpd/fluid 1.0 5\npair_coeff 2 2 1e400 0.0 1.5", "Pair sdpd/fluid: shear viscosity eta must be a finite number, got '1e400'"},
  {"pair sdpd/fluid", MOLFF, "pair_style sdpd/fluid 1.0 5\npair_coeff 2 2 1.0 0.0 1e400", "Pair sdpd/fluid: kernel cutoff h must be a finite number, got '1e400'"},
  {"pair sdpd/fluid", MOLFF, "pair_style sdpd/fluid 1.0 5\npair_coeff 2 2 1.0 0.0 1.5 eos 1e400 3 7 90", "Pair sdpd/fluid: eos p0 must be a finite number, got '1e400'"},
  {"pair sdpd/fluid", MOLFF, "pair_style sdpd/fluid 1.0 5\npair_coeff * * 2.0 0.0 20 eos 100 3 7 90\nrun 0 post no",
   "Pair sdpd/fluid: cutoff 20 of type pair 1 1 exceeds the box \\(10 x 10 x 10\\)"},
  // runtime guard (issue 19): a non-finite force names the style, the atom, the step and the cause
  {"pair sdpd/fluid", MOLFF, "pair_style sdpd/fluid 1.0 5\npair_coeff * * 2.0 0.0 1.5 eos 100 3 7 90\nvariable big atom 1e300*1e300\nset atom 170 vx v_big\nrun 0 post no",
   "Pair sdpd/fluid: non-finite force .* on atom [0-9]+ at step 0: atom 170 has a non-finite velocity \\(inf 0 0\\)"},
  // ---- pair_style sdpd/spin
  {"pair sdpd/spin", MOLFF, "pair_style sdpd/spin 1.0 5\npair_coeff * * 1.0 0.0 1.5 eos 100 3 7 90\nrun 0", "Pair style sdpd/spin requires per-atom omega and torque"},
  {"pair sdpd/spin", SPHERE, "pair_style sdpd/spin 1.0 abc", "Pair style sdpd/spin: seed must be an integer in 1..4294967295, got 'abc'"},
  {"pair sdpd/spin", SPHERE, "pair_style sdpd/spin 1.0 5\npair_coeff 1 1 1.0 0.0 1.5 eos -100 3 7 90", "Pair sdpd/spin: eos p0 must be >= 0, got -100"},
  {"pair sdpd/spin", SPHERE, "pair_style sdpd/spin 1.0 5\npair_coeff 1 1 1.0 0.0 1.5 eos 100 3 0 90", "Pair sdpd/spin: eos exponent alpha must be > 0, got 0"},
  {"pair sdpd/spin", SPHERE, "comm_modify vel no\npair_style sdpd/spin 1.0 5\npair_coeff 1 1 1.0 0.0 1.5 eos 100 3 7 90\nrun 0",
   "Pair style sdpd/spin requires ghost atoms to carry velocities"},
  {"pair sdpd/spin", SPHERE, "pair_style sdpd/spin 1.0 5\npair_coeff 1 1 1.0 0.0 1.5 eos 100 3 7 1e400", "Pair sdpd/spin: eos background pressure b .* must be a finite number, got '1e400'"},
  {"pair sdpd/spin", SPHERE, "pair_style sdpd/spin 1.0 5000000000", "Pair style sdpd/spin: seed must be an integer in 1..4294967295, got 5000000000"},
  // ---- pair_style rbc/adhesion
  {"pair rbc/adhesion", MOLFF, "pair_style rbc/adhesion", "Illegal pair_style rbc/adhesion command: got 0 arguments, expected 1 or 3"},
  {"pair rbc/adhesion", MOLFF, "pair_style rbc/adhesion -1.2", "global cutoff must be > 0, got -1.2"},
  {"pair rbc/adhesion", MOLFF, "pair_style rbc/adhesion 1.2 filter maybe", "filter must be 'yes' or 'no', got 'maybe'"},
  {"pair rbc/adhesion", MOLFF, "pair_style rbc/adhesion 1.2 filtr yes", "Unknown pair_style rbc/adhesion keyword 'filtr'"},
  {"pair rbc/adhesion", MOLFF, "pair_style rbc/adhesion 1.2\npair_coeff 1 1 -2.5 0.6", "epsilon must be >= 0, got -2.5"},
  {"pair rbc/adhesion", MOLFF, "pair_style rbc/adhesion 1.2\npair_coeff 1 1 2.5 0", "sigma must be > 0, got 0"},
  {"pair rbc/adhesion", MOLFF, "pair_style rbc/adhesion 1.2\npair_coeff 1 1 2.5", "Incorrect args for pair coefficients of pair_style rbc/adhesion: got 3, expected 4 or 5"},
  {"pair rbc/adhesion", MOLFF, "pair_style rbc/adhesion 1.2\npair_coeff 1 1 2.5 0.6 wide", "Pair rbc/adhesion: cutoff must be a number, got 'wide'"},
  {"pair rbc/adhesion", MOLFF, "pair_style rbc/adhesion 1.2\npair_coeff 1 1 2.5 0.6 -1", "Pair rbc/adhesion: cutoff must be > 0, got -1"},
  {"pair rbc/adhesion", ATOMIC, "pair_style rbc/adhesion 1.2\npair_coeff * * 2.5 0.6\nrun 0", "Pair style rbc/adhesion requires atoms with molecule IDs"},
  {"pair rbc/adhesion", MOLFF, "pair_style rbc/adhesion 1.2 filter", "got 2 arguments, expected 1 or 3"},
  {"pair rbc/adhesion", MOLFF, "pair_style rbc/adhesion 1e400", "Pair style rbc/adhesion: global cutoff must be a finite number, got '1e400'"},
  {"pair rbc/adhesion", MOLFF, "pair_style rbc/adhesion 1.2\npair_coeff 1 1 1e400 0.6", "Pair rbc/adhesion: epsilon must be a finite number, got '1e400'"},
  {"pair rbc/adhesion", MOLFF, "pair_style rbc/adhesion 1.2\npair_coeff 1 1 2.5 1e400", "Pair rbc/adhesion: sigma must be a finite number, got '1e400'"},
  {"pair rbc/adhesion", MOLFF, "pair_style rbc/adhesion 1e6\npair_coeff 1 1 2.5 0.6\npair_coeff 1 2 2.5 0.6\npair_coeff 2 2 2.5 0.6\nrun 0 post no",
   "Pair rbc/adhesion: cutoff .* of type pair 1 1 exceeds the box \\(10 x 10 x 10\\)"},
  {"pair rbc/adhesion", MOLFF, "create_atoms 1 single 2 2 2\ncreate_atoms 1 single 2 2 2\nset atom 223 mol 2\nset atom 224 mol 3\npair_style rbc/adhesion 1.2\npair_coeff * * 2.5 0.6\nrun 0 post no",
   "Pair rbc/adhesion: non-finite force .* on atom 22[34] at step 0 \\(position 2 2 2\\): check this style's coefficients, atoms on top of each other"},
  // ---- pair_style rbc/coupling
  {"pair rbc/coupling", MOLFF, "pair_style rbc/coupling 1.0", "Illegal pair_style rbc/coupling command: got 1 arguments, expected 2"},
  {"pair rbc/coupling", MOLFF, "pair_style rbc/coupling -1 5", "Pair style rbc/coupling: kBT must be >= 0, got -1"},
  {"pair rbc/coupling", MOLFF, "pair_style rbc/coupling 1.0 0", "Pair style rbc/coupling: seed must be an integer in 1..4294967295, got 0"},
  {"pair rbc/coupling", MOLFF, "pair_style rbc/coupling 1.0 5\npair_coeff 1 2 -3 1.0", "friction gamma must be >= 0, got -3"},
  {"pair rbc/coupling", MOLFF, "pair_style rbc/coupling 1.0 5\npair_coeff 1 2 3 0", "Pair rbc/coupling: cutoff rc must be > 0, got 0"},
  {"pair rbc/coupling", MOLFF, "pair_style rbc/coupling 1.0 5\npair_coeff 1 2 3 1.0 0", "weight exponent k must be > 0, got 0"},
  {"pair rbc/coupling", MOLFF, "pair_style rbc/coupling 1.0 5\npair_coeff 1 2 noslip 1.0 3.0 1.2", "rbc/coupling noslip: got 6, expected 7 or 8"},
  {"pair rbc/coupling", MOLFF, "pair_style rbc/coupling 1.0 5\npair_coeff 1 2 noslip 1.0 -3.0 1.2 1.0", "fluid number density n must be > 0, got -3"},
  {"pair rbc/coupling", MOLFF, "pair_style rbc/coupling 1.0 5\npair_coeff 1 2 noslip 0 3.0 1.2 1.0", "noslip: viscosity eta must be > 0, got 0"},
  {"pair rbc/coupling", MOLFF, "comm_modify vel no\npair_style rbc/coupling 1.0 5\npair_coeff * * 3 1.0\nrun 0", "needs ghost-atom velocities: add 'comm_modify vel yes'"},
  {"pair rbc/coupling", MOLFF, "pair_style rbc/coupling 1.0 5\npair_coeff 1 1 3 1.0\npair_coeff 2 2 3 1.0\nrun 0", "coefficients of type pair 1 2 are not set \\(no mixing\\)"},
  {"pair rbc/coupling", MOLFF, "pair_style rbc/coupling 1.0 5\npair_coeff 1 2 noslip", "Incorrect args for pair coefficients of pair_style rbc/coupling: got 3"},
  {"pair rbc/coupling", MOLFF, "pair_style rbc/coupling 1e400 5", "Pair style rbc/coupling: kBT must be a finite number, got '1e400'"},
  {"pair rbc/coupling", MOLFF, "pair_style rbc/coupling 1.0 5\npair_coeff 1 2 1e400 1.0", "Pair rbc/coupling: friction gamma must be a finite number, got '1e400'"},
  {"pair rbc/coupling", MOLFF, "pair_style rbc/coupling 1.0 5\npair_coeff 1 2 noslip 1e400 3.0 1.2 1.0", "Pair rbc/coupling noslip: viscosity eta must be a finite number, got '1e400'"},
  {"pair rbc/coupling", MOLFF, "pair_style rbc/coupling 1.0 5\npair_coeff 1 2 noslip 1e300 1e-300 1e-300 1.0", "Pair rbc/coupling noslip: the friction gamma derived from eta, n, rho_m, rc, k is not finite"},
  {"pair rbc/coupling", MOLFF, "pair_style rbc/coupling 1.0 5\npair_coeff 1 1 3 1.0\npair_coeff 1 2 3 1e6\npair_coeff 2 2 3 1.0\nrun 0 post no",
   "Pair rbc/coupling: cutoff .* of type pair 1 2 exceeds the box \\(10 x 10 x 10\\)"},
  {"pair rbc/coupling", MOLFF, "pair_style rbc/coupling 1.0 5\npair_coeff * * 3 1.2\nvariable big atom 1e300*1e300\nset atom 5 vz v_big\nrun 0 post no",
   "Pair rbc/coupling: non-finite force .* on atom [0-9]+ at step 0: atom 5 has a non-finite velocity \\(0 0 inf\\)"},
  // ---- fix rbc/sediment
  {"fix rbc/sediment", MOLFF, "fix s memb rbc/sediment 0.05", "Illegal fix rbc/sediment command: too few arguments"},
  {"fix rbc/sediment", MOLFF, "fix s memb rbc/sediment -0.05 fluid fluid", "force F must be > 0"},
  {"fix rbc/sediment", MOLFF, "fix s memb rbc/sediment 0.05 plasma fluid", "expected keyword 'fluid' after the force, got 'plasma'"},
  {"fix rbc/sediment", MOLFF, "fix s memb rbc/sediment 0.05 fluid nosuch", "fluid group 'nosuch' does not exist"},
  {"fix rbc/sediment", MOLFF, "fix s memb rbc/sediment 0.05 fluid memb", "the fluid group 'memb' is the fix group itself"},
  {"fix rbc/sediment", MOLFF, "fix s memb rbc/sediment 0.05 fluid fluid dir 0 0 0", "direction vector must not be zero"},
  {"fix rbc/sediment", MOLFF, "fix s memb rbc/sediment 0.05 fluid fluid dir 0 1", "'dir' needs three components"},
  {"fix rbc/sediment", MOLFF, "fix s memb rbc/sediment 0.05 fluid fluid phi 1.2", "volume fraction phi must lie in \\[0, 1\\), got 1.2"},
  {"fix rbc/sediment", MOLFF, "fix s memb rbc/sediment 0.05 fluid fluid eta 0", "viscosity eta must be > 0, got 0"},
  {"fix rbc/sediment", MOLFF, "fix s memb rbc/sediment 0.05 fluid fluid speed 3", "Unknown fix rbc/sediment keyword 'speed'"},
  {"fix rbc/sediment", MOLFF, "fix s memb rbc/sediment 0.05 fluid fluid phi v_nosuch\nrun 0", "variable 'nosuch' for phi does not exist"},
  {"fix rbc/sediment", MOLFF, "variable ph atom 0.1\nfix s memb rbc/sediment 0.05 fluid fluid phi v_ph\nrun 0", "variable 'ph' for phi must be equal-style"},
  {"fix rbc/sediment", MOLFF, "fix s all rbc/sediment 0.05 fluid fluid\nrun 0", "60 atoms are both in the membrane group 'all' and in the fluid group 'fluid'"},
  {"fix rbc/sediment", MOLFF, "group none empty\nfix s memb rbc/sediment 0.05 fluid none\nrun 0", "fluid group 'none' is empty"},
  {"fix rbc/sediment", MOLFF, "fix s memb rbc/sediment 0.05 fluid", "Illegal fix rbc/sediment command: too few arguments"},
  {"fix rbc/sediment", MOLFF, "fix s memb rbc/sediment 0.05 fluid fluid phi", "'phi' needs a value or v_<name>"},
  {"fix rbc/sediment", MOLFF, "fix s memb rbc/sediment 0.05 fluid fluid eta", "'eta' needs a value"},
  {"fix rbc/sediment", MOLFF, "fix s memb rbc/sediment heavy fluid fluid", "Fix rbc/sediment: force F must be a number, got 'heavy'"},
  {"fix rbc/sediment", MOLFF, "fix s memb rbc/sediment 0.05 fluid fluid eta 1e400", "Fix rbc/sediment: viscosity eta must be a finite number, got '1e400'"},
  {"fix rbc/sediment", MOLFF, "fix s memb rbc/sediment 1e400 fluid fluid", "Fix rbc/sediment: force F must be a finite number, got '1e400'"},
  {"fix rbc/sediment", MOLFF, "fix s memb rbc/sediment 0.05 fluid fluid dir 0 0 1e400", "Fix rbc/sediment: dir component dz must be a finite number, got '1e400'"},
  {"fix rbc/sediment", MOLFF, "fix s memb rbc/sediment 0.05 fluid fluid phi 1e400", "Fix rbc/sediment: volume fraction phi must be a finite number, got '1e400'"},
  {"fix rbc/sediment", MOLFF, "change_box all boundary p p f\nneigh_modify delay 0 every 1 check yes\nfix s memb rbc/sediment 1e6 fluid fluid\nfix nve all nve\nrun 5 post no",
   "Fix rbc/sediment: atoms left the box by step [1-5]: the membrane group 'memb' has [0-9]+ of its 162 atoms"},
  // ---- fix rbc/bounce
  {"fix rbc/bounce", MOLFF, "fix b fluid rbc/bounce", "Illegal fix rbc/bounce command: too few arguments"},
  {"fix rbc/bounce", MOLFF, "fix b fluid rbc/bounce nosuch", "membrane group 'nosuch' does not exist"},
  {"fix rbc/bounce", MOLFF, "fix b fluid rbc/bounce memb mode elastic", "mode must be 'bounceback' or 'specular', got 'elastic'"},
  {"fix rbc/bounce", MOLFF, "fix b fluid rbc/bounce memb binsize -1", "binsize must be > 0, got -1"},
  {"fix rbc/bounce", MOLFF, "fix b fluid rbc/bounce memb impulse", "'impulse' needs a value"},
  {"fix rbc/bounce", MOLFF, "fix b fluid rbc/bounce memb colour red", "Unknown fix rbc/bounce keyword 'colour'"},
  {"fix rbc/bounce", MOL, "pair_style zero 2.0\npair_coeff * *\nbond_style zero\nbond_coeff *\nfix b fluid rbc/bounce memb\nrun 0", "no angle style, so no faces are listed"},
  {"fix rbc/bounce", ATOMIC, "fix b fluid rbc/bounce memb\nrun 0", "the membrane faces are angles: needs an atom style with angles"},
  {"fix rbc/bounce", MOLFF, "fix b fluid rbc/bounce memb binsize 1e400", "Fix rbc/bounce: binsize must be a finite number, got '1e400'"},
  {"fix rbc/bounce", MOLFF, "fix b fluid rbc/bounce memb binsize inf", "Fix rbc/bounce: binsize must be a number, got 'inf'"},
  {"fix rbc/bounce", MOLFF, "fix b all rbc/bounce memb\nrun 0", "162 atoms are both in the fluid group 'all' and in the membrane group 'memb'"},
};
// clang-format on

// set-ups that run but deserve a named warning (issue 19), and their controls (expected = false: the same
// warning must not appear for the right input)
struct Warning {
  const char *style;
  Base base;
  const char *commands;
  const char *regex;
  bool expected;
};

// clang-format off
const Warning warnings[] = {
  {"dihedral rbc/bend", MOL, "bond_style zero\nbond_coeff *\npair_style zero 2.0\npair_coeff * *\ndihedral_style rbc/bend\ndihedral_coeff 1 80.0 12.4\nrun 0 post no",
   "Dihedral rbc/bend: the system has no faces .* so the atom order of its 480 dihedrals cannot be checked", true},
  {"dihedral rbc/bend", MOLFF, "run 0 post no", "Dihedral rbc/bend: the system has no faces", false},
  {"pair sdpd/fluid", ATOMIC, "pair_style sdpd/fluid 1.0 5\npair_coeff * * 2.0 0.0 1.5 eos 100 3 7 90\nrun 0 post no",
   "Pair sdpd/fluid: on average [0-9.]+ neighbours lie inside the kernel cutoff h \\(largest h = 1.5\\), fewer than 20", true},
  {"pair sdpd/fluid", ATOMIC, "create_atoms 2 random 2920 99 NULL\npair_style sdpd/fluid 1.0 5\npair_coeff * * 2.0 0.0 1.5 eos 100 3 7 90\nrun 0 post no",
   "neighbours lie inside the kernel cutoff", false},
  {"pair sdpd/fluid", ATOMIC, "create_atoms 2 random 2920 99 NULL\npair_style sdpd/fluid 1.0 5\npair_coeff * * 3.0 0.0 2.0 eos 100 3 7 90\nrun 0 post no",
   "Pair sdpd/fluid types 1 1: the total-viscosity model is calibrated at n h\\^3 = 10.12 \\(n = 3, h = 1.5\\); here n h\\^3 = 24", true},
  {"pair sdpd/fluid", ATOMIC, "create_atoms 2 random 2920 99 NULL\npair_style sdpd/fluid 1.0 5\npair_coeff * * 2.0 0.0 1.5 eos 100 3 7 90\nrun 0 post no",
   "the total-viscosity model is calibrated", false},
  {"pair sdpd/spin", SPHERE, "pair_style sdpd/spin 1.0 5\npair_coeff 1 1 2.0 0.0 1.5 eos 100 3 7 90\nfix 1 all nve/sphere\nrun 0 post no",
   "Pair sdpd/spin types 1 1: the total-viscosity model is calibrated with pair sdpd/fluid, not with the spin friction", true},
};
// clang-format on

// the log (screen output, warnings included) of the base system plus commands
std::string logged(Base b, const std::string &commands)
{
  const std::string path = rbctest::tmpdir() + "/bad_input_warning.log";
  {
    Lammps l;
    l.cmd("log " + path);
    l.script(base_script(b));
    l.script(commands);
    l.cmd("log none");
  }
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}    // namespace

TEST(BadInput, QuestionableSetUpsWarn)
{
  RBC_SERIAL_ONLY();
  for (const auto &w : warnings) {
    SCOPED_TRACE(std::string(w.style) + ": " + w.commands);
    const std::string text = logged(w.base, w.commands);
    EXPECT_THAT(text, ::testing::HasSubstr("Loop time")) << "the run did not finish";
    if (w.expected)
      EXPECT_THAT(text, ::testing::ContainsRegex(std::string("WARNING: ") + w.regex));
    else
      EXPECT_THAT(text, ::testing::Not(::testing::ContainsRegex(w.regex)));
  }
}

// every base system with every style set up correctly runs: the errors below come from the bad commands
TEST(BadInput, BaseSystemsRunWhenTheInputIsRight)
{
  {
    Lammps l;
    l.script(base_script(MOLFF));
    l.script("bond_style wlc/pow viscosity 1.0 3.0 1.5 5\ninclude " + std::string(RBC_TEST_SOURCE_DIR) +
             "/potentials/rbc_162.coeffs\n"
             "pair_style hybrid/overlay rbc/adhesion 1.2 sdpd/fluid 1.0 5 rbc/coupling 1.0 6\n"
             "pair_coeff 1 1 rbc/adhesion 2.5 0.6\npair_coeff 2 2 sdpd/fluid 2.0 0.0 1.5 eos 100 3 7 90\n"
             "pair_coeff 1 2 rbc/coupling noslip 1.0 3.0 1.2 1.0\n"
             "fix j memb rbc/julicher kappa 10 kad 5\n"
             "fix av memb rbc/areavolume ka 1 kd 1 kv 1 faces " + std::string(RBC_TEST_SOURCE_DIR) +
             "/potentials/rbc_162.faces\n"
             "fix s memb rbc/sediment 0.05 fluid fluid phi v_half eta 1.0\nfix b fluid rbc/bounce memb\n"
             "compute c memb rbc/cell\ncompute p memb rbc/pores nlines 20 nslices 4\n"
             "thermo_style custom step pe c_c[1] c_c[2] c_p[1] c_p[2] c_p[3]\nrun 0 post no\n");
    EXPECT_EQ(l.natoms(), 162 + 60);
  }
  {
    Lammps l;
    l.script(base_script(ATOMIC));
    l.script("pair_style sdpd/fluid 1.0 5\npair_coeff * * 2.0 0.0 1.5 eos 100 3 7 90\nrun 0 post no\n");
  }
  {
    Lammps l;
    l.script(base_script(SPHERE));
    l.script("pair_style sdpd/spin 1.0 5\npair_coeff 1 1 2.0 0.0 1.5 eos 100 3 7 90\nfix 1 all nve/sphere\n"
             "run 0 post no\n");
  }
}

TEST(BadInput, MalformedCommandsGiveTheirErrors)
{
  RBC_SERIAL_ONLY();
  const char *styles[] = {"bond wlc/pow",      "dihedral rbc/bend", "fix rbc/julicher", "fix rbc/areavolume",
                          "compute rbc/cell",  "compute rbc/pores", "pair sdpd/fluid",   "pair sdpd/spin",   "pair rbc/adhesion",
                          "pair rbc/coupling", "fix rbc/sediment",  "fix rbc/bounce"};
  const int ncases = (int) (sizeof(cases) / sizeof(cases[0]));
  EXPECT_GE(ncases, 40);
  for (const char *s : styles) {
    int n = 0;
    for (const auto &c : cases) n += std::string(c.style) == s;
    EXPECT_GE(n, 4) << s << " has too few bad-input cases";
  }
  for (const auto &c : cases) {
    SCOPED_TRACE(std::string(c.style) + ": " + c.commands);
    rbctest::expect_error(
        [&] {
          Lammps l;
          l.script(base_script(c.base));
          l.script(c.commands);
        },
        c.regex);
  }
}
