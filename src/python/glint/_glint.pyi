"""Type hints for glint._glint, the compiled part of the glint package.

Arrays: half vectors, slopes and uv are float64 pairs (..., 2); matrices (..., 2, 2) with
rows as in the math (M[r][c]); images float32, H×W×C (H×W for one channel). A batched
argument has leading dimensions (N, ...) shared by every batched argument; an unbatched one
(a single item) is broadcast. Long calls release the GIL.
"""
from __future__ import annotations

import enum
from typing import Any, Callable, Literal, Sequence, TypedDict, overload

import numpy as np
import numpy.typing as npt

ArrayLike = npt.ArrayLike
F64 = npt.NDArray[np.float64]
F32 = npt.NDArray[np.float32]
U32 = npt.NDArray[np.uint32]
ModeLike = NdfMode | Literal["rough", "conservative", "smooth", "brute"] | None

class Error(RuntimeError):
    """glint::Error: bad input (files, specs, texels, options), with the C++ message."""

class NdfMode(enum.Enum):
    """Estimator of a filtered NDF query (glint/ndf/ndf_query.h)."""
    Rough = 0         # alpha > 0: 95% clamp + unbiased one-sample residual
    Conservative = 1  # alpha > 0: 99.9% clamp, no residual
    Smooth = 2        # alpha = 0: the 2×2 solve per triangle
    BruteForce = 3    # every triangle, no tree, no clamp (the reference)

class LoadReport(TypedDict):
    repaired_texels: int
    bits_per_channel: int
    was_float: bool

class NormalMap:
    """A tangent-space normal map stored as slopes m~ = (-n.x/n.z, -n.y/n.z) in two float32
    planes. Texel (x, y) sits at uv ((x + 0.5)/W, (y + 0.5)/H), row 0 = the file's first
    row; addressing wraps (maps tile)."""
    def __init__(self, width: int, height: int) -> None:
        """An all-flat map (every slope 0)."""
    @overload
    @staticmethod
    def load(path: str, *, green_down: bool = False, repair: bool = False, min_z: float = 1e-3,
             report: Literal[False] = False) -> NormalMap: ...
    @overload
    @staticmethod
    def load(path: str, *, green_down: bool = False, repair: bool = False, min_z: float = 1e-3,
             report: Literal[True]) -> tuple[NormalMap, LoadReport]: ...
    @staticmethod
    def load(path: str, *, green_down: bool = False, repair: bool = False, min_z: float = 1e-3,
             report: bool = False) -> Any:
        """Load an 8/16-bit PNG/TIFF/JPEG (n = 2c - 1) or float EXR/TIFF normal map.
        green_down flips green (DirectX maps); NaN, zero-length or below-horizon (n.z <= min_z)
        texels raise glint.Error naming the first one, unless repair replaces them by (0,0,1).
        report=True also returns the load report."""
    @staticmethod
    def generate(spec: str, cache_dir: str | None = None) -> NormalMap:
        """A generated map from a spec "kind:size[:seed=..:strength=..:feature=..:count=..]"
        (scratches, brushed, flakes, bumps, waves, flat); with cache_dir, generated once and
        loaded from there afterwards (bit for bit the same map)."""
    @staticmethod
    def from_array(array: ArrayLike, *, green_down: bool = False, repair: bool = False,
                   min_z: float = 1e-3, name: str = "array", report: bool = False) -> Any:
        """From an H×W×3 array of normals (validated as float normals) or an H×W×2 array of
        slopes (validated as the normals (-sx, -sy, 1)). Row 0 is v's first row. Copied once
        into the map's slope planes; errors name `name` and the texel."""
    @property
    def width(self) -> int: ...
    @property
    def height(self) -> int: ...
    @property
    def shape(self) -> tuple[int, int]:
        """(height, width)."""
    @property
    def bytes(self) -> int: ...
    @property
    def slopes_x(self) -> F32:
        """The x-slope plane, H×W float32, a read-only view of the map's memory (no copy)."""
    @property
    def slopes_y(self) -> F32:
        """The y-slope plane, H×W float32, a read-only view (no copy)."""
    def slope(self, x: int, y: int) -> tuple[float, float]:
        """The slope at texel (x, y), wrapping."""
    def normal(self, x: int, y: int) -> tuple[float, float, float]:
        """The unit normal at texel (x, y), wrapping."""
    def slopes(self) -> F32:
        """H×W×2 slopes (a copy): NormalMap.from_array(m.slopes()) is m again."""
    def normals(self) -> F32:
        """H×W×3 unit normals (a copy)."""

