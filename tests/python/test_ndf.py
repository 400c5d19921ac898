"""The NDF library from Python against the C++ API: queries, sampling, the triangle
integral and NDF images bit for bit; batches against loops; maps through arrays; errors."""
import subprocess
import threading
import time

import numpy as np
import pytest

import glint
from conftest import COPPER, same_bits

UV, SIGMA = (0.31, 0.62), 6.0


def half_vectors(n, seed, spread=0.15):
    rng = np.random.default_rng(seed)
    return np.concatenate([rng.uniform(-spread, spread, (n, 2)), rng.random((n, 3))], axis=1)


@pytest.mark.parametrize("mode, alpha, dhalf, n", [
    ("rough", 0.01, 0.0, 3000), ("conservative", 0.02, 0.0, 1000),
    ("smooth", 0.0, 2.0, 2000), ("brute", 0.01, 0.0, 200)])
def test_query_equals_cpp(reference, copper_tree, mode, alpha, dhalf, n):
    inputs = half_vectors(n, seed=n)
    ref = reference.run(["query", COPPER, *UV, SIGMA, alpha, mode, dhalf], inputs, 3)
    for threads in (1, 0):
        r = glint.query(copper_tree, inputs[:, :2], uv=UV, sigma=SIGMA, alpha=alpha, mode=mode,
                        dhalf_duv=dhalf, residual_u=inputs[:, 2:], threads=threads)
        assert same_bits(r["value"], ref[:, 0]) and same_bits(r["deterministic"], ref[:, 1])
        assert same_bits(r["residual"], ref[:, 2])
    assert np.count_nonzero(ref[:, 0]) > n // 10  # the window holds the lobe: not all zeros
    if mode == "rough":
        assert np.count_nonzero(ref[:, 2]) > 0


def test_vectorized_equals_loop(copper_tree):
    n = 150
    inputs = half_vectors(n, seed=5)
    rng = np.random.default_rng(6)
    uv, sigma = rng.random((n, 2)), rng.uniform(1.0, 12.0, n)
    cov = np.einsum("n,ij->nij", (sigma / 1024) ** 2, np.eye(2))
    cov[:, 0, 1] = cov[:, 1, 0] = 0.3 * cov[:, 0, 0]
    kinds = {"footprint shared": dict(uv=UV, sigma=SIGMA),
             "footprints batched": dict(uv=uv, sigma=sigma),
             "covariances batched": dict(uv=uv, covariance=cov)}
    for name, fp in kinds.items():
        batch = glint.query(copper_tree, inputs[:, :2], residual_u=inputs[:, 2:], alpha=(0.01, 0.02), **fp)
        for i in range(n):
            one = {k: (v[i] if isinstance(v, np.ndarray) and v.shape[:1] == (n,) else v) for k, v in fp.items()}
            r = glint.query(copper_tree, inputs[i, :2], residual_u=inputs[i, 2:], alpha=(0.01, 0.02), **one)
            for key in ("value", "deterministic", "residual", "nodes_visited", "triangles_tested"):
                assert batch[key][i] == r[key], (name, i, key)
            assert tuple(batch["offset"][i]) == r["offset"]
    # Leading dimensions are kept.
    grid = glint.query(copper_tree, inputs[:12, :2].reshape(3, 4, 2), uv=UV, sigma=SIGMA)
    assert grid["value"].shape == (3, 4) and grid["offset"].shape == (3, 4, 2)


def test_sampling_equals_cpp(reference, copper_tree):
    u = np.random.default_rng(7).random((2000, 5))
    ref = reference.run(["sample", COPPER, *UV, SIGMA, 0.01, "rough"], u, 4)
    slopes, texels = glint.sample_microfacet_slope(copper_tree, u, uv=UV, sigma=SIGMA, alpha=0.01)
    assert same_bits(slopes, np.ascontiguousarray(ref[:, :2])) and same_bits(texels, np.ascontiguousarray(ref[:, 2:]))
    inputs = np.concatenate([slopes, u[:, :3]], axis=1)
    ref_pdf = reference.run(["pdf", COPPER, *UV, SIGMA, 0.01, "rough"], inputs, 3)
    pdf = glint.pdf_microfacet_slope(copper_tree, slopes, uv=UV, sigma=SIGMA, alpha=0.01, residual_u=u[:, :3])
    assert same_bits(pdf["value"], ref_pdf[:, 0]) and same_bits(pdf["deterministic"], ref_pdf[:, 1])
    assert np.all(pdf["value"] > 0)  # every sample lies where its density is positive
    one = glint.pdf_microfacet_slope(copper_tree, slopes[3], uv=UV, sigma=SIGMA, alpha=0.01, residual_u=u[3, :3])
    assert one["value"] == pdf["value"][3]


