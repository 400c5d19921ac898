from typing import Any, Callable, Literal

from ._glint import (
    Error as Error, NdfMode as NdfMode, NormalMap as NormalMap, RenderResult as RenderResult,
    Scene as Scene, SlopeTree as SlopeTree, compare as compare, generator_spec as generator_spec,
    ggx_triangle_integral as ggx_triangle_integral, ggx_triangle_mean_density as ggx_triangle_mean_density,
    merge as merge, ndf_counters as ndf_counters, ndf_image as ndf_image, ndf_preview as ndf_preview,
    pdf_microfacet_slope as pdf_microfacet_slope, query as query, read_image as read_image,
    reference_from_halves as reference_from_halves, sample_microfacet_slope as sample_microfacet_slope,
    write_exr as write_exr, write_png_preview as write_png_preview,
)

def load_scene(path: str, *, glints: bool = True, snee: Literal["on", "off", "walter"] | None = None,
               map_cache: str | None = None, defines: dict[str, Any] | None = None,
               **overrides: Any) -> Scene:
    """Load a Mitsuba 3 scene file; keyword arguments override its <default> values like
    `glint render -D name=value`."""

def render(scene: Scene, *, spp: int = 0, time: float = 0.0, seed: int | None = None,
           crop: tuple[int, int, int, int] | None = None, threads: int = 0,
           direct: Literal["mis", "light", "bsdf"] = "mis", mis: Literal["power", "balance"] = "power",
           progress: bool | Callable[[float], None] | None = None) -> RenderResult:
    """Render like `glint render`; Ctrl-C returns the partial image (stats["interrupted"])."""
