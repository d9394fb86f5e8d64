"""The agent runtime from Python: model files, their simulations stepped (the GIL released),
the agents' variables as NumPy views of the columns, checkpoints, the per-step reductions.

    from ala.framework import Model, Simulation
    sim = Simulation(Model.load("framework/examples/sir_expressions.json"), seed=7, threads=2)
    curves = sim.run(200, reductions=True)   # {"step": ..., "Person.state.mean": ..., ...}
    state = sim.agents["Person"]["state"]    # a view: writing it writes the simulation
    sim.checkpoint("sir.ckpt")               # the bytes `ala run --checkpoint` writes

See docs/python.md.
"""

from ._ala import framework as _framework

Agents = _framework.Agents
Model = _framework.Model
Simulation = _framework.Simulation

__all__ = ["Agents", "Model", "Simulation"]
