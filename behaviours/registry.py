"""The stock generators, found by name (docs/architecture.md, "Conventions"); the stock modules are
in
:mod:`evosub.behaviours.presets`, which builds them from these.

User classes are referred to as ``"package.module:Class"`` and imported on demand.
:class:`~evosub.registry.Registry` is read-only: there is no module-level mutable state.
"""

from __future__ import annotations

from evosub.behaviours.gen_avoid import AvoidLearner
from evosub.behaviours.gen_ctrnn import CTRNNGenerator
from evosub.behaviours.gen_esp import ESPGenerator
from evosub.behaviours.gen_gripper import GraspFSM, ReleaseFSM
from evosub.behaviours.gen_identify import IdentifyLearner
from evosub.behaviours.gen_motion import (
    AdaptiveWanderGenerator,
    LightFollowerGenerator,
    StraightGenerator,
)
from evosub.behaviours.gen_plastic import PlasticGenerator
from evosub.behaviours.gen_recurrent import RecurrentPerceptron
from evosub.behaviours.gen_switching import (
    GoalApproachGenerator,
    MLPGenerator,
    QLearner,
    SwitchNetwork,
)
from evosub.behaviours.generators import (
    ConstantGenerator,
    FreezeGenerator,
    Generator,
    PerceptronGenerator,
)
from evosub.registry import Registry

STOCK_GENERATORS: Registry[type[Generator]] = Registry(
    "generator",
    {
        "constant": ConstantGenerator,
        "freeze": FreezeGenerator,
        "perceptron": PerceptronGenerator,
        "ctrnn": CTRNNGenerator,
        "esp": ESPGenerator,
        "plastic": PlasticGenerator,
        "recurrent_perceptron": RecurrentPerceptron,
        "straight": StraightGenerator,
        "adaptive_wander": AdaptiveWanderGenerator,
        "light_follower": LightFollowerGenerator,
        "avoid_learner": AvoidLearner,
        "identify_learner": IdentifyLearner,
        "grasp_fsm": GraspFSM,
        "release_fsm": ReleaseFSM,
        "mlp": MLPGenerator,
        "goal_approach": GoalApproachGenerator,
        "switch94": SwitchNetwork,
        "q_learning": QLearner,
    },
    base=Generator,
)
"""Every behaviour generator: scripted, learning, and the evolvable flat controllers."""


def generator_class(name: str) -> type[Generator]:
    """A stock generator by registry name, or a user class by ``"package.module:Class"``.

    Raises:
        evosub.registry.UnknownNameError: unknown name (the message lists the known ones).
        ImportError: the class path cannot be imported.
        TypeError: the class is not a :class:`Generator`.
    """
    return STOCK_GENERATORS.resolve(name)