def test_triangle_integral_equals_cpp(reference):
    rng = np.random.default_rng(8)
    tri = rng.normal(0.0, 0.05, (500, 6))
    alpha = rng.uniform(0.005, 0.1, (500, 2))
    ref = reference.run(["triangle"], np.concatenate([tri, alpha], axis=1), 1)
    got = glint.ggx_triangle_integral(tri[:, 0:2], tri[:, 2:4], tri[:, 4:6], alpha)
    assert same_bits(got, ref)
    assert glint.ggx_triangle_integral(tuple(tri[9, 0:2]), tuple(tri[9, 2:4]), tuple(tri[9, 4:6]),
                                       tuple(alpha[9])) == ref[9]
    iso = glint.ggx_triangle_integral(tri[:, 0:2], tri[:, 2:4], tri[:, 4:6], 0.05)
    assert iso[0] == glint.ggx_triangle_integral(tri[0, 0:2], tri[0, 2:4], tri[0, 4:6], (0.05, 0.05))
    big = glint.ggx_triangle_integral((-50, -50), (50, -50), (0, 50), 0.01)
    assert 0.99 < big <= 1.0


def test_ndf_image_equals_cli(cli, tmp_path, copper_tree):
    out = tmp_path / "ndf.exr"
    subprocess.run([cli, "ndf", "--map", str(COPPER), "--uv", "0.4", "0.6", "--sigma", "12", "--alpha", "0.004",
                    "--size", "48", "-o", str(out)], check=True, capture_output=True)
    cli_image, meta = glint.read_image(str(out))
    img = glint.ndf_image(copper_tree, uv=(0.4, 0.6), sigma=12, alpha=0.004, size=48)
    assert same_bits(img["image"], cli_image)
    assert img["mode"] == meta["glint:mode"] == "rough"
    assert 0.5 < img["integral"] < 1.05


def test_map_array_round_trips(copper):
    slopes = copper.slopes()
    assert slopes.shape == (1024, 1024, 2)
    assert same_bits(slopes[..., 0], copper.slopes_x) and same_bits(slopes[..., 1], copper.slopes_y)
    again = glint.NormalMap.from_array(slopes)
    assert same_bits(again.slopes_x, copper.slopes_x) and same_bits(again.slopes_y, copper.slopes_y)
    # Normals: n → slope → normal → slope comes back to float rounding.
    from_normals = glint.NormalMap.from_array(copper.normals())
    np.testing.assert_allclose(from_normals.slopes(), slopes, rtol=1e-5, atol=1e-6)
    # Green-down flips y.
    flipped = glint.NormalMap.from_array(slopes, green_down=True)
    assert same_bits(flipped.slopes_y, -copper.slopes_y)
    # The views are the map's memory and read-only.
    assert copper.slopes_x.base is not None and not copper.slopes_x.flags.writeable
    assert copper.slope(5, 7) == tuple(slopes[7, 5])
    # A map from an array queries like the loaded one.
    t1, t2 = glint.SlopeTree(copper), glint.SlopeTree(again)
    h = half_vectors(300, seed=9)[:, :2]
    assert same_bits(glint.query(t1, h, sigma=4, alpha=0.01)["value"], glint.query(t2, h, sigma=4, alpha=0.01)["value"])


def test_generated_map_and_spec():
    m = glint.NormalMap.generate("bumps:64:seed=4")
    assert m.shape == (64, 64)
    assert glint.generator_spec("bumps:64:seed=4").startswith("bumps:64:seed=4:")
    assert same_bits(glint.NormalMap.generate("bumps:64:seed=4").slopes(), m.slopes())
    assert not same_bits(glint.NormalMap.generate("bumps:64:seed=5").slopes(), m.slopes())


