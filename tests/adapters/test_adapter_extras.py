"""A missing extra is one line naming it: for each adapter, and through the CLI."""

from __future__ import annotations

import subprocess
import sys

import pytest

from evosub.errors import SpecError
from evosub.run.backends import make_backend

BLOCK = "import sys; sys.modules[{lib!r}] = None; "  # importing lib now fails


@pytest.mark.parametrize("module, lib, extra", [
    ("evosub.adapters.gym_env", "gymnasium", "gym"),
    ("evosub.adapters.pettingzoo_env", "pettingzoo", "gym"),
    ("evosub.adapters.fleet_env", "pettingzoo", "gym"),
    ("evosub.adapters.bt", "py_trees", "bt"),
    ("evosub.adapters.ros2", "rclpy", "ros2"),
    ("evosub.adapters.ray_backend", "ray", "ray"),
])
def test_importing_an_adapter_without_its_library_says_which_extra(module, lib, extra):
    code = BLOCK.format(lib=lib) + (
        "from evosub.adapters.extras import MissingExtraError\n"
        f"try:\n    import {module}\nexcept MissingExtraError as exc:\n    print(exc)\n")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          timeout=120, check=True)
    assert done.stdout.strip() == (f"evosub.adapters needs {lib!r}, which is not installed: "
                                   f"pip install 'evosub[{extra}]'")


def test_evolve_on_ray_without_ray_is_one_line(tmp_path):
    out = tmp_path / "run"
    code = BLOCK.format(lib="ray") + (
        "from evosub.cli import main; sys.exit(main(['evolve', 'recharge', '--out', "
        f"{str(out)!r}, '--backend', 'ray', '--generations', '1']))")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          timeout=120)
    assert done.returncode == 2
    assert done.stderr.strip().splitlines() == [
        "--backend: evosub.adapters needs 'ray', which is not installed: "
        "pip install 'evosub[ray]'"]
    assert not out.exists()


def test_only_the_ray_backend_takes_an_address():
    with pytest.raises(SpecError, match="only --backend ray joins a cluster"):
        make_backend(2, "process", "auto")
