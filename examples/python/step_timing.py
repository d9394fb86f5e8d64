"""Simulation.step() called from Python against the C++ step loop, at 10^5 agents: the binding
adds no per-agent cost, so the two times agree (within 5%).

    PYTHONPATH=build/python python3 examples/python/step_timing.py [--agents N] [--steps K] [--rounds R] [--threads T]

The model is the expression behaviour of `ala-bench framework` (position += dt * velocity) over
N agents. Two simulations of it, each stepped K steps per round: one by K calls of
Simulation.step() from Python, the other by Simulation.run(K), the scheduler's own loop in C++;
the rounds alternate, and the best round of each is compared (prints one JSON object).
"""

import argparse
import json
import time

from ala.framework import Model, Simulation

parser = argparse.ArgumentParser()
parser.add_argument("--agents", type=int, default=100000)
parser.add_argument("--steps", type=int, default=50)
parser.add_argument("--rounds", type=int, default=5)
parser.add_argument("--threads", type=int, default=2)
args = parser.parse_args()

model = {
    "model": "step_timing",
    "agents": [{"name": "Particle", "population": args.agents, "position": "position",
                "variables": [{"name": "position", "type": "vec3"}, {"name": "velocity", "type": "vec3"}]}],
    "behaviours": [
        {"name": "start", "agent": "Particle", "phase": "init", "writes": ["position", "velocity"],
         "update": {"position": "10 * uniform()", "velocity": "uniform() - 0.5"}},
        {"name": "move", "agent": "Particle", "parameters": {"dt": 0.01}, "reads": ["velocity"],
         "writes": ["position"], "update": {"position": "position + dt * velocity"}},
    ],
}
m = Model.from_dict(model)
python_side, cxx_side = Simulation(m, seed=1, threads=args.threads), Simulation(m, seed=1, threads=args.threads)
python_side.run(2)  # initialised and warm
cxx_side.run(2)
python_s, cxx_s = [], []
for _ in range(args.rounds):
    t0 = time.perf_counter()
    for _ in range(args.steps):
        python_side.step()
    python_s.append(time.perf_counter() - t0)
    t0 = time.perf_counter()
    cxx_side.run(args.steps)
    cxx_s.append(time.perf_counter() - t0)
best_python, best_cxx = min(python_s), min(cxx_s)
print(json.dumps({
    "agents": args.agents, "steps_per_round": args.steps, "rounds": args.rounds, "threads": args.threads,
    "python_step_s": best_python / args.steps, "cxx_step_s": best_cxx / args.steps,
    "python_over_cxx": best_python / best_cxx,
    "same_state": python_side.reductions() == cxx_side.reductions(),
}, indent=2))
