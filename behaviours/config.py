"""Constructor-argument capture, so modules and generators can be saved as data.

An evolved controller must be saved and reloaded with numpy alone (embedding). Rather than
asking every class to write ``get_config``, :class:`Configurable` records the arguments its
constructor was called with. Turning them into JSON (nested configurables named by the
registries) is :mod:`evosub.behaviours.codec`'s job, so this file imports nothing of ours:
every generator and module can build on it without a cycle through the registries.
"""

from __future__ import annotations

import inspect
from typing import Any


class Configurable:
    """Mixin recording constructor arguments in ``self._config`` (before ``__init__`` runs)."""

    _config: dict[str, Any]

    def __new__(cls, *args: Any, **kwargs: Any) -> Configurable:  # noqa: D102
        obj = super().__new__(cls)
        try:
            sig = inspect.signature(cls.__init__)
            bound = sig.bind(None, *args, **kwargs)
            bound.apply_defaults()
            first = next(iter(sig.parameters))
            config: dict[str, Any] = {}
            for k, v in bound.arguments.items():
                if k == first:
                    continue
                if sig.parameters[k].kind is inspect.Parameter.VAR_KEYWORD:
                    config.update(v)
                else:
                    config[k] = v
            obj._config = config
        except TypeError:  # let __init__ raise the real error message
            obj._config = dict(kwargs)
        return obj

    def get_config(self) -> dict[str, Any]:
        """The constructor arguments, as given (see :func:`evosub.behaviours.codec.to_jsonable`)."""
        return dict(self._config)
