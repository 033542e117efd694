"""Reading a scene's occupancy-grid map (``map:``): a ROS ``map_server`` YAML file, or inline.

Errors point into the file they are in: a bad key of the map file is reported at its line in
the map file (``office.yaml:4: free_thresh: …``), a map file that is not there at the scene's
``map`` key. The image is read here once, so a missing or unreadable image is a one-line error
at the ``image`` key instead of a traceback when an engine first builds the world.
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

from evosub.errors import Source
from evosub.spec.reader import load
from evosub.worlds.grid import MapSpec


def resolve_map(ref: str | MapSpec, base: Path, source: Source, key: tuple) -> MapSpec:
    """The map ``ref`` names (a path relative to ``base``, the scene's folder) or spells out,
    with its image as an absolute path and its cells read."""
    if isinstance(ref, MapSpec):
        spec, where, folder, image_key = ref, source, base, (*key, "image")
    else:
        path = Path(ref) if Path(ref).is_absolute() else base / ref
        if not path.is_file():
            raise source.error(key, f"map file {str(path)!r} does not exist (expected a ROS "
                                    "map_server YAML file, relative to the scene file)")
        spec, where = load(MapSpec, path)
        folder, image_key = path.parent, ("image",)
    image = Path(spec.image) if Path(spec.image).is_absolute() else folder / spec.image
    if not image.is_file():
        raise where.error(image_key, f"image file {str(image)!r} does not exist (expected a "
                                     "PGM or PNG, relative to the map file)")
    resolved = replace(spec, image=str(image.resolve()))
    try:
        resolved.grid  # noqa: B018 - read now, so a bad image is an error with its line
    except ValueError as exc:
        raise where.error(image_key, str(exc)) from None
    return resolved
