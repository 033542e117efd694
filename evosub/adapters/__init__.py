"""evosub in other stacks: Gymnasium, PettingZoo, py_trees, ROS 2 and Ray (docs/adapters.md).

One module per library, each the only place its library is imported, and each an optional
extra (``pip install 'evosub[gym]'``, ``[bt]``, ``[ros2]``, ``[ray]``): importing one whose
library is missing raises :class:`~evosub.adapters.extras.MissingExtraError`, one line naming
the extra. This package imports none of them itself. The runtime packages never import
anything here.
"""