class SlopeTree:
    """The quad-tree of slope bounds over a map (~4% of it), built in parallel; keeps the
    map alive. Levels leaf_level..top_level; a node bounds the slopes of its 2^L×2^L cells."""
    leaf_level: int
    def __init__(self, map: NormalMap) -> None: ...
    @property
    def map(self) -> NormalMap: ...
    @property
    def top_level(self) -> int: ...
    @property
    def bytes(self) -> int: ...
    @property
    def build_seconds(self) -> float: ...
    def level_shape(self, level: int) -> tuple[int, int]:
        """(rows, columns) of nodes at a level."""
    def boxes(self, level: int) -> F32:
        """The level's nodes as a read-only rows×columns×4 view (lo_x, lo_y, hi_x, hi_y)."""

class QueryResult(TypedDict):
    """One query: floats; a batch: arrays of the batch's shape (offset: (..., 2))."""
    value: Any           # P-bar: deterministic + residual (unbiased), 1/slope²
    deterministic: Any   # the clamped part (for MIS weights)
    residual: Any        # one-sample estimate of what the clamp left out
    offset: Any          # where the deterministic part lies, texels from the footprint centre
    nodes_visited: Any
    triangles_tested: Any
    triangles_integrated: Any

def query(tree: SlopeTree, h: ArrayLike, *, uv: ArrayLike = (0.5, 0.5), sigma: ArrayLike | None = None,
          covariance: ArrayLike | None = None, alpha: float | tuple[float, float] = 0.005,
          mode: ModeLike = None, dhalf_duv: ArrayLike | None = None, dnormal_duv: ArrayLike | None = None,
          residual_u: ArrayLike | None = None, truncation: float = 3.0, no_tree: bool = False,
          threads: int = 0) -> QueryResult:
    """P-bar at half-vector slope(s) h (evaluate_ndf) over a Gaussian footprint centred at uv
    with standard deviation sigma (texels, isotropic) or covariance (uv², 2×2); exactly one
    of them. h, uv, sigma/covariance and residual_u (the residual's three uniforms, default
    0.5) may be batched. mode None: rough for alpha > 0, smooth for alpha 0. dhalf_duv,
    dnormal_duv: ∂h~/∂(u,v) and the base surface's ∂n~/∂(u,v) (Eq. 23-24), a number (times
    the identity) or a 2×2 matrix. A batch runs on `threads` threads (0 = all, 1 = this
    one, in order); each item is exactly the scalar call's result."""

def sample_microfacet_slope(tree: SlopeTree, u: ArrayLike, *, uv: ArrayLike = (0.5, 0.5),
                            sigma: ArrayLike | None = None, covariance: ArrayLike | None = None,
                            alpha: float | tuple[float, float] = 0.005, mode: ModeLike = None,
                            dnormal_duv: ArrayLike | None = None, truncation: float = 3.0,
                            threads: int = 0) -> tuple[F64, F64]:
    """Microfacet slopes drawn from the footprint (t ~ W, then the lobe at t) from five
    uniforms per sample, u (..., 5). Returns (slopes, texels), both (..., 2); the slopes'
    density (slope-area measure) is pdf_microfacet_slope."""

def pdf_microfacet_slope(tree: SlopeTree, slope: ArrayLike, *, uv: ArrayLike = (0.5, 0.5),
                         sigma: ArrayLike | None = None, covariance: ArrayLike | None = None,
                         alpha: float | tuple[float, float] = 0.005, mode: ModeLike = None,
                         dnormal_duv: ArrayLike | None = None, residual_u: ArrayLike | None = None,
                         truncation: float = 3.0, threads: int = 0) -> QueryResult:
    """P-bar(m~) at fixed half vector (dhalf_duv = 0): the density of sample_microfacet_slope."""

@overload
def ggx_triangle_integral(s0: tuple[float, float], s1: tuple[float, float], s2: tuple[float, float],
                          alpha: float | tuple[float, float]) -> float: ...
@overload
def ggx_triangle_integral(s0: ArrayLike, s1: ArrayLike, s2: ArrayLike, alpha: ArrayLike) -> F64: ...
def ggx_triangle_integral(s0: Any, s1: Any, s2: Any, alpha: Any) -> Any:
    """∫_T P(s) ds of the centred GGX slope density over slope triangles (Eq. 13-14); vertices
    (..., 2), alpha a number or (..., 2) pairs."""

