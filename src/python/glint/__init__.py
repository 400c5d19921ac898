"""glint: filtered NDF queries on high-resolution normal maps and a glint renderer.

The NDF library (Loubet et al. 2020, "Slope-Space Integrals for Specular NEE"): normal
maps, the slope tree, P-bar queries (one half vector or NumPy batches), sampling, NDF
images and the closed-form GGX triangle integral; and the renderer: scene files, render,
compare and merge. See docs/python.md.
"""
from __future__ import annotations

import sys as _sys

from ._glint import (  # noqa: F401
    Error,
    NdfMode,
    NormalMap,
    RenderResult,
    Scene,
    SlopeTree,
    compare,
    generator_spec,
    ggx_triangle_integral,
    ggx_triangle_mean_density,
    merge,
    ndf_counters,
    ndf_image,
    ndf_preview,
    pdf_microfacet_slope,
    query,
    read_image,
    reference_from_halves,
    sample_microfacet_slope,
    write_exr,
    write_png_preview,
)
from . import _glint

__all__ = [
    "Error", "NdfMode", "NormalMap", "RenderResult", "Scene", "SlopeTree", "compare",
    "generator_spec", "ggx_triangle_integral", "ggx_triangle_mean_density", "load_scene",
    "merge", "ndf_counters", "ndf_image", "ndf_preview", "pdf_microfacet_slope", "query",
    "read_image", "reference_from_halves", "render", "sample_microfacet_slope", "write_exr",
    "write_png_preview",
]


def load_scene(path, *, glints=True, snee=None, map_cache=None, defines=None, **overrides):
    """Load a Mitsuba 3 scene file; keyword arguments override its <default> values like
    `glint render -D name=value` (values are passed as str(value); `defines` takes names
    that collide with the other arguments)."""
    d = {k: _define_value(v) for k, v in (defines or {}).items()}
    d.update({k: _define_value(v) for k, v in overrides.items()})
    return _glint._load_scene(str(path), d, bool(glints), snee or "", map_cache)


def _define_value(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    return str(v)


class _StderrProgress:
    def __init__(self):
        self.last = -1

    def __call__(self, fraction):
        percent = int(100 * fraction)
        if percent != self.last:
            self.last = percent
            _sys.stderr.write(f"\rrendering: {percent:3d}%" + ("\n" if percent >= 100 else ""))
            _sys.stderr.flush()

    def close(self):
        pass


class _TqdmProgress:
    def __init__(self, tqdm):
        self.bar = tqdm(total=1000, desc="rendering", unit="‰", leave=False)
        self.done = 0

    def __call__(self, fraction):
        n = int(1000 * fraction)
        if n > self.done:
            self.bar.update(n - self.done)
            self.done = n

    def close(self):
        self.bar.close()


def _progress_reporter(progress):
    if progress is None or progress is False:
        return None
    if progress is True:
        try:
            from tqdm.auto import tqdm
        except ImportError:
            return _StderrProgress()
        return _TqdmProgress(tqdm)
    if callable(progress):
        return progress
    raise TypeError("progress: None, True (tqdm when installed) or a callable taking the fraction done")


def render(scene, *, spp=0, time=0.0, seed=None, crop=None, threads=0, direct="mis", mis="power",
           progress=None):
    """Render a loaded scene (like `glint render`): spp 0 takes the scene's sample_count,
    time > 0 renders for about that many seconds; seed None takes the sampler's; crop is
    (x, y, w, h) of the film; threads 0 = all cores. progress: a callable receiving the
    fraction done, or True for a tqdm bar (a line on stderr without tqdm). Ctrl-C stops the
    render and returns what was rendered (stats["interrupted"] is True). Returns a
    RenderResult: image (H×W×3 float32), stats, metadata (glint:* attributes)."""
    reporter = _progress_reporter(progress)
    try:
        return _glint._render(scene, int(spp), float(time), seed, None if crop is None else list(crop),
                              int(threads), direct, mis, reporter)
    finally:
        if hasattr(reporter, "close"):
            reporter.close()
