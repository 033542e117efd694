"""Figures: the only place evosub imports matplotlib (headless, atomic PNG writes).

``figure`` (backend, ``save_figure``), ``trajectory`` (paths, activity, trials, GIFs),
``fitness`` (fitness curves), ``graph`` (inhibition graphs), ``trace`` (generator states).
"""
