"""Ctrl-C during ala.render: a KeyboardInterrupt carrying what was rendered, as `ala render`
writes what is done at a first SIGINT; during Simulation.run: stopped after the step under way;
during a swarm's phase: the phase stopped, the swarm unusable. Each in a subprocess sent SIGINT."""

import json
import os
import signal
import subprocess
import sys
import time

def interrupted(script, arg, ready, wait):
    """Runs `script` with `arg` in a fresh interpreter, waits for it to print `ready`, lets it run
    `wait` seconds more, sends SIGINT; returns its stdout, its exit status and how long it took to
    stop after the signal."""
    p = subprocess.Popen([sys.executable, "-c", script, arg], stdout=subprocess.PIPE, text=True,
                         env=os.environ.copy())
    assert p.stdout.readline().strip() == ready
    time.sleep(wait)
    started = time.monotonic()
    p.send_signal(signal.SIGINT)
    out, _ = p.communicate(timeout=60)
    return out, p.returncode, time.monotonic() - started


SCRIPT = r"""
import json, sys, numpy as np, ala
scene = ala.Scene.load(sys.argv[1])
print("loaded", flush=True)
try:
    ala.render(scene, "path", width=128, height=128, spp=512, threads=1)
    print(json.dumps({"finished": True}))
except KeyboardInterrupt as e:
    r = e.result
    rows_lit = int(np.count_nonzero(r.image.reshape(128, -1).max(axis=1) > 0))
    print(json.dumps({"finished": False, "partial": r.partial, "stats_partial": r.stats.get("partial"),
                      "tiles_done": r.stats.get("tiles_done"), "tiles_total": r.stats.get("tiles_total"),
                      "rows_lit": rows_lit}))
"""


def test_ctrl_c_stops_the_render_with_the_partial_image(cornell):
    out, returncode, stopped_in = interrupted(SCRIPT, cornell, "loaded", 1.0)
    result = json.loads(out.strip().splitlines()[-1])
    assert result["finished"] is False
    assert result["partial"] is True and result["stats_partial"] is True
    assert 0 < result["tiles_done"] < result["tiles_total"]
    assert 0 < result["rows_lit"] < 128
    assert stopped_in < 20
    assert returncode == 0


RUN_SCRIPT = r"""
import sys
from ala.framework import Model, Simulation
sim = Simulation(Model.load(sys.argv[1]), seed=7, threads=1)
sim.initialise()
print("initialised", flush=True)
try:
    sim.run(10**7)
    print("finished")
except KeyboardInterrupt:
    stopped_at = sim.step_count
    sim.step()  # the simulation is whole: it steps on
    print("interrupted", stopped_at, sim.step_count)
"""


def test_ctrl_c_stops_a_run_after_the_step_under_way(source):
    model = str(source / "framework" / "examples" / "sir_expressions.json")
    out, _, _ = interrupted(RUN_SCRIPT, model, "initialised", 0.5)
    word, stopped_at, after = out.split()
    assert word == "interrupted" and 0 < int(stopped_at) < 10**7 and int(after) == int(stopped_at) + 1


SWARM_SCRIPT = r"""
import sys, ala
sw = ala.Swarm(ala.Scene.load(sys.argv[1]), agents=2000000, threads=1)
print("made", flush=True)
try:
    sw.step()
    print("finished")
except KeyboardInterrupt:
    try:
        sw.agents
    except RuntimeError as e:
        print(e)
"""


def test_ctrl_c_stops_a_swarm_phase(cornell):
    out, _, _ = interrupted(SWARM_SCRIPT, cornell, "made", 0.5)
    assert out.strip() == "this swarm's cast phase was interrupted: make a new swarm"
