"""The Cornell box rendered by the photon mapper (pm) and by ALA, each compared to a path-traced
reference with ala.compare; one figure of the three images with their relMSE.

    PYTHONPATH=build/python python3 examples/python/cornell_pm_ala.py [OUT.png]

(docs/python.md shows its figure, docs/images/python-cornell.png; about 20 s on 2 cores.)
"""

import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import ala  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[2]
out = sys.argv[1] if len(sys.argv) > 1 else str(ROOT / "docs" / "images" / "python-cornell.png")

scene = ala.Scene.load(str(ROOT / "scenes" / "cornell-box.json"))
size = dict(width=64, height=64, threads=2)
reference = ala.render(scene, "path", spp=1024, seed=7919, **size)
renders = {
    "pm, 8 spp": ala.render(scene, "pm", spp=8, **size),
    "ala, 8 spp": ala.render(scene, "ala", spp=8, agents=12500, **size),
}

fig, axes = plt.subplots(1, 3, figsize=(9, 3.4))
panels = [("path, 1024 spp (reference)", reference, None)]
panels += [(name, r, ala.compare(r, reference)["relmse"]) for name, r in renders.items()]
for ax, (name, r, relmse) in zip(axes, panels):
    # The sRGB transfer curve of ala.write_png, for display.
    x = np.clip(r.image, 0, 1)
    srgb = np.where(x <= 0.0031308, 12.92 * x, 1.055 * np.power(x, 1 / 2.4) - 0.055)
    ax.imshow(srgb, interpolation="nearest")
    title = name if relmse is None else f"{name}\nrelMSE {relmse:.4f}, {r.stats['time']['total_s']:.2f} s"
    ax.set_title(title, fontsize=9)
    ax.axis("off")
fig.tight_layout()
fig.savefig(out, dpi=100)
for name, r in renders.items():
    print(f"{name}: relMSE {ala.compare(r, reference)['relmse']:.5f}, {r.stats['time']['total_s']:.2f} s")
print(f"wrote {out}")
