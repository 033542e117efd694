"""Running evolution: the evaluation setup of a stage, evaluators and backends, the genome
map, the optimisers in genome space, run folders with checkpoints, and a run's champion.

It imports ``spec`` and the runtime packages (and ``plots`` for ``fitness.png``), never
``commands`` or the CLI.
"""
