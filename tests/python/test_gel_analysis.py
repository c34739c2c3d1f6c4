"""Percolation, shape/rouleau order, structure factor, permeability and dump reading on constructed
geometries with known answers."""


import numpy as np
import pytest

from userrbc import suspension as S
from userrbc.gel import dumps, geometry as G, percolation as P, permeability as K, shape as SH, structure as ST


@pytest.fixture(scope="module")
def ball():
    return G.icosphere(2, 1.5)      # 162 vertices, edges ~ 0.5 um


def chain(V, xs, y=7.0, z=7.0):
    return np.array([V + [x, y, z] for x in xs])


def test_chain_that_wraps_in_x_only(ball):
    V, F = ball
    L = 14.0
    X = chain(V, [1.0, 4.5, 8.0, 11.5])          # spacing 3.5: gap 0.5 < 1.2, including across the boundary
    r = P.percolation(X, L, 1.2)
    assert r.largest == 4 and len(r.sizes) == 1
    assert r.percolates(0) == (True, False, False)
    assert not r.percolates_xy and r.wrap_dimension(0) == 1
    assert r.wraps[0].tolist() == [[1, 0, 0]]


def test_chain_that_does_not_wrap(ball):
    V, F = ball
    r = P.percolation(chain(V, [1.0, 4.5, 8.0]), 14.0, 1.2)
    assert r.largest == 3 and r.percolates(0) == (False, False, False)
    # spans the box from x = -0.5 to 13.5 of 15 but the gap across the boundary (1.5) exceeds the cutoff
    r = P.percolation(chain(V, [1.5, 5.0, 8.5, 12.0]), 15.0, 1.2)
    assert r.largest == 4 and r.percolates(0) == (False, False, False)
    r = P.percolation(chain(V, [1.5, 5.0, 8.5, 12.0]), 15.0, 1.6)     # larger cutoff: now it wraps
    assert r.percolates(0) == (True, False, False)


def test_cross_percolates_in_x_and_y_and_wrapped_input(ball):
    V, F = ball
    L = 14.0
    xs = [1.0, 4.5, 8.0, 11.5]
    X = np.concatenate([chain(V, xs, y=7.0, z=3.0), np.array([V + [8.0, y, 3.0] for y in (10.5, 14.0, 17.5)])])
    X = np.concatenate([X, chain(V, [5.0], y=7.0, z=10.0)])          # an isolated cell
    r = P.percolation(X, L, 1.2)
    assert r.largest == 7 and sorted(r.sizes.tolist()) == [1, 7]
    assert r.percolates(0) == (True, True, False) and r.percolates_xy and r.wrap_dimension(0) == 2
    assert r.percolates(1) == (False, False, False)
    # the same cells shifted by arbitrary images: same answer
    Y = X + np.array([[14.0 * k, -28.0 * k, 14.0 * (k % 2)] for k in range(len(X))])[:, None, :]
    r2 = P.percolation(Y, L, 1.2)
    assert r2.percolates(0) == (True, True, False) and r2.largest == 7
    pp = P.percolation_probability([r, r2, P.percolation(chain(V, xs), L, 1.2)])
    assert pp["p_phi"] == pytest.approx(2 / 3) and pp["p_x"] == 1.0


def test_small_box_contact_through_two_images(ball):
    V, F = ball
    # two cells in a 7-um box: cell b touches a on both sides along x -> wraps in x
    X = chain(V, [1.75, 5.25], y=3.5, z=3.5)
    r = P.percolation(X, 7.0, 1.2)
    e, _ = P.contacts(X, 7.0, 1.2)
    assert len(e) == 2
    assert r.percolates(0) == (True, False, False)


def rbc_stack():
    T = S.load_template("rbc_500")
    V = T.vertices
    h = float(V[:, 2].max() - V[:, 2].min())
    X = [V + [10, 10, 5 + k * (h + 0.5)] for k in range(3)]           # a rouleau of 3 along z
    X.append(V + [10 + 8.3, 10, 5])                                     # rim to rim with the bottom cell
    R = S.random_rotations(1, np.random.default_rng(3))[0]
    X.append(V @ R.T + [22, 22, 20])                                     # a lone cell
    return np.array(X), T


def test_gyration_and_rouleau_order():
    X, T = rbc_stack()
    L = 30.0
    sd = SH.shape_descriptors(X)
    assert np.allclose(sd["lambda"][0], sd["lambda"][4], rtol=1e-9)       # rotation invariant
    assert abs(sd["axis"][0] @ [0, 0, 1]) == pytest.approx(1.0, abs=1e-4)     # the mesh is nearly axisymmetric
    assert 0.1 < sd["kappa2"][0] < 0.25                                    # disc-like (flat disc: 1/4, sphere: 0)
    ro = SH.rouleau_order(X, L, cutoff=1.2)
    assert ro["face_to_face_pairs"] == 2
    assert ro["n_rouleaux"] == 1 and ro["max_rouleau_size"] == 3
    assert ro["face_to_face_count_histogram"] == [2, 2, 1]                 # two lone/side cells, two ends, a middle
    assert ro["nematic_in_clusters"] == pytest.approx(1.0, abs=1e-6)        # the cluster of 4 is aligned
    r = P.percolation(X, L, 1.2)
    assert r.largest == 4


