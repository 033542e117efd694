"""matplotlib, headless, and atomic PNG writes: what every figure of evosub shares.

matplotlib runs on the Agg backend (no screen on a cluster node); every figure is written
atomically (PNG bytes into a temporary file, then renamed) so a half-written plot never
survives a crash.
"""

from __future__ import annotations

import io
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402

from evosub.files import write_bytes  # noqa: E402

__all__ = ["plt", "save_figure"]


def save_figure(fig: plt.Figure, path: str | Path, dpi: int = 120) -> Path:
    """Write ``fig`` as PNG atomically and close it."""
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi, bbox_inches="tight")
    plt.close(fig)
    return write_bytes(path, buf.getvalue())
