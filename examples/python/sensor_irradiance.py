"""The ALA swarm of the Cornell box stepped phase by phase, and its irradiance sensors' values
plotted over the scene (seen from the camera's side: x across, y up), with matplotlib.

    PYTHONPATH=build/python python3 examples/python/sensor_irradiance.py [OUT.png]

(docs/python.md shows its figure, docs/images/python-sensors.png; a few seconds.)
"""

import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import ala  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[2]
out = sys.argv[1] if len(sys.argv) > 1 else str(ROOT / "docs" / "images" / "python-sensors.png")

scene = ala.Scene.load(str(ROOT / "scenes" / "cornell-box.json"))
sw = ala.Swarm(scene, agents=12500, threads=2)
for phase in iter(sw.step, None):  # cast, network, deploy
    print(f"ran {phase}: {len(sw.agents)} agents")
sensors = sw.sensors["irradiance"]
p, value = sensors["position"], sensors["value"]
edges = sw.network("proximity")
print(f"{len(value)} irradiance sensors, {len(edges['source'])} proximity edges")

# The oracle's indirect irradiance along a horizontal line across the back wall.
bounds = np.array(scene.info()["bounds"])
lo, hi = bounds
line = np.stack([np.linspace(lo[0], hi[0], 200), np.full(200, (lo[1] + hi[1]) / 2), np.full(200, hi[2] - 1e-3)], 1)
normals = np.tile([0.0, 0.0, -1.0], (200, 1))  # the back wall faces the camera (-z)
indirect = sw.oracle.irradiance(line.astype(np.float32), normals.astype(np.float32)).mean(axis=1)

fig, (a, b) = plt.subplots(1, 2, figsize=(9, 3.6), gridspec_kw={"width_ratios": [1.2, 1]})
order = np.argsort(p[:, 2])  # the far sensors drawn first
s = a.scatter(p[order, 0], p[order, 1], c=np.log10(np.maximum(value[order], 1e-4)), s=2, cmap="inferno")
a.set_aspect("equal")
a.set_title("irradiance sensors (log10 of value)", fontsize=9)
fig.colorbar(s, ax=a, shrink=0.8)
b.plot(line[:, 0], indirect)
b.set_xlabel("x on the back wall")
b.set_ylabel("indirect irradiance (mean of RGB)")
b.set_title("sw.oracle.irradiance along a line", fontsize=9)
fig.tight_layout()
fig.savefig(out, dpi=100)
print(f"wrote {out}")
