"""Autonomous Lighting Agents from Python: scenes, renders, the ALA swarm and its oracles, and
the agent runtime's simulations (ala.framework), over the same code as the `ala` program.

    import ala
    scene = ala.Scene.load("scenes/cornell-box.json")
    r = ala.render(scene, "pm", width=64, height=64, spp=4)
    r.image          # float32, height x width x 3: the pixels of the EXR `ala render` writes
    r.stats          # the dict `ala render --stats` writes

See docs/python.md.
"""

from ._ala import (  # noqa: F401  (re-exported)
    InputError,
    Oracles,
    RenderResult,
    Scene,
    SceneError,
    Sensors,
    Swarm,
    compare,
    read_image,
    render,
    write_exr,
    write_png,
)
from . import framework  # noqa: F401

__all__ = [
    "InputError",
    "Oracles",
    "RenderResult",
    "Scene",
    "SceneError",
    "Sensors",
    "Swarm",
    "compare",
    "framework",
    "read_image",
    "render",
    "write_exr",
    "write_png",
]
