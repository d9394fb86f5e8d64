# Type stubs of the package ala (the compiled module _ala, re-exported); docs/python.md.
import os
from typing import Any, Iterable, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

from . import framework as framework

_Path = Union[str, os.PathLike[str]]
_Image = Union[npt.ArrayLike, "RenderResult", _Path]

class InputError(ValueError):
    """A bad input file: the file, the JSON path and the message."""

    file: str
    path: str
    message: str

class SceneError(InputError):
    """A bad scene (Scene.load, Scene.from_dict)."""

class Scene:
    @staticmethod
    def load(path: _Path) -> Scene: ...
    @staticmethod
    def from_dict(d: dict[str, Any], name: str = "<dict>", base_dir: str = ".") -> Scene: ...
    def info(self) -> dict[str, Any]: ...
    @property
    def width(self) -> int: ...
    @property
    def height(self) -> int: ...
    @property
    def path(self) -> Optional[str]: ...

class RenderResult:
    @property
    def image(self) -> npt.NDArray[np.float32]: ...
    @property
    def aov(self) -> dict[str, npt.NDArray[np.float32]]: ...
    @property
    def aov_channels(self) -> dict[str, list[str]]: ...
    @property
    def stats(self) -> dict[str, Any]: ...
    @property
    def partial(self) -> bool: ...

def render(
    scene: Scene,
    integrator: Optional[str] = None,
    *,
    spp: Optional[int] = None,
    width: Optional[int] = None,
    height: Optional[int] = None,
    threads: int = 0,
    seed: Optional[int] = None,
    agents: Optional[int] = None,
    photons: Optional[int] = None,
    aov: Optional[Sequence[str]] = None,
    max_depth: Optional[int] = None,
    crop: Optional[tuple[int, int, int, int]] = None,
    swarm: Optional[Swarm] = None,
    progress: bool = False,
) -> RenderResult: ...
def compare(test: _Image, reference: _Image) -> dict[str, Union[float, int]]: ...
def write_exr(path: _Path, image: _Image) -> None: ...
def write_png(path: _Path, image: _Image) -> None: ...
def read_image(path: _Path) -> npt.NDArray[np.float32]: ...

class Sensors:
    def __getitem__(self, kind: str) -> dict[str, npt.NDArray[Any]]: ...
    def keys(self) -> list[str]: ...

class Oracles:
    def shadow(
        self, points: npt.ArrayLike, light: int = 0, normals: Optional[npt.ArrayLike] = None
    ) -> npt.NDArray[np.int8]: ...
    def irradiance(self, points: npt.ArrayLike, normals: npt.ArrayLike, seed: int = 0) -> npt.NDArray[np.float32]: ...

class Swarm:
    def __init__(
        self,
        scene: Scene,
        agents: Optional[int] = None,
        seed: Optional[int] = None,
        threads: int = 0,
        deploy: str = "all",
    ) -> None: ...
    def step(self) -> Optional[str]: ...
    def run(self, until: Optional[str] = None) -> None: ...
    @property
    def phases(self) -> list[str]: ...
    @property
    def completed(self) -> int: ...
    @property
    def agents(self) -> framework.Agents: ...
    @property
    def sensors(self) -> Sensors: ...
    def network(self, name: str) -> dict[str, Any]: ...
    @property
    def oracle(self) -> Oracles: ...

__all__: list[str]
