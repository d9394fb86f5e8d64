"""ala.Scene, ala.render and the image functions against the `ala` program: the same bytes, the
same figures, the same errors."""

import json
import threading
import time

import numpy as np
import pytest

import ala
from conftest import run_ala, run_ala_json

SMALL = dict(width=24, height=16, spp=2, threads=2, seed=3)


def cli_render(scene, out, integrator, **extra):
    args = ["render", scene, "--integrator", integrator, "--width", SMALL["width"], "--height", SMALL["height"],
            "--spp", SMALL["spp"], "--threads", SMALL["threads"], "--seed", SMALL["seed"], "-o", out, "--quiet"]
    for key, value in extra.items():
        args += [f"--{key}", value]
    run_ala(*args)


@pytest.mark.parametrize("integrator, counts", [("path", {}), ("pm", {"photons": 20000}),
                                                ("ala", {"agents": 2000, "photons": 20000})])
def test_the_image_is_the_exr_of_ala_render_byte_for_byte(cornell, tmp_path, integrator, counts):
    cli_render(cornell, tmp_path / "cli.exr", integrator, stats=tmp_path / "cli.json", **counts)
    r = ala.render(ala.Scene.load(cornell), integrator, **SMALL, **counts)
    assert r.image.dtype == np.float32 and r.image.shape == (16, 24, 3)
    assert not r.partial
    assert r.image.tobytes() == ala.read_image(tmp_path / "cli.exr").tobytes()
    ala.write_exr(tmp_path / "py.exr", r.image)
    assert (tmp_path / "py.exr").read_bytes() == (tmp_path / "cli.exr").read_bytes()
    ala.write_png(tmp_path / "py.png", r)
    assert (tmp_path / "py.png").read_bytes() == (tmp_path / "cli.png").read_bytes()
    stats = json.loads((tmp_path / "cli.json").read_text())
    assert set(r.stats) == set(stats)
    assert r.stats["settings"] == stats["settings"]
    rays = {k: v for k, v in r.stats["rays"].items() if k != "per_second"}
    assert rays == {k: v for k, v in stats["rays"].items() if k != "per_second"}


def test_aov_layers_are_arrays_of_the_exr_layers(cornell):
    r = ala.render(ala.Scene.load(cornell), "path", aov=["albedo", "depth"], **SMALL)
    assert r.aov["albedo"].shape == (16, 24, 3) and r.aov["depth"].shape == (16, 24, 1)
    assert r.aov_channels["albedo"] == ["R", "G", "B"]
    assert 0 < r.aov["albedo"].max() <= 1 and r.aov["depth"].max() > 0
    assert r.stats["aovs"]["layers"] == ["albedo", "depth"]


def test_compare_gives_the_figures_of_ala_compare(cornell, tmp_path):
    scene = ala.Scene.load(cornell)
    a = ala.render(scene, "path", **SMALL)
    b = ala.render(scene, "path", **{**SMALL, "seed": 4})
    ala.write_exr(tmp_path / "a.exr", a.image)
    ala.write_exr(tmp_path / "b.exr", b.image)
    figures = run_ala_json("compare", tmp_path / "a.exr", tmp_path / "b.exr")
    assert ala.compare(a.image, b.image) == figures
    assert ala.compare(tmp_path / "a.exr", b) == figures
    assert ala.compare(a, a)["rmse"] == 0
    with pytest.raises(ValueError):
        ala.compare(a.image, a.image[:8])


def test_info_is_what_ala_info_prints(cornell):
    # Embree's BVH bytes vary from one build of it to the next (its threads' allocations).
    ours, theirs = ala.Scene.load(cornell).info(), run_ala_json("info", cornell)
    assert ours.pop("bvh_bytes") > 0 and theirs.pop("bvh_bytes") > 0
    assert ours == theirs


def test_a_scene_from_a_dict_renders_as_its_file(cornell, source):
    d = json.loads(open(cornell).read())
    scene = ala.Scene.from_dict(d, base_dir=str(source / "scenes"))
    info = scene.info()
    assert info["scene"] is None and info["fingerprint"] is None
    varying = ("scene", "fingerprint", "bvh_bytes")  # Embree's BVH bytes vary from build to build
    assert {k: v for k, v in info.items() if k not in varying} == \
        {k: v for k, v in ala.Scene.load(cornell).info().items() if k not in varying}
    a = ala.render(scene, "path", **SMALL)
    b = ala.render(ala.Scene.load(cornell), "path", **SMALL)
    assert a.image.tobytes() == b.image.tobytes()


def test_scene_errors_carry_the_json_path_as_the_program_reports_them(cornell, source, tmp_path):
    d = json.loads(open(cornell).read())
    d["film"]["width"] = 0
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps(d))
    with pytest.raises(ala.SceneError) as e:
        ala.Scene.load(str(bad))
    assert e.value.file == str(bad) and e.value.path == "film.width"
    assert str(e.value) in run_ala("info", bad, check=False).stderr
    with pytest.raises(ala.SceneError) as e:
        ala.Scene.from_dict(d, name="my scene")
    assert (e.value.file, e.value.path) == ("my scene", "film.width")
    assert e.value.message == str(e.value).split(": ", 2)[2]
    d["film"]["width"] = 16
    d["materialz"] = []
    with pytest.raises(ala.SceneError, match="materialz"):
        ala.Scene.from_dict(d, base_dir=str(source / "scenes"))
    assert isinstance(e.value, ala.InputError) and isinstance(e.value, ValueError)


def test_render_errors_are_the_programs(cornell):
    scene = ala.Scene.load(cornell)
    with pytest.raises(RuntimeError, match="--agents: the path integrator casts no agents"):
        ala.render(scene, "path", agents=10)
    with pytest.raises(ValueError, match="unknown|known"):
        ala.render(scene, "nope")
    with pytest.raises(RuntimeError, match="--crop"):
        ala.render(scene, "path", crop=(0, 0, 99, 99), **SMALL)


def test_the_gil_is_released_while_rendering(cornell):
    scene = ala.Scene.load(cornell)
    t = threading.Thread(target=ala.render, args=(scene, "path"),
                         kwargs=dict(width=64, height=64, spp=16, threads=1))
    wakeups = 0
    t.start()
    while t.is_alive():
        time.sleep(0.002)  # needs the GIL back to return: it would wait for the whole render
        wakeups += 1
    t.join()
    assert wakeups > 20
