"""ala.framework against `ala run`: the same checkpoint bytes, views that are the columns."""

import numpy as np
import pytest

from ala.framework import Model, Simulation
import ala
from conftest import run_ala


def model(source, name):
    return str(source / "framework" / "examples" / f"{name}.json")


@pytest.mark.parametrize("name, threads", [("sir_expressions", 2), ("sir", 1), ("flocking", 2)])
def test_a_simulation_stepped_from_python_checkpoints_the_bytes_of_ala_run(source, tmp_path, name, threads):
    run_ala("run", model(source, name), "--steps", 12, "--seed", 7, "--threads", threads,
            "--checkpoint", tmp_path / "cli.ckpt")
    sim = Simulation(Model.load(model(source, name)), seed=7, threads=threads)
    sim.run(5)
    for _ in range(7):
        sim.step()
    assert sim.step_count == 12
    sim.checkpoint(tmp_path / "py.ckpt")  # a str or an os.PathLike
    assert (tmp_path / "py.ckpt").read_bytes() == (tmp_path / "cli.ckpt").read_bytes()


def test_resume_continues_to_the_same_bytes(source, tmp_path):
    m = Model.load(model(source, "sir_expressions"))
    whole = Simulation(m, seed=3, threads=2)
    whole.run(10)
    whole.checkpoint(str(tmp_path / "whole.ckpt"))
    half = Simulation(m, seed=3, threads=1)
    half.run(4)
    half.checkpoint(str(tmp_path / "half.ckpt"))
    resumed = Simulation(m, seed=0, threads=2)
    resumed.resume(str(tmp_path / "half.ckpt"))
    assert resumed.step_count == 4 and resumed.seed == 3
    resumed.run(6)
    resumed.checkpoint(str(tmp_path / "resumed.ckpt"))
    assert (tmp_path / "resumed.ckpt").read_bytes() == (tmp_path / "whole.ckpt").read_bytes()


def test_writing_a_view_writes_the_simulation(source):
    sim = Simulation(Model.load(model(source, "sir_expressions")), seed=7, threads=2)
    sim.initialise()
    people = sim.agents["Person"]
    state = people["state"]
    assert state.dtype == np.int32 and len(state) == len(people) == 3000
    before = sim.reductions()["Person.state.mean"]
    susceptible = np.flatnonzero(state == 0)[:30]
    state[susceptible] = 1  # infected
    assert sim.reductions()["Person.state.mean"] == pytest.approx(before + 30 / 3000)
    again = sim.agents["Person"]["state"]
    assert np.shares_memory(state, again)
    position = people["position"]
    assert position.shape == (3000, 3) and position.dtype == np.float32
    position[0] = (1.5, 2.5, 3.5)
    assert tuple(sim.agents["Person"]["position"][0]) == (1.5, 2.5, 3.5)
    assert list(people.ids[:3]) == [0, 1, 2] and not people.ids.flags.writeable
    # The written infections spread: the run differs from an untouched one.
    untouched = Simulation(Model.load(model(source, "sir_expressions")), seed=7, threads=2)
    sim.run(5)
    untouched.run(5)
    assert sim.reductions()["Person.state.mean"] != untouched.reductions()["Person.state.mean"]


def test_the_reductions_as_arrays(source):
    sim = Simulation(Model.load(model(source, "sir_expressions")), seed=7, threads=2)
    curves = sim.run(8, reductions=True)
    assert list(curves["step"]) == list(range(9))
    assert np.all(curves["Person.count"] == 3000)
    assert curves["Person.state.mean"][-1] == pytest.approx(sim.reductions()["Person.state.mean"])


def test_model_errors_name_the_file_and_json_path(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text('{"model": "m", "agents": [{"name": "A", "population": -1, "variables": []}]}')
    with pytest.raises(ala.InputError) as e:
        Model.load(str(bad))
    assert e.value.file == str(bad) and e.value.path.startswith("agents[0]")
    assert str(e.value) in run_ala("run", bad, "--steps", 1, check=False).stderr


def test_a_model_from_a_dict_runs_as_its_file(source, tmp_path):
    import json
    d = json.loads(open(model(source, "sir_expressions")).read())
    a = Simulation(Model.from_dict(d), seed=5, threads=2)
    b = Simulation(Model.load(model(source, "sir_expressions")), seed=5, threads=2)
    a.run(6)
    b.run(6)
    a.checkpoint(tmp_path / "a.ckpt")
    b.checkpoint(tmp_path / "b.ckpt")
    assert (tmp_path / "a.ckpt").read_bytes() == (tmp_path / "b.ckpt").read_bytes()
    d["agents"][0]["population"] = "many"
    with pytest.raises(ala.InputError) as e:
        Model.from_dict(d, name="sweep")
    assert e.value.file == "sweep" and e.value.path == "agents[0].population"