def test_structure_factor_of_a_lattice():
    L, a, R = 20.0, 5.0, 1.8
    V0, F = G.icosphere(3, R)
    cs = np.array([[i, j, k] for i in range(4) for j in range(4) for k in range(4)], float) * a + [1.3, 2.1, 0.7]
    X = cs[:, None, :] + V0[None]
    I = ST.void_field(X, F, L, 80)
    from userrbc import mesh as M
    Vp, Sp = M.volume(V0, F), M.area(V0, F)
    phi = 1 - len(cs) * Vp / L ** 3
    assert I.mean() == pytest.approx(phi, abs=5e-3)
    s = ST.structure_summary(I, L)
    assert s["length_from_peak"] == pytest.approx(a, rel=1e-9)          # Bragg peak of the lattice at 2π/a
    lc = 4 * phi / (len(cs) * Sp / L ** 3)
    assert s["chord_from_slope"] == pytest.approx(lc, rel=0.1)
    assert 0 < s["correlation_zero"] < a / 2


def test_void_field_matches_winding_numbers():
    V, F = G.icosphere(2, 2.0)
    L = 8.0
    X = np.array([V + [7.5, 4, 4]])                        # across the x boundary
    I = ST.void_field(X, F, L, 16)
    sp = L / 16
    pts = (np.stack(np.meshgrid(*[np.arange(16)] * 3, indexing="ij"), -1).reshape(-1, 3) + 0.5) * sp
    inside = np.zeros(len(pts), bool)
    for sh in (-L, 0.0, L):
        inside |= G.points_in_mesh(pts, X[0] + [sh, 0, 0], F) > 0.5
    assert np.array_equal(I.reshape(-1) == 0, inside)


def test_permeability_block_average_and_fit(tmp_path):
    rng = np.random.default_rng(0)
    n = 400
    vr = -0.02 + 0.002 * rng.standard_normal(n)
    vf = 0.01 + 0.001 * rng.standard_normal(n)
    p = tmp_path / "sed.dat"
    with open(p, "w") as fh:
        fh.write("# Time-averaged data for fix sed\n# TimeStep v_vrbc v_vfl\n")
        for i in range(n):
            fh.write(f"{i * 100} {vr[i]:.8g} {vf[i]:.8g}\n")
    r = K.permeability_from_file(str(p), phi=0.3, eta=1.0, n_vertices=1000, n_fluid=5000, f_rbc=0.5, f_fl=0.1,
                                 volume=1000.0)
    dp = 1000 * 0.5 / 1000 + 5000 * 0.1 / 1000
    assert r["dpdz"] == pytest.approx(dp)
    assert r["k"] == pytest.approx(0.7 * 0.03 / dp, rel=0.02)
    assert 0 < r["k_err"] < 0.01 * r["k"] * 5
    m, e = K.block_average(np.ones(100) * 3.0)
    assert m == 3.0 and e == 0.0
    l = np.array([2.0, 2.5, 3.0, 3.5])
    k = 0.1 + 0.05 * l ** 2
    f = K.fit_k_l2(l, k, np.full(4, 0.01))
    assert f["A"] == pytest.approx(0.1) and f["B"] == pytest.approx(0.05)


def write_dump(path, frames, L, wrap=True, images=True, fluid=None):
    with open(path, "w") as fh:
        for step, X in frames:
            nc, nv, _ = X.shape
            flat = X.reshape(-1, 3)
            img = np.floor(flat / L).astype(int)
            w = flat - img * L
            nfl = 0 if fluid is None else len(fluid)
            fh.write(f"ITEM: TIMESTEP\n{step}\nITEM: NUMBER OF ATOMS\n{nc * nv + nfl}\n"
                     f"ITEM: BOX BOUNDS pp pp pp\n0 {L}\n0 {L}\n0 {L}\n")
            fh.write("ITEM: ATOMS id mol type x y z" + (" ix iy iz\n" if images else "\n"))
            order = np.random.default_rng(step).permutation(nc * nv)      # dumps are not sorted
            for i in order:
                p = w[i] if wrap else flat[i]
                fh.write(f"{i + 1} {i // nv + 1} 1 {p[0]:.9f} {p[1]:.9f} {p[2]:.9f}"
                         + (f" {img[i][0]} {img[i][1]} {img[i][2]}\n" if images else "\n"))
            for k in range(nfl):
                p = fluid[k]
                fh.write(f"{nc * nv + k + 1} 0 2 {p[0]} {p[1]} {p[2]}" + (" 0 0 0\n" if images else "\n"))


