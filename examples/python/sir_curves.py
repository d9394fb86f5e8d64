"""The SIR epidemic written in expressions (framework/examples/sir_expressions.json) run for 200
steps from Python: the susceptible, infected and recovered counts read from the agents' `state`
column (a NumPy view, no copy) after every step, plotted with matplotlib.

    PYTHONPATH=build/python python3 examples/python/sir_curves.py [OUT.png]

(docs/python.md shows its figure, docs/images/python-sir.png; a few seconds.)
"""

import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from ala.framework import Model, Simulation  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[2]
out = sys.argv[1] if len(sys.argv) > 1 else str(ROOT / "docs" / "images" / "python-sir.png")

sim = Simulation(Model.load(str(ROOT / "framework" / "examples" / "sir_expressions.json")), seed=7, threads=2)
sim.initialise()
counts = []
for step in range(201):
    if step:
        sim.step()
    state = sim.agents["Person"]["state"]  # 0 susceptible, 1 infected, 2 recovered
    counts.append(np.bincount(state, minlength=3)[:3])
counts = np.array(counts)
print("step 200: S %d, I %d, R %d" % tuple(counts[-1]))

fig, ax = plt.subplots(figsize=(6, 3.4))
for column, (name, colour) in enumerate([("susceptible", "tab:blue"), ("infected", "tab:red"),
                                         ("recovered", "tab:green")]):
    ax.plot(counts[:, column], label=name, color=colour)
ax.set_xlabel("step")
ax.set_ylabel("people")
ax.set_title("SIR in expressions, 3,000 people, seed 7", fontsize=9)
ax.legend()
fig.tight_layout()
fig.savefig(out, dpi=100)
print(f"wrote {out}")
