"""Render error against a reference as the roughness α varies: glints against plain
normal mapping at equal samples per pixel on the scratched plate (docs/python.md)."""
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

import glint

out = sys.argv[1] if len(sys.argv) > 1 else "alpha-scan.png"
scene_args = dict(res=48, map="scratches:1024:seed=3", map_cache="normalmaps/cache")
alphas = [0.002, 0.005, 0.01, 0.02, 0.05]
spp, ref_spp = 16, 1024
rows = []
for alpha in alphas:
    plain = glint.load_scene("scenes/scratched-plate.xml", glints=False, alpha=alpha, **scene_args)
    glints = glint.load_scene("scenes/scratched-plate.xml", alpha=alpha, **scene_args)
    # The reference: glints at many samples (they converge to plain normal mapping) in two
    # independent halves, so that its own noise can be subtracted from the errors.
    half_a = glint.render(glints, spp=ref_spp, seed=101).image
    half_b = glint.render(glints, spp=ref_spp, seed=202).image
    ref, ref_var = glint.reference_from_halves(half_a, half_b)
    errors = {}
    for name, scene in (("glints", glints), ("plain", plain)):
        r = glint.render(scene, spp=spp, seed=1)
        s = glint.compare(r.image, ref, ref_variance=ref_var)["overall"]
        errors[name] = (s["rmse_corrected"], r.stats["seconds"])
    rows.append((alpha, errors))
    print(f"alpha {alpha:5g}: RMSE glints {errors['glints'][0]:.4g} ({errors['glints'][1]:.2f} s), "
          f"plain {errors['plain'][0]:.4g} ({errors['plain'][1]:.2f} s), ratio {errors['plain'][0] / max(errors['glints'][0], 1e-30):.1f}")

fig, ax = plt.subplots(figsize=(5.2, 3.4), constrained_layout=True)
for name, marker in (("glints", "o"), ("plain", "s")):
    ax.loglog(alphas, [e[name][0] for _, e in rows], marker=marker, label=f"{name}, {spp} spp")
ax.set_xlabel(r"$\alpha$")
ax.set_ylabel("RMSE against the reference")
ax.set_title(f"scratched plate 48², reference: glints, 2 × {ref_spp} spp", fontsize=9)
ax.legend()
ax.grid(True, which="both", alpha=0.3)
fig.savefig(out, dpi=72)
