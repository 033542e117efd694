"""Generate ``worlds/maps/office.pgm`` + ``office.yaml``: a seeded office floor for the eight-robot
ESP world (the ESP robots paper, docs/references.md).

The paper's map came from a laser scan of a computer-science building: about 90 x 50 m of
drivable corridors at 0.125 m per pixel. That scan is not available, so this script draws a
comparable floor at the same scale: an outer ring corridor, cross corridors of 2-3 m, blocks of
offices (3-5 m wide) with 1 m doors onto the corridors, two open labs, and the ragged wall edges
a laser scan leaves (single pixels flipped along the walls). Everything random comes from one
``numpy`` Generator seeded on the command line, so the same seed writes the same bytes.

    python tools/office_map.py --seed 0 --out worlds/maps

The image is ROS ``map_server``'s trinary convention: 254 free, 0 occupied, 205 unknown (the
inside of the walls' thick outer shell, which a scan would never see).
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

RES = 0.125  # metres per pixel, as the paper's map
WIDTH_M, HEIGHT_M = 92.0, 52.0  # the image: a 1 m shell around a 90 x 50 m floor
FREE, OCCUPIED, UNKNOWN = 254, 0, 205
WALL = 2  # pixels: 0.25 m interior walls


def px(metres: float) -> int:
    return int(round(metres / RES))


def carve(img: np.ndarray, x0: float, y0: float, x1: float, y1: float) -> None:
    """Free the rectangle [x0, x1] x [y0, y1] (metres, y up; the image's row 0 is the top)."""
    rows = img.shape[0]
    img[rows - px(y1) : rows - px(y0), px(x0) : px(x1)] = FREE


def office(seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    img = np.full((px(HEIGHT_M), px(WIDTH_M)), OCCUPIED, dtype=np.uint8)
    img[:, :] = OCCUPIED
    x_min, y_min, x_max, y_max = 1.0, 1.0, WIDTH_M - 1.0, HEIGHT_M - 1.0
    ring = 2.5
    # the ring corridor
    carve(img, x_min, y_min, x_max, y_min + ring)
    carve(img, x_min, y_max - ring, x_max, y_max)
    carve(img, x_min, y_min, x_min + ring, y_max)
    carve(img, x_max - ring, y_min, x_max, y_max)
    # cross corridors: three north-south, one east-west, each 2-3 m wide
    xs = [x_min + ring + (x_max - x_min - 2 * ring) * f for f in (0.26, 0.5, 0.74)]
    xs = [x + rng.uniform(-3, 3) for x in xs]
    ys = [(y_min + y_max) / 2 + rng.uniform(-3, 3)]
    vertical = [(x, rng.uniform(2.0, 3.0)) for x in xs]
    horizontal = [(y, rng.uniform(2.0, 3.0)) for y in ys]
    for x, w in vertical:
        carve(img, x - w / 2, y_min, x + w / 2, y_max)
    for y, w in horizontal:
        carve(img, x_min, y - w / 2, x_max, y + w / 2)
    # blocks between corridors, filled with offices or an open lab
    cols = [x_min + ring] + [v for x, w in vertical for v in (x - w / 2, x + w / 2)] + [
        x_max - ring]
    rows_ = [y_min + ring] + [v for y, w in horizontal for v in (y - w / 2, y + w / 2)] + [
        y_max - ring]
    blocks = [(cols[i], rows_[j], cols[i + 1], rows_[j + 1])
              for i in range(0, len(cols), 2) for j in range(0, len(rows_), 2)]
    labs = set(rng.choice(len(blocks), size=2, replace=False).tolist())
    wall = WALL * RES
    for b, (bx0, by0, bx1, by1) in enumerate(blocks):
        if b in labs:  # an open lab: one room, doors on both long sides, a few benches
            carve(img, bx0 + wall, by0 + wall, bx1 - wall, by1 - wall)
            for y in (by0, by1 - wall):
                for _ in range(2):
                    d = rng.uniform(bx0 + 2, bx1 - 3)
                    carve(img, d, y, d + 1.0, y + wall)
            for _ in range(3):
                cx, cy = rng.uniform(bx0 + 3, bx1 - 3), rng.uniform(by0 + 3, by1 - 3)
                rows = img.shape[0]
                img[rows - px(cy + 0.4) : rows - px(cy - 0.4), px(cx - 1.0) : px(cx + 1.0)] = (
                    OCCUPIED)
            continue
        # two rows of offices back to back, each opening onto the corridor beside it
        mid = (by0 + by1) / 2
        x = bx0 + wall
        while x < bx1 - wall - 2.5:
            w = min(rng.uniform(3.0, 5.0), bx1 - wall - x)
            if bx1 - wall - (x + w) < 2.5:
                w = bx1 - wall - x
            for lo, hi, door_y in ((by0 + wall, mid - wall / 2, by0),
                                   (mid + wall / 2, by1 - wall, by1 - wall)):
                carve(img, x, lo, x + w - wall, hi)
                d = x + rng.uniform(0.3, max(w - wall - 1.3, 0.31))
                carve(img, d, door_y, d + 1.0, door_y + wall)
            x += w
    # the ragged edges of a scan: flip single wall pixels next to free space, only where the
    # wall is at least three pixels thick (a thin office wall never gets a hole)
    solid = np.pad(img != FREE, 2, constant_values=True)
    ny, nx = img.shape

    def shifted(dy: int, dx: int) -> np.ndarray:
        return solid[2 + dy : 2 + dy + ny, 2 + dx : 2 + dx + nx]

    core = shifted(0, 0)
    flip = np.zeros_like(core)
    for dy, dx in ((0, 1), (0, -1), (1, 0), (-1, 0)):
        flip |= core & ~shifted(dy, dx) & shifted(-2 * dy, -2 * dx)
    img[flip & (rng.random(img.shape) < 0.05)] = FREE
    # the shell a scan never sees is unknown, not wall
    img[: px(0.5), :] = UNKNOWN
    img[-px(0.5) :, :] = UNKNOWN
    img[:, : px(0.5)] = UNKNOWN
    img[:, -px(0.5) :] = UNKNOWN
    return img


def write_pgm(path: Path, img: np.ndarray) -> None:
    header = f"P5\n# evosub tools/office_map.py\n{img.shape[1]} {img.shape[0]}\n255\n"
    path.write_bytes(header.encode("ascii") + img.tobytes())


MAP_YAML = """\
# An office floor comparable to the ESP robots paper's 90 x 50 m scanned map,
# generated by tools/office_map.py --seed {seed} (see that file). ROS map_server format.
image: office.pgm
resolution: {res}
origin: [0.0, 0.0, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
"""


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--out", type=Path, default=Path("worlds/maps"))
    args = parser.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    img = office(args.seed)
    write_pgm(args.out / "office.pgm", img)
    (args.out / "office.yaml").write_text(MAP_YAML.format(seed=args.seed, res=RES))
    free = (img == FREE).mean() * img.size * RES**2
    print(f"wrote {args.out / 'office.pgm'} ({img.shape[1]} x {img.shape[0]} px, "
          f"{img.shape[1] * RES:g} x {img.shape[0] * RES:g} m, {free:.0f} m2 free)")


if __name__ == "__main__":
    main()
