"""R4's report (the evolution-and-learning chapter §1.4): relative performance per condition.

Runs (6 per condition, as the chapter's; a few hours each on the kinematic engine — measure)::

    for c in genetic noise hebb; do for s in 0 1 2 3 4 5; do
      evosub evolve experiments/predator_prey_$c.yaml --seed $s --out runs/r4/$c/seed-$s -q
    done; done

Report::

    python benchmarks/seed003_r4.py runs/r4 --out docs/results/r4 [--ciao-every 5]

For each condition folder ``ROOT/{genetic,noise,hebb}`` (any that exist) and each run in it, it
computes the run's relative-performance index (:func:`evosub.run.ciao.run_index`: predator
population mean above the prey's minus below, over the generations), and prints and writes
``r4.md``: per condition the runs' indices, their mean R̄, the sample standard deviation and the
standard deviation of the sample mean (sd / √runs; the chapter's "standard deviation of the
sample mean σ" beside R̄ = 16.67 / σ 38, 11.66 / σ 32.5, 72 / σ 15.39), and two-tailed
two-sample Student t-tests between the conditions (the chapter: 0.83 between 1 and 2,
p < 0.01 between 3 and either). It also draws, for the run of seed 1 of each condition (the
chapter plots "seed 1 (arbitrarily chosen)"), the population fitness curves beside fig. 1.13
(``r4_fitness_<c>.png``) and the master tournament (``r4_ciao_<c>.png``, every
``--ciao-every``-th generation).
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import numpy as np

from evosub.files import write_text
from evosub.plots.coevolution import ciao_png, population_png
from evosub.run.ciao import master_tournament, run_index
from evosub.run.coevolve import load_run_roles
from evosub.run.folder import RunFolder

CONDITIONS = {"genetic": "1 genetically determined", "noise": "2 adaptive noise",
              "hebb": "3 directional change"}
PAPER = {"genetic": (16.67, 38.0), "noise": (11.66, 32.5), "hebb": (72.0, 15.39)}


def _betacf(a: float, b: float, x: float) -> float:
    """Continued fraction of the regularised incomplete beta function (Lentz's method)."""
    tiny, qab, qap, qam = 1e-300, a + b, a + 1.0, a - 1.0
    c, d = 1.0, 1.0 - qab * x / qap
    d = 1.0 / (d if abs(d) > tiny else tiny)
    h = d
    for m in range(1, 300):
        m2 = 2 * m
        for aa in (m * (b - m) * x / ((qam + m2) * (a + m2)),
                   -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2))):
            d = 1.0 + aa * d
            d = 1.0 / (d if abs(d) > tiny else tiny)
            c = 1.0 + aa / c
            c = c if abs(c) > tiny else tiny
            h *= d * c
        if abs(d * c - 1.0) < 1e-14:
            break
    return h


def incomplete_beta(a: float, b: float, x: float) -> float:
    """I_x(a, b), the regularised incomplete beta function."""
    if x <= 0.0:
        return 0.0
    if x >= 1.0:
        return 1.0
    front = math.exp(math.lgamma(a + b) - math.lgamma(a) - math.lgamma(b)
                     + a * math.log(x) + b * math.log1p(-x))
    if x < (a + 1.0) / (a + b + 2.0):
        return front * _betacf(a, b, x) / a
    return 1.0 - front * _betacf(b, a, 1.0 - x) / b


def t_test(a: np.ndarray, b: np.ndarray) -> tuple[float, float]:
    """Two-tailed two-sample Student t-test (pooled variance): ``(t, p)``."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    na, nb = a.size, b.size
    df = na + nb - 2
    pooled = ((na - 1) * a.var(ddof=1) + (nb - 1) * b.var(ddof=1)) / df
    if pooled == 0:
        return (0.0, 1.0) if a.mean() == b.mean() else (math.inf, 0.0)
    t = float((a.mean() - b.mean()) / math.sqrt(pooled * (1 / na + 1 / nb)))
    return t, incomplete_beta(df / 2.0, 0.5, df / (df + t * t))


def report(root: Path, out: Path, ciao_every: int = 5) -> str:
    out.mkdir(parents=True, exist_ok=True)
    indices: dict[str, np.ndarray] = {}
    lines = ["| condition | runs | indices r_i | R̄ | sd | sd / √n | paper R̄ (σ) |",
             "|---|---|---|---|---|---|---|"]
    for cond, label in CONDITIONS.items():
        runs = sorted(p for p in (root / cond).glob("seed-*") if (p / "spec.yaml").is_file())
        if not runs:
            continue
        r = np.array([run_index(p) for p in runs])
        indices[cond] = r
        sd = float(r.std(ddof=1)) if r.size > 1 else math.nan
        lines.append(f"| {label} | {r.size} | {', '.join(f'{v:+.0f}' for v in r)} | "
                     f"{r.mean():+.2f} | {sd:.2f} | {sd / math.sqrt(r.size):.2f} | "
                     f"{PAPER[cond][0]} ({PAPER[cond][1]}) |")
        one = root / cond / "seed-1"
        if not one.is_dir():
            one = runs[0]
        names = load_run_roles(RunFolder(one)).names  # the predator first, as in the files
        roles = {name: RunFolder(one / name).read_metrics() for name in names}
        population_png(out / f"r4_fitness_{cond}.png", roles,
                       title=f"R4 condition {label} ({one.name}): population fitness")
        t = master_tournament(one, every=ciao_every)
        ciao_png(out / f"r4_ciao_{cond}.png", t.first, t.names,
                 title=f"R4 condition {label} ({one.name}): master tournament, every "
                       f"{ciao_every} generations", generations=t.generations)
    lines += ["", "| conditions | t | p (two-tailed) |", "|---|---|---|"]
    names = list(indices)
    for i, a in enumerate(names):
        for b in names[i + 1:]:
            if indices[a].size > 1 and indices[b].size > 1:
                t, p = t_test(indices[a], indices[b])
                lines.append(f"| {a} vs {b} | {t:+.2f} | {p:.3f} |")
    text = "\n".join(lines) + "\n"
    write_text(out / "r4.md", text)
    return text


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("root", type=Path, help="folder with genetic/, noise/, hebb/ runs")
    parser.add_argument("--out", type=Path, default=Path("docs/results/r4"))
    parser.add_argument("--ciao-every", type=int, default=5)
    args = parser.parse_args()
    print(report(args.root, args.out, args.ciao_every))


if __name__ == "__main__":
    main()
