"""Inhibition graph, arbitration rule, time slices and the ``Controller`` (the
evolution-and-learning chapter §1.5).

Pure numpy + networkx on top of :mod:`evosub.behaviours`: embeddable without a simulator.
The rule is documented in :mod:`evosub.arbitration.arbitrate` and ``docs/arbitration.md``.
"""

from evosub.arbitration.arbiter import Arbiter
from evosub.arbitration.arbitrate import (
    Arbitration,
    arbitrate,
    arbitrate_details,
    outranks,
    transitive_closure,
)
from evosub.arbitration.controller import (
    ChannelError,
    Controller,
    StepInfo,
    controller_from_dict,
)
from evosub.arbitration.controller_json import SCHEMA, controller_to_dict
from evosub.arbitration.graph import LinkSpec, links_to_matrix, matrix_to_graph
from evosub.arbitration.timeslice import TimeSliceState, apply_time_slices

__all__ = [
    "SCHEMA",
    "Arbiter",
    "Arbitration",
    "ChannelError",
    "Controller",
    "LinkSpec",
    "StepInfo",
    "TimeSliceState",
    "apply_time_slices",
    "arbitrate",
    "arbitrate_details",
    "controller_from_dict",
    "controller_to_dict",
    "links_to_matrix",
    "matrix_to_graph",
    "outranks",
    "transitive_closure",
]
