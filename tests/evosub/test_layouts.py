"""Generated held-out coverage layouts: valid scenes of the three kinds, the same for a seed."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from evosub.spec.layouts import KINDS, write_layouts
from evosub.spec.scenes import load_scene


def test_layouts_are_valid_scenes_of_every_kind_and_depend_on_the_seed_alone(
    tmp_path: Path,
) -> None:
    paths = write_layouts(tmp_path / "a", 6, seed=3)
    again = write_layouts(tmp_path / "b", 6, seed=3)
    other = write_layouts(tmp_path / "c", 6, seed=4)
    assert [p.read_text() for p in paths] == [p.read_text() for p in again]
    assert [p.read_text() for p in paths] != [p.read_text() for p in other]
    for k, path in enumerate(paths):
        scene, _, _ = load_scene(path)  # the scene checks: start free, walls inside
        assert scene.name.endswith(KINDS[k % 3])
        assert np.allclose(scene.robots[0].pose[:2], (-1.3, 1.3))
        x = [p[0] for seg in scene.arena.segments() for p in seg]
        assert min(x) == -1.5 and max(x) == 1.5
        assert len(scene.arena.walls) >= 2
