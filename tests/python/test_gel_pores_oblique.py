"""Pore sizes on oblique closed lines (gel.pores, "Oblique lines"): the lattice frame, agreement with the axis
lines where they must agree, and the box-size bias that the axis lines have and the oblique lines do not."""

import numpy as np
import pytest

from userrbc.gel import geometry as G, pores

from test_gel_pores_gaps import plates, stack


@pytest.mark.parametrize("qp", [(1, 0), (0, 1), (3, 2), (-2, 3), (5, -3)])
def test_oblique_frame_is_the_shear_that_makes_the_closed_lines_axis_lines(qp):
    L = np.array([10.0, 13.0, 7.0])
    fr = pores.oblique_frame(*qp, L)
    q, p = qp
    e1 = np.array([q * L[0], p * L[1]])
    assert fr.length == pytest.approx(np.hypot(*e1))
    assert fr.spacing * fr.length == pytest.approx(L[0] * L[1])          # the closed lines tile the slice
    assert np.linalg.det(fr.M) == pytest.approx(1.0)                     # area and orientation kept
    assert np.allclose(fr.M @ e1, [fr.length, 0.0])                       # e1 is the line, traversed once
    # the periods of the slice (Lx, 0), (0, Ly) are periods of the rectangular (length × spacing) cell
    for per in ([L[0], 0.0], [0.0, L[1]]):
        a, b = fr.M @ np.array(per)
        assert a / fr.length == pytest.approx(round(a / fr.length), abs=1e-9)
        assert b / fr.spacing == pytest.approx(round(b / fr.spacing), abs=1e-9)
    # a step along the line is a step in a of the same length; a step across changes b by the same length
    u = e1 / np.linalg.norm(e1)
    assert np.allclose(fr.M @ (2.5 * u), [2.5, 0.0])
    assert abs((fr.M @ (1.7 * np.array([-u[1], u[0]])))[1]) == pytest.approx(1.7)
    assert np.allclose(fr.Minv @ fr.M, np.eye(2))


def test_oblique_frame_refuses_non_coprime_directions():
    with pytest.raises(ValueError, match="coprime"):
        pores.oblique_frame(2, 4, [10, 10, 10])
    with pytest.raises(ValueError, match="direction"):
        pores.pore_chords(np.zeros((0, 3, 3)), np.zeros((0, 3), int), 10.0, directions=(2,))


def two_spheres():
    V, F = G.icosphere(3, 2.0)
    V = np.asarray(V)
    return np.stack([V + [3.0, 4.0, 5.0], V + [7.5, 8.0, 2.0]]), F


def test_lattice_directions_1_0_and_0_1_are_the_axis_lines():
    X, F = two_spheres()
    a = pores.pore_chords(X, F, 10.0, n_slices=9, n_lines=40, gap=0)
    b = pores.pore_chords(X, F, 10.0, n_slices=9, n_lines=40, gap=0, directions=((1, 0), (0, 1)))
    assert np.allclose(np.sort(a.length), np.sort(b.length))
    assert a.void_length == pytest.approx(b.void_length) and a.n_lines == b.n_lines
    assert set(np.unique(b.direction)) == {2, 3}


def test_oblique_lines_see_the_void_fraction_of_the_box():
    X, F = two_spheres()
    L = np.array([10.0, 12.0, 9.0])
    P = np.asarray(X[0])[F]
    vol = np.sum(np.einsum("ij,ij->i", P[:, 0], np.cross(P[:, 1], P[:, 2]))) / 6.0
    o = pores.pore_chords(X, F, L, n_slices=20, n_lines=200, gap=0, directions=pores.OBLIQUE_DIRECTIONS)
    assert o.bad_lines == 0
    assert o.void_length / o.line_length == pytest.approx(1.0 - 2 * vol / np.prod(L), abs=2e-3)


def test_contact_gaps_are_solid_on_oblique_lines_too():
    """Discs stacked along x, 0.6 and 0.7 µm apart: no oblique chord may lie inside a gap (the gap test is made
    at the real positions of the oblique lines' points)."""
    L = 12.0
    X, F = plates(stack(0, [0.6, 0.7]))
    for gap in (None, 0):
        o = pores.pore_chords(X, F, L, n_slices=6, n_lines=48, gap=gap, directions=pores.OBLIQUE_DIRECTIONS)
        assert o.bad_lines == 0
        mids = []
        for code, qp in enumerate(pores.OBLIQUE_DIRECTIONS, start=2):
            fr = pores.oblique_frame(*qp, [L, L, L])
            s = o.direction == code
            ab = np.column_stack([o.start[s] + 0.5 * o.length[s], o.line_pos[s]])
            xy = (ab @ fr.Minv.T) % L
            mids.append(np.column_stack([xy, o.z[s]]))
        m = np.concatenate(mids)
        in_slab = (((m[:, 0] > 3.0) & (m[:, 0] < 3.6)) | ((m[:, 0] > 4.6) & (m[:, 0] < 5.3))) & \
            (m[:, 1] > 2.5) & (m[:, 1] < 7.5) & (m[:, 2] > 2.5) & (m[:, 2] < 7.5)
        if gap is None:
            assert o.n_gap_chords > 0 and not in_slab.any()
        else:                                   # without the rule the gaps are pores: the check can fail
            assert in_slab.sum() > 10


