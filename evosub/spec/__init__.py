"""The spec layer: YAML files read into frozen, checked dataclasses.

``reader`` (YAML → dataclasses with line numbers), ``overrides`` (``--set``), ``stock`` (stock
files by name), ``scenes`` (scene files and :func:`~evosub.spec.scenes.load_world`),
``architecture``, ``evolution`` and ``experiment`` (the sections of an experiment file). It
imports the runtime packages and ``worlds``, never ``run``, ``commands`` or ``plots``.
"""
