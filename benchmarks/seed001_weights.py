"""Print an evolved avoidance network's weights as the YAML of a fixed ``mlp`` generator.

The behaviour-switching paper evolves obstacle avoidance first, alone (R9's first stage,
``experiments/r9_avoid_10.yaml``), then keeps it fixed while the switch evolves. This copies
the champion's 57 weights into ``weights:`` of ``experiments/r9_switch*.yaml``::

    python benchmarks/seed001_weights.py runs/r9_avoid_10/seed-0
"""

from __future__ import annotations

import json
import sys
from pathlib import Path


def main(run: str) -> None:
    champion = json.loads((Path(run) / "champion.json").read_text())
    module = champion["controller"]["modules"][0]
    weights = [round(float(w), 4) for w in module["generator_params"]]
    rows = [", ".join(f"{w:g}" for w in weights[i:i + 9]) for i in range(0, len(weights), 9)]
    print(f"# {run}: fitness {champion['fitness']:.4f} (generation "
          f"{champion['found_in_generation']})")
    print("weights: [" + ",\n          ".join(rows) + "]")


if __name__ == "__main__":
    main(sys.argv[1])