def test_axis_lines_are_biased_low_in_a_small_box_and_oblique_lines_are_not():
    """Boolean model (randomly placed, overlapping convex cells): void chords on any line are exponential with
    mean 1/(n·S/4) (S the cell's area, S/4 its mean projected area).  With that mean at half the box length, the
    axis lines (closed after one box length) come out low; the oblique lines (3.6 box lengths) do not."""
    V, F = G.icosphere(2, 1.5)
    V = np.asarray(V)
    P = V[F]
    S = 0.5 * np.linalg.norm(np.cross(P[:, 1] - P[:, 0], P[:, 2] - P[:, 0]), axis=1).sum()
    L = 20.0
    N = 113
    exact = L ** 3 / (N * S / 4.0)
    ax, ob = [], []
    for seed in range(3):
        C = np.random.default_rng(seed).uniform(0.0, L, (N, 3))
        X = V[None] + C[:, None, :]
        ax.append(pores.pore_chords(X, F, L, n_slices=10, n_lines=50, gap=0).mean())
        ob.append(pores.pore_chords(X, F, L, n_slices=10, n_lines=50, gap=0,
                                    directions=pores.OBLIQUE_DIRECTIONS).mean())
    assert exact == pytest.approx(0.5 * L, rel=0.05)
    assert np.mean(ob) == pytest.approx(exact, rel=0.05)
    assert np.mean(ax) < 0.9 * exact


def test_one_contact_gap_test_serves_the_axis_and_the_oblique_lines():
    """A :class:`ContactGaps` built once gives the chords that each call would give with its own."""
    L = 12.0
    X, F = plates(stack(0, [0.6, 0.7]))
    g = pores.ContactGaps(X, F, [L, L, L], pores.gap_distance())
    for dirs in ((0, 1), pores.OBLIQUE_DIRECTIONS):
        own = pores.pore_chords(X, F, L, n_slices=6, n_lines=48, directions=dirs)
        shared = pores.pore_chords(X, F, L, n_slices=6, n_lines=48, directions=dirs, gaps=g)
        assert own.n_gap_chords > 0 and shared.gap == own.gap
        for f in ("length", "direction", "z", "line_pos", "start", "spanning"):
            assert np.array_equal(getattr(own, f), getattr(shared, f)), f
        assert (shared.gap_length, shared.n_gap_chords, shared.n_cut_chords) == \
            (own.gap_length, own.n_gap_chords, own.n_cut_chords)
    # the test given is the one used: at 0.65 µm the 0.7 µm gap is a pore again
    g65 = pores.ContactGaps(X, F, [L, L, L], 0.65)
    own = pores.pore_chords(X, F, L, n_slices=6, n_lines=48, gap=0.65)
    shared = pores.pore_chords(X, F, L, n_slices=6, n_lines=48, gaps=g65)
    assert shared.gap == 0.65 and np.array_equal(own.length, shared.length)
    assert shared.gap_length < pores.pore_chords(X, F, L, n_slices=6, n_lines=48, gaps=g).gap_length
    with pytest.raises(ValueError, match="built for 0.7467"):
        pores.pore_chords(X, F, L, gap=0.5, gaps=g)
    with pytest.raises(ValueError, match="box"):
        pores.pore_chords(X, F, 13.0, gaps=g)


def test_chords_csv_names_the_directions(tmp_path):
    X, F = two_spheres()
    xy = pores.pore_chords(X, F, 10.0, n_slices=3, n_lines=20, gap=0)
    ob = pores.pore_chords(X, F, 10.0, n_slices=3, n_lines=20, gap=0, directions=pores.OBLIQUE_DIRECTIONS)
    assert xy.direction_names() == {0: "x", 1: "y"}
    assert ob.direction_names() == {2: "3,2", 3: "-2,3"}
    import csv
    pores.write_chords_csv([xy, ob], tmp_path / "c.csv")
    rows = list(csv.DictReader(open(tmp_path / "c.csv")))
    assert len(rows) == len(xy.length) + len(ob.length)
    assert {r["direction"] for r in rows} == {"x", "y", "3,2", "-2,3"}
    assert sum(float(r["length"]) for r in rows) == pytest.approx(xy.length.sum() + ob.length.sum(), rel=1e-5)
