"""ala.Swarm: the ALA phases stepped from Python, the agents and sensors as views, the networks
as edge arrays, the oracles over arrays, and the image of `--integrator ala` rendered with it."""

import numpy as np
import pytest

import ala
from conftest import run_ala

AGENTS = 1500


def test_a_swarm_stepped_from_python_renders_the_image_of_integrator_ala(cornell, tmp_path):
    run_ala("render", cornell, "--integrator", "ala", "--agents", AGENTS, "--photons", 20000, "--width", 16,
            "--height", 16, "--spp", 2, "--threads", 2, "-o", tmp_path / "cli.exr", "--quiet")
    scene = ala.Scene.load(cornell)
    sw = ala.Swarm(scene, agents=AGENTS, threads=2)
    assert sw.phases == ["cast", "network", "deploy"]
    assert sw.step() == "cast"
    sw.run(until="network")
    assert sw.completed == 2
    sw.run(until="cast")  # ran already: nothing to do
    assert sw.completed == 2
    sw.run()
    assert sw.step() is None
    r = ala.render(scene, swarm=sw, photons=20000, width=16, height=16, spp=2, threads=2)
    ala.write_exr(tmp_path / "py.exr", r.image)
    assert (tmp_path / "py.exr").read_bytes() == (tmp_path / "cli.exr").read_bytes()
    with pytest.raises(RuntimeError, match="rendered"):
        sw.agents


def test_agents_sensors_and_networks(cornell):
    sw = ala.Swarm(ala.Scene.load(cornell), agents=AGENTS, threads=2)
    sw.run(until="cast")
    position = sw.agents["position"]
    assert position.ndim == 2 and position.shape[1] == 3 and len(position) >= AGENTS // 2
    sw.run()
    assert set(sw.sensors.keys()) >= {"irradiance", "penumbra"}
    irr = sw.sensors["irradiance"]
    n = len(irr["owner"])
    assert n > 0 and irr["position"].shape == (n, 3) and irr["value"].shape == (n,)
    assert irr["direct"].shape == (n, 3) and np.all(np.isfinite(irr["value"]))
    irr["value"][0] = 12.5  # a view of the sensor table
    assert sw.sensors["irradiance"]["value"][0] == 12.5
    net = sw.network("proximity")
    assert len(net["source"]) == len(net["target"]) > 0
    assert net["source"].max() < len(position) and np.all(net["weight"] >= 0)
    with pytest.raises(ValueError, match="until"):
        sw.run(until="render")


def test_the_oracles_answer_arrays(cornell):
    sw = ala.Swarm(ala.Scene.load(cornell), agents=AGENTS, threads=2)
    with pytest.raises(RuntimeError, match="deployed"):
        sw.oracle.shadow(np.zeros((1, 3)))
    sw.run()
    p = np.array(sw.agents["position"])
    n = np.array(sw.agents["normal"])
    answers = sw.oracle.shadow(p, light=0, normals=n)
    assert answers.shape == (len(p),) and set(np.unique(answers)) <= {0, 1, 2}
    assert np.count_nonzero(answers) > 0
    assert np.array_equal(sw.oracle.shadow(p), answers)  # the agents' own normals
    e = sw.oracle.irradiance(p[:200], n[:200])
    assert e.shape == (200, 3) and np.all(np.isfinite(e)) and np.all(e >= 0) and e.max() > 0
    assert np.array_equal(sw.oracle.irradiance(p[:200], n[:200]), e)
    with pytest.raises(ValueError, match="light"):
        sw.oracle.shadow(p, light=5)