def test_tree_boxes_bound_the_map(copper, copper_tree):
    leaf = copper_tree.leaf_level
    boxes = copper_tree.boxes(leaf)
    assert boxes.shape == (*copper_tree.level_shape(leaf), 4)
    sx, sy = copper.slopes_x, copper.slopes_y
    for (y, x) in [(0, 0), (17, 99), (127, 127)]:
        cells = np.ix_(np.arange(8 * y, 8 * y + 9) % 1024, np.arange(8 * x, 8 * x + 9) % 1024)
        assert tuple(boxes[y, x]) == (sx[cells].min(), sy[cells].min(), sx[cells].max(), sy[cells].max())
    top = copper_tree.boxes(copper_tree.top_level)
    assert top.shape == (1, 1, 4) and top[0, 0, 0] == sx.min() and top[0, 0, 3] == sy.max()


def cli_error(cli, *args):
    r = subprocess.run([cli, *args], capture_output=True, text=True)
    assert r.returncode == 2, r.stderr
    prefix = "glint: error: "
    assert r.stderr.startswith(prefix), r.stderr
    return r.stderr[len(prefix):].strip()


def test_errors_have_the_cli_messages(cli, tmp_path):
    missing = str(tmp_path / "missing.png")
    with pytest.raises(glint.Error) as e:
        glint.NormalMap.load(missing)
    assert str(e.value) == cli_error(cli, "ndf", "--map", missing, "-o", str(tmp_path / "x.exr"))
    normals = np.zeros((4, 5, 3), np.float32)
    normals[..., 2] = 1
    normals[2, 3] = (1, 0, -0.2)
    normals[3, 1] = (np.nan, 0, 1)
    bad = tmp_path / "bad.exr"
    glint.write_exr(str(bad), normals)
    with pytest.raises(glint.Error) as from_file:
        glint.NormalMap.load(str(bad))
    assert str(from_file.value) == cli_error(cli, "ndf", "--map", str(bad), "-o", str(tmp_path / "x.exr"))
    assert "bad texel (3, 2)" in str(from_file.value) and "1 non-finite" in str(from_file.value)
    with pytest.raises(glint.Error) as from_array:
        glint.NormalMap.from_array(normals, name=str(bad))
    assert str(from_array.value) == str(from_file.value)
    repaired, report = glint.NormalMap.from_array(normals, repair=True, report=True)
    assert report["repaired_texels"] == 2 and repaired.slope(3, 2) == (0.0, 0.0)
    with pytest.raises(glint.Error) as spec:
        glint.NormalMap.generate("scratchez:64")
    assert str(spec.value) == cli_error(cli, "ndf", "--generate", "scratchez:64", "-o", str(tmp_path / "x.exr"))
    with pytest.raises(ValueError, match="give exactly one of sigma"):
        glint.query(glint.SlopeTree(glint.NormalMap(8, 8)), (0, 0))
    with pytest.raises(ValueError, match="expected shape"):
        glint.query(glint.SlopeTree(glint.NormalMap(8, 8)), np.zeros((4, 3)), sigma=2)


def test_gil_released_during_a_batch(copper_tree):
    h = half_vectors(20_000, seed=10)[:, :2]
    ticks = []
    stop = threading.Event()

    def count():
        while not stop.is_set():
            ticks.append(time.perf_counter())

    worker = threading.Thread(target=count)
    worker.start()
    time.sleep(0.05)
    start = time.perf_counter()
    glint.query(copper_tree, h, uv=UV, sigma=SIGMA, alpha=0.01, threads=1)
    end = time.perf_counter()
    stop.set()
    worker.join()
    during = sum(start < t < end for t in ticks)
    assert end - start > 0.05
    # With the GIL held the counting thread could not run at all inside the call.
    assert during > 1000, (during, end - start)


def test_counters_count_queries(copper_tree):
    before = glint.ndf_counters()
    r = glint.query(copper_tree, half_vectors(500, seed=11)[:, :2], sigma=3, alpha=0.02)
    after = glint.ndf_counters()
    assert after["queries"] - before["queries"] == 500
    assert after["nodes_visited"] - before["nodes_visited"] == int(r["nodes_visited"].sum())
    assert after["triangles_integrated"] - before["triangles_integrated"] == int(r["triangles_integrated"].sum())