def ggx_triangle_mean_density(s0: ArrayLike, s1: ArrayLike, s2: ArrayLike, alpha: ArrayLike) -> Any:
    """⟨P⟩_T = ∫_T P / area(T), defined for degenerate triangles too."""

class NdfImage(TypedDict):
    image: F32            # size × size, P-bar; row 0 = largest slope y
    centre: tuple[float, float]
    half: float
    cell_count: float
    clamped: bool
    integral: float       # ∫ P-bar over the window
    peak: float
    nodes_visited: int
    triangles_tested: int
    triangles_integrated: int
    query_seconds: float
    mode: str

def ndf_image(tree: SlopeTree, *, uv: tuple[float, float] = (0.5, 0.5), sigma: float = 8.0,
              alpha: float | tuple[float, float] = 0.005, mode: ModeLike = None, dhalf: float = 0.0,
              size: int = 512, window: float = 0.0, window_centre: tuple[float, float] = (0.0, 0.0),
              seed: int = 1) -> NdfImage:
    """What `glint ndf` draws: P-bar of one isotropic footprint (sigma texels) over a square
    window of half-vector slopes (window 0: fit the footprint's slopes)."""

def ndf_preview(image: ArrayLike, peak: float, log_scale: bool = False) -> F32:
    """The colour-mapped RGB preview `glint ndf` writes as PNG."""

class NdfCounters(TypedDict):
    queries: int
    nodes_visited: int
    triangles_tested: int
    triangles_integrated: int

def ndf_counters() -> NdfCounters:
    """Totals over every NDF query made in this process so far (subtract two snapshots)."""

def generator_spec(spec: str) -> str:
    """The canonical form of a generator spec (defaults resolved)."""

def read_image(path: str) -> tuple[F32, dict[str, str]]:
    """Any image OpenImageIO reads, as float32, and its string metadata."""

def write_exr(path: str, image: ArrayLike, metadata: dict[str, str] = ..., half: bool = False) -> None: ...
def write_png_preview(path: str, image: ArrayLike, exposure: float = 0.0) -> None: ...

class ChannelStats(TypedDict):
    mean: float
    mean_ref: float
    rmse: float
    rel_mse: float           # mean((a - r)² / (r² + 0.01))
    max_abs: float
    rmse_corrected: float    # with ref_variance: the reference's own noise subtracted
    rel_mse_corrected: float
    ref_noise_rms: float
    count: int
    nonfinite: int
    nonfinite_ref: int

class CompareResult(TypedDict):
    width: int
    height: int
    channel_names: list[str]
    channels: list[ChannelStats]
    overall: ChannelStats

def compare(image: ArrayLike, ref: ArrayLike, *, window: tuple[int, int, int, int] | None = None,
            ref_variance: ArrayLike | None = None) -> CompareResult:
    """`glint compare` on arrays: errors of image against ref over a pixel window."""

def reference_from_halves(a: ArrayLike, b: ArrayLike) -> tuple[F32, F32]:
    """(mean, variance) of a reference rendered as two independent halves."""

class MergeResult(TypedDict):
    image: F32
    metadata: dict[str, str]
    window: tuple[int, int, int, int]
    film: tuple[int, int]
    holes: int
    min_spp: int
    max_spp: int
    warnings: list[str]

def merge(inputs: Sequence[RenderResult | tuple[ArrayLike, dict[str, str]]], *, allow_holes: bool = False,
          equal_weights: bool = False) -> MergeResult:
    """`glint merge` on arrays: renders of one film (seeds, crops) as spp-weighted means."""

class Scene:
    """A scene loaded from a Mitsuba 3 XML file (glint.load_scene)."""
    path: str
    defines: dict[str, str]
    glints: bool
    @property
    def width(self) -> int: ...
    @property
    def height(self) -> int: ...
    @property
    def spp(self) -> int: ...
    @property
    def seed(self) -> int: ...
    @property
    def snee(self) -> bool: ...
    @property
    def triangle_count(self) -> int: ...
    @property
    def light_count(self) -> int: ...

class RenderResult:
    image: F32                # H×W×3 float32 (the crop's size with a crop)
    stats: dict[str, Any]     # spp, seconds, rays, samples, interrupted, ndf (counters)
    metadata: dict[str, str]  # glint:* attributes, as `glint render` writes them

def _load_scene(path: str, defines: dict[str, str], glints: bool, snee: str, map_cache: str | None) -> Scene: ...
def _render(scene: Scene, spp: int, time: float, seed: int | None, crop: list[int] | None, threads: int,
            direct: str, mis: str, progress: Callable[[float], None] | None) -> RenderResult: ...