@pytest.mark.parametrize("images", [True, False])
def test_dump_round_trip(tmp_path, ball, images):
    V, F = ball
    L = 14.0
    X = chain(V, [1.0, 4.5, 8.0, 11.5])
    mol = tmp_path / "ball.mol"
    with open(mol, "w") as fh:
        fh.write(f"# ball\n\n{len(V)} atoms\n{len(F)} angles\n\nCoords\n\n")
        fh.write("".join(f"{i + 1} {p[0]} {p[1]} {p[2]}\n" for i, p in enumerate(V)))
        fh.write("\nAngles\n\n" + "".join(f"{i + 1} 1 {a + 1} {b + 1} {c + 1}\n" for i, (a, b, c) in enumerate(F)))
    d = tmp_path / "dump.cells"
    write_dump(d, [(0, X), (100, X + 0.3)], L, images=images, fluid=np.array([[1.0, 2.0, 3.0]]))
    frames, FF = dumps.load_cells(str(d), str(mol))
    assert [f.step for f in frames] == [0, 100]
    assert np.array_equal(FF, F)
    Y = frames[0].X
    shift = Y - X
    assert np.allclose(shift - shift[:, :1, :], 0.0, atol=1e-6)            # same cells up to whole images
    assert np.allclose(shift[:, 0] / L, np.round(shift[:, 0] / L), atol=1e-6)
    assert P.percolation(Y, frames[0].L, 1.2).percolates(0) == (True, False, False)
    only = dumps.read_frames(str(d), steps={100})
    assert len(only) == 1 and only[0].step == 100


def test_read_ave_time_vectors(tmp_path):
    """fix ave/time mode vector files: one value per row, several values per row, a cut-off last output."""
    from userrbc.gel.permeability import read_ave_time_vectors
    p = tmp_path / "v.dat"
    p.write_text("# Time-averaged data for fix x\n# TimeStep Number-of-rows\n# Row c_a\n"
                 "100 3\n1 0.5\n2 1.5\n3 2.5\n200 3\n1 3\n2 4\n3 5\n300 3\n1 9\n")
    s, v = read_ave_time_vectors(str(p))
    assert s.tolist() == [100, 200] and v.tolist() == [[0.5, 1.5, 2.5], [3, 4, 5]]
    q = tmp_path / "w.dat"
    q.write_text("# TimeStep Number-of-rows\n10 2\n1 1 2\n2 3 4\n")
    s, v = read_ave_time_vectors(str(q))
    assert v.shape == (1, 2, 2) and v[0, 1, 1] == 4
    r = tmp_path / "scalar.dat"
    r.write_text("# TimeStep v_a v_b\n10 1 2\n20 3 4\n")
    with pytest.raises(ValueError, match="vector mode"):
        read_ave_time_vectors(str(r))


def test_paired_trends_cancel_the_packing_scatter():
    """Replica r of every ε shares its packing: a small, consistent rise is resolved by the paired difference
    although the replica intervals of the two ε overlap; a difference that changes sign is not."""
    from userrbc.gel.analyse import paired_trends
    from userrbc.gel.stats import t_interval
    base = [6.5, 7.4, 7.0, 6.8]                                 # packing-to-packing scatter, 0.9 um
    rows = []
    for r, b in enumerate(base):
        for e, dl, dk in ((0.0, 0.0, 0.0), (2.5, 0.2 + 0.01 * r, 0.1 * (-1) ** r), (4.4, 0.35, 0.3)):
            rows.append({"group": "g", "eps": e, "replica": r, "mean_l": b + dl, "k": 1.0 + 0.3 * b + dk,
                         "p_phi": float(e > 0)})
    t = {(x["quantity"], x["eps_from"], x["eps_to"]): x for x in paired_trends(rows)}
    l0, l1 = ([x["mean_l"] for x in rows if x["eps"] == e] for e in (0.0, 2.5))
    a, b = t_interval(l0), t_interval(l1)
    assert abs(a["mean"] - b["mean"]) < a["half_width"] + b["half_width"]       # unpaired: overlapping
    assert t[("mean_l", 0.0, 2.5)]["sign"] == "+" and t[("mean_l", 0.0, 2.5)]["n_pairs"] == 4
    assert t[("mean_l", 0.0, 2.5)]["diff"] == pytest.approx(0.215)
    assert t[("k", 0.0, 2.5)]["sign"] == "0"                   # +0.1, -0.1, ...: no trend
    assert t[("k", 0.0, 4.4)]["sign"] == "+" and t[("p_phi", 0.0, 4.4)]["sign"] == "+"
    assert ("mean_l", 0.0, 4.4) in t                             # smallest against largest as well
    rows = [x for x in rows if not (x["eps"] == 4.4 and x["replica"] > 0)]
    assert {x["sign"] for x in paired_trends(rows) if x["eps_to"] == 4.4} == {""}   # one pair: no interval
