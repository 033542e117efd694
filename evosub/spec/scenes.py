"""Reading scene files, by stock name or by path, and building worlds from them."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

from evosub.errors import Source, SpecError
from evosub.robots.model import RobotModel
from evosub.spec.maps import resolve_map
from evosub.spec.reader import load
from evosub.spec.stock import find, stock_names, stock_path, unknown_stock
from evosub.worlds.engines import DEFAULT_ENGINE, make_world
from evosub.worlds.protocol import World
from evosub.worlds.scene import SceneSpec, check_scene


def stock_scenes() -> list[str]:
    """The names of the scenes shipped in ``worlds/scenes``."""
    return stock_names("scene")


def scene_path(name_or_path: str | Path) -> Path:
    """A stock scene's file, or the given path if it names a file."""
    return find("scene", name_or_path)


def resolve_model(ref: str | RobotModel, base: Path, source: Source, key: tuple) -> RobotModel:
    """A robot model from a stock name, a YAML path (relative to the scene) or inline."""
    if isinstance(ref, RobotModel):
        return ref
    path = Path(ref)
    if path.suffix not in (".yaml", ".yml"):
        stock = stock_path("robot model", ref)
        if stock is None:
            raise source.error(key, unknown_stock("robot model", ref))
        path = stock
    elif not path.is_absolute():
        path = base / path
    if not path.is_file():
        raise source.error(key, f"robot model file {str(path)!r} does not exist")
    model, _ = load(RobotModel, path)
    return model


def load_scene(name_or_path: str | Path) -> tuple[SceneSpec, list[RobotModel], Source]:
    """Read, resolve and check a scene; every problem is a :class:`SpecError`."""
    path = scene_path(name_or_path)
    scene, source = load(SceneSpec, path)
    if scene.map is not None:
        scene = replace(scene, map=resolve_map(scene.map, path.parent, source, ("map",)))
    models = [
        resolve_model(r.model, path.parent, source, ("robots", i, "model"))
        for i, r in enumerate(scene.robots)
    ]
    check_scene(scene, models, source)
    robots = tuple(replace(r, model=m) for r, m in zip(scene.robots, models))
    return replace(scene, robots=robots), models, source


def load_world(
    name_or_path: str | Path, batch: int = 1, engine: str = DEFAULT_ENGINE
) -> World:
    """``batch`` copies of a stock scene (by name) or of a scene file, on ``engine``.

    Raises:
        SpecError: the file is bad (``FILE:LINE: key: what is wrong``).
    """
    scene, _, _ = load_scene(name_or_path)
    return make_world(scene, batch, engine)


__all__ = ["SpecError", "load_scene", "load_world", "resolve_model", "scene_path", "stock_scenes"]
