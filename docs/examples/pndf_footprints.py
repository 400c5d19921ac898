"""P-bar of a real normal map (tests/data/normalmaps/copper_brushed_normal.png) at one
point for three footprint sizes, on one window of half-vector slopes (docs/python.md)."""
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import glint

out = sys.argv[1] if len(sys.argv) > 1 else "pndf-footprints.png"
normal_map = glint.NormalMap.load("tests/data/normalmaps/copper_brushed_normal.png")
tree = glint.SlopeTree(normal_map)

sigmas = [2.0, 8.0, 32.0]  # footprint standard deviations, texels
alpha, uv, size = 0.004, (0.5, 0.5), 160
# The largest footprint's window (fitted to its slopes) for all three.
widest = glint.ndf_image(tree, uv=uv, sigma=sigmas[-1], alpha=alpha, size=size)
window = dict(window=widest["half"], window_centre=widest["centre"])
images = [glint.ndf_image(tree, uv=uv, sigma=s, alpha=alpha, size=size, **window) for s in sigmas[:-1]] + [widest]

peak = max(img["peak"] for img in images)
c, h = widest["centre"], widest["half"]
fig, axes = plt.subplots(1, 3, figsize=(9.6, 3.5), constrained_layout=True)
for ax, s, img in zip(axes, sigmas, images):
    shown = ax.imshow(np.maximum(img["image"], peak * 1e-4), norm=matplotlib.colors.LogNorm(peak * 1e-4, peak),
                      extent=(c[0] - h, c[0] + h, c[1] - h, c[1] + h), cmap="inferno")
    ax.set_title(rf"$\sigma$ = {s:g} texels, $\int\bar P$ = {img['integral']:.3f}", fontsize=9)
    ax.set_xlabel(r"$\tilde h_x$")
axes[0].set_ylabel(r"$\tilde h_y$")
fig.colorbar(shown, ax=axes, shrink=0.8, label=r"$\bar P$ (1/slope²)")
fig.suptitle(rf"brushed copper 1024², uv {uv}, $\alpha$ = {alpha}", fontsize=10)
fig.savefig(out, dpi=72)
for s, img in zip(sigmas, images):
    print(f"sigma {s:4g}: peak {img['peak']:10.1f}, integral {img['integral']:.4f}, "
          f"{img['triangles_integrated'] / size**2:.0f} triangles per query, {img['query_seconds']:.2f} s")
