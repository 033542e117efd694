"""Small maps and fleet scenes written by hand, for the fleet world's and map loader's tests."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from evosub.spec.fleets import load_fleet
from evosub.worlds.fleet import FleetScene

ROOT = Path(__file__).resolve().parents[2]


def write_map(folder: Path, solid: np.ndarray, resolution: float, origin=(0.0, 0.0),
              name: str = "room", extra: str = "") -> Path:
    """A ROS map (PGM + YAML) whose occupied pixels are ``solid`` (image rows: top first)."""
    img = np.where(solid, 0, 254).astype(np.uint8)
    header = f"P5\n{img.shape[1]} {img.shape[0]}\n255\n".encode()
    (folder / f"{name}.pgm").write_bytes(header + img.tobytes())
    path = folder / f"{name}.yaml"
    path.write_text(f"image: {name}.pgm\nresolution: {resolution}\n"
                    f"origin: [{origin[0]}, {origin[1]}, 0.0]\nnegate: 0\n"
                    f"occupied_thresh: 0.65\nfree_thresh: 0.196\n{extra}")
    return path


def walled(nx: int, ny: int) -> np.ndarray:
    """An ``ny`` x ``nx`` image with a one-pixel wall all round."""
    solid = np.zeros((ny, nx), dtype=bool)
    solid[[0, -1], :] = True
    solid[:, [0, -1]] = True
    return solid


def fleet(folder: Path, solid: np.ndarray, resolution: float, body: str) -> FleetScene:
    """A fleet scene on the map ``solid``; ``body`` is the rest of the YAML (teams …)."""
    write_map(folder, solid, resolution)
    path = folder / "fleet.yaml"
    path.write_text(f"name: test\nmap: room.yaml\n{body}")
    scene, _ = load_fleet(path)
    return scene


def commands(batch: int, robots: int, steer: int = 2, throttle: int = 2) -> dict:
    """Every robot commanded one steering and one throttle choice, memory outputs 0."""
    out = {"steering": np.zeros((batch, robots, 5)), "throttle": np.zeros((batch, robots, 3)),
           "memory": np.zeros((batch, robots, 2))}
    out["steering"][..., steer] = 1.0
    out["throttle"][..., throttle] = 1.0
    return out
