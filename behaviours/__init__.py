"""Behaviour modules: activation network + behaviour generator (the evolution-and-learning chapter
fig. 1.15).

The embeddable runtime: numpy only, batched over a leading axis P. See
:mod:`evosub.behaviours.module` for the two-phase step protocol a Controller drives, and
:mod:`evosub.behaviours.presets` for the stock modules (presets of the generic Module).
"""

from evosub.behaviours.activation import ACTIVE_THRESHOLD, ActivationNetwork, logit, sigmoid
from evosub.behaviours.channels import (
    FRONT,
    KHEPERA_SENSORS,
    RESOURCES,
    SENSOR_ANGLES_DEG,
    SENSOR_WIDTHS,
    SIGNAL_WIDTHS,
    STANDARD_WIDTHS,
    Resource,
    parse_channel,
    sensor_vectors,
)
from evosub.behaviours.config import Configurable
from evosub.behaviours.gen_avoid import ACTIONS, AvoidLearner
from evosub.behaviours.gen_gripper import GraspFSM, ReleaseFSM
from evosub.behaviours.gen_identify import IdentifyLearner
from evosub.behaviours.gen_motion import (
    AdaptiveWanderGenerator,
    LightFollowerGenerator,
    StraightGenerator,
)
from evosub.behaviours.generators import (
    ConstantGenerator,
    FreezeGenerator,
    FunctionGenerator,
    Generator,
    GeneratorOutput,
    PerceptronGenerator,
    Scope,
)
from evosub.behaviours.geometry import population_vector, steer
from evosub.behaviours.latch import Latch
from evosub.behaviours.learning import LearningMode, LearningSwitch, ReinforcementWindow
from evosub.behaviours.module import Module, ModuleOutput
from evosub.behaviours.presets import (
    AVOID,
    FOLLOW_LIGHT,
    GRASP,
    IDENTIFY,
    RECHARGE,
    RELEASE,
    STOCK_MODULES,
    WANDER,
    Preset,
    build_module,
    module_factory,
)
from evosub.behaviours.registry import STOCK_GENERATORS, generator_class
from evosub.behaviours.sequence import PhaseMachine
from evosub.behaviours.streams import EntryRandom, RngLike

__all__ = [
    "ACTIONS",
    "ACTIVE_THRESHOLD",
    "AVOID",
    "FOLLOW_LIGHT",
    "FRONT",
    "GRASP",
    "IDENTIFY",
    "RECHARGE",
    "RELEASE",
    "RESOURCES",
    "SENSOR_ANGLES_DEG",
    "KHEPERA_SENSORS",
    "SENSOR_WIDTHS",
    "SIGNAL_WIDTHS",
    "STANDARD_WIDTHS",
    "STOCK_GENERATORS",
    "STOCK_MODULES",
    "WANDER",
    "ActivationNetwork",
    "AdaptiveWanderGenerator",
    "AvoidLearner",
    "Configurable",
    "ConstantGenerator",
    "EntryRandom",
    "FreezeGenerator",
    "FunctionGenerator",
    "Generator",
    "GeneratorOutput",
    "GraspFSM",
    "IdentifyLearner",
    "Latch",
    "LearningMode",
    "LearningSwitch",
    "LightFollowerGenerator",
    "Module",
    "ModuleOutput",
    "PerceptronGenerator",
    "PhaseMachine",
    "Preset",
    "ReinforcementWindow",
    "ReleaseFSM",
    "Resource",
    "RngLike",
    "Scope",
    "StraightGenerator",
    "build_module",
    "generator_class",
    "logit",
    "module_factory",
    "parse_channel",
    "population_vector",
    "sensor_vectors",
    "sigmoid",
    "steer",
]
