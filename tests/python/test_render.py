"""The renderer from Python against the CLI: renders, merge and compare bit for bit, scene
overrides, progress callbacks, Ctrl-C, and errors."""
import json
import os
import signal
import subprocess
import threading

import numpy as np
import pytest

import glint
from conftest import SOURCE_DIR, same_bits

PLATE = str(SOURCE_DIR / "scenes/brushed-plate.xml")
SMALL = {"res": 24, "map": "brushed:256:seed=2"}  # glint queries on a small generated map


@pytest.fixture(scope="module")
def map_cache(tmp_path_factory):
    return str(tmp_path_factory.mktemp("maps"))


@pytest.fixture(scope="module")
def plate(map_cache):
    return glint.load_scene(PLATE, map_cache=map_cache, **SMALL)


def cli_render(cli, tmp_path, map_cache, *args):
    out = tmp_path / "cli.exr"
    defines = [a for k, v in SMALL.items() for a in ("-D", f"{k}={v}")]
    subprocess.run([cli, "render", PLATE, *defines, "--map-cache", map_cache, "-q", "--no-png", "-o", str(out),
                    *args], check=True, capture_output=True)
    return glint.read_image(str(out))


def test_render_equals_cli(cli, tmp_path, map_cache, plate):
    assert (plate.width, plate.height) == (24, 24)
    r = glint.render(plate, spp=8, seed=3, threads=2)
    image, meta = cli_render(cli, tmp_path, map_cache, "--spp", "8", "--seed", "3")
    assert r.image.shape == (24, 24, 3) and r.image.dtype == np.float32
    assert same_bits(r.image, image)
    assert r.stats["spp"] == 8 and not r.stats["interrupted"] and r.stats["ndf"]["queries"] > 0
    for key in ("glint:spp", "glint:seed", "glint:film", "glint:glints", "glint:snee", "glint:integrator", "glint:rays"):
        assert r.metadata[key] == meta[key], key
    # The thread count does not change the image; a crop is that window of it.
    assert same_bits(glint.render(plate, spp=8, seed=3, threads=1).image, r.image)
    crop = glint.render(plate, spp=8, seed=3, crop=(4, 6, 10, 8))
    assert same_bits(crop.image, np.ascontiguousarray(r.image[6:14, 4:14]))
    assert crop.metadata["glint:crop"] == "4 6 10 8"


def test_overrides_and_glints_off(map_cache):
    s = glint.load_scene(PLATE, map_cache=map_cache, glints=False, defines={"res": 16}, map="brushed:256:seed=2")
    assert (s.width, s.height) == (16, 16) and not s.glints
    r = glint.render(s, spp=2)
    assert r.stats["ndf"]["queries"] == 0 and r.metadata["glint:glints"] == "off"
    assert r.metadata["glint:defines"] == "map=brushed:256:seed=2 res=16"


def test_merge_and_compare_equal_cli(cli, tmp_path, plate):
    parts = [glint.render(plate, spp=4, seed=s) for s in (1, 2)]
    files = []
    for i, p in enumerate(parts):
        files.append(str(tmp_path / f"part{i}.exr"))
        glint.write_exr(files[-1], p.image, p.metadata)
    merged = glint.merge(parts)
    subprocess.run([cli, "merge", "--no-png", "-o", str(tmp_path / "m.exr"), *files], check=True, capture_output=True)
    cli_merged, _ = glint.read_image(str(tmp_path / "m.exr"))
    assert same_bits(merged["image"], cli_merged) and merged["min_spp"] == 8
    stats = glint.compare(parts[0].image, merged["image"])
    out = subprocess.run([cli, "compare", "--json", files[0], str(tmp_path / "m.exr")], check=True,
                         capture_output=True, text=True).stdout
    cli_stats = json.loads(out)["images"][0]["overall"]
    for key in ("mean", "mean_ref", "rmse", "rel_mse", "max_abs"):
        assert float(f"{stats['overall'][key]:.9g}") == cli_stats[key], key
    assert stats["channel_names"] == ["R", "G", "B"]
    mean, var = glint.reference_from_halves(parts[0].image, parts[1].image)
    corrected = glint.compare(merged["image"], mean, ref_variance=var)["overall"]
    assert corrected["rmse"] == 0.0 and corrected["ref_noise_rms"] > 0


def test_progress_callback(plate):
    seen = []
    glint.render(plate, spp=64, progress=seen.append)
    assert seen and seen[-1] == 1.0 and seen == sorted(seen)

    class Stop(Exception):
        pass

    def fail(fraction):
        raise Stop(f"stopped at {fraction}")

    with pytest.raises(Stop):
        glint.render(plate, spp=4096, progress=fail)


def test_ctrl_c_returns_the_partial_image(plate):
    timer = threading.Timer(0.5, os.kill, (os.getpid(), signal.SIGINT))
    timer.start()
    r = glint.render(plate, spp=1 << 14)
    timer.join()
    assert r.stats["interrupted"] and r.stats["spp"] < 1 << 14 and r.stats["seconds"] < 30
    assert r.metadata["glint:interrupted"] == "true" and r.image.shape == (24, 24, 3)
    assert np.isfinite(r.image).all() and r.image.max() > 0
    # Python's own handler is back.
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler
    with pytest.raises(KeyboardInterrupt):
        os.kill(os.getpid(), signal.SIGINT)
        threading.Event().wait(1.0)


def test_scene_errors_have_the_cli_messages(cli, tmp_path):
    bad = tmp_path / "bad.xml"
    bad.write_text('<scene version="3.0.0"><shape type="teapot"/></scene>')
    with pytest.raises(glint.Error) as e:
        glint.load_scene(str(bad))
    r = subprocess.run([cli, "render", str(bad), "-o", str(tmp_path / "x.exr")], capture_output=True, text=True)
    assert r.returncode == 2 and r.stderr.strip() == "glint: error: " + str(e.value)
    with pytest.raises(glint.Error, match="snee: expected on, off or walter, got 'maybe'"):
        glint.load_scene(PLATE, snee="maybe")
    with pytest.raises(ValueError, match="direct: unknown 'both'"):
        glint.render(glint.load_scene(PLATE, res=8, map="flat:16"), direct="both")


def test_time_budget_and_progress_line(plate, capsys):
    r = glint.render(plate, time=0.5, spp=1 << 16, progress=True)
    assert 0 < r.stats["spp"] < 1 << 16 and r.stats["seconds"] < 5 and not r.stats["interrupted"]
    assert "rendering" in capsys.readouterr().err  # tqdm's bar, or a plain line without tqdm
