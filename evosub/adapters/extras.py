"""The one-line message when an adapter's optional library is not installed.

Each adapter imports its library at the top of its module inside ``try``; a missing one is
re-raised as :class:`MissingExtraError`, whose message is the ``pip install`` line that fixes
it, instead of a bare ``ModuleNotFoundError`` deep in a traceback::

    try:
        import gymnasium
    except ModuleNotFoundError as exc:
        raise missing_extra(exc, "gym") from None
"""

from __future__ import annotations


class MissingExtraError(ImportError):
    """An adapter's library is not installed; the message names the extra to install."""


def missing_extra(exc: ModuleNotFoundError, extra: str) -> MissingExtraError:
    """The error for ``exc`` (a failed import of an adapter's library): one line."""
    return MissingExtraError(
        f"evosub.adapters needs {exc.name!r}, which is not installed: "
        f"pip install 'evosub[{extra}]'"
    )
