"""R2's per-run table (docs/results/README.md, R2): training, the champion's validation, and its
20 fresh pybullet episodes (``evosub assess DIR --episodes 20``), for a sweep's ten run folders.

Usage: ``python benchmarks/r2_table.py ROOT`` — ROOT holds ``seed-S/`` (a sweep) or
``robust-seedS/`` (the committed copies in docs/results/r2), S = 0..9.
"""
import csv
import json
import sys
from pathlib import Path

root = Path(sys.argv[1])
rows = []
for s in range(10):
    d = root / (f"seed-{s}" if (root / f"seed-{s}").is_dir() else f"robust-seed{s}")
    m = list(csv.DictReader((d / "metrics.csv").open()))
    st1 = [r for r in m if r["stage"] == "recharge"]
    st2 = [r for r in m if r["stage"] == "collect"]
    best2 = [float(r["best"]) for r in st2]
    first = next((i for i, b in enumerate(best2) if b > 1.5), None)
    ch = json.loads((d / "champion.json").read_text())
    bv = (ch["fitness"], ch["found_in_generation"])
    assessed = json.loads((d / "assess.json").read_text()) if (d / "assess.json").exists() else {}
    a, pe = assessed.get("summary"), assessed.get("per_episode", [])
    above = sum(e["fitness"] > 1.5 for e in pe)
    bestep = max((e["fitness"] for e in pe), default=float("nan"))
    s1 = max(float(r["best"]) for r in st1)
    line = (f"| seed {s} | {s1:.3f} | {best2[0]:.2f} → {best2[-1]:.2f} (max {max(best2):.2f}) | "
            f"{float(st2[0]['mean']):.2f} → {float(st2[-1]['mean']):.2f} | "
            f"{'gen ' + str(first) if first is not None else 'no'} | {bv[0]:.2f} (gen {bv[1]}) | ")
    if a:
        line += (f"{a['fitness']['mean']:.3f} ± {a['fitness']['sd']:.3f} | "
                 f"{above} of 20 (best {bestep:.2f}) | "
                 f"{a['objects_grasped']['mean']:.2f} / {a['objects_outside']['mean']:.2f} | "
                 f"{a['full_recharges']['mean']:.2f} | {a['charger_share']['mean']*100:.0f} % |")
        rows.append(a["fitness"]["mean"])
    print(line)
if rows:
    import statistics
    print(f"champions: mean {statistics.mean(rows):.3f}, median {statistics.median(rows):.3f}, "
          f"{sum(r >= 1.5 for r in rows)} of {len(rows)} at or above 1.5, best {max(rows):.3f}")
