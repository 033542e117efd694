"""load_controller: a run folder, its champion.json and an exported controller.json, and
the warning when the caller's control period is not the one the controller evolved at."""

from __future__ import annotations

import logging
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from evosub.adapters.controllers import load_controller
from evosub.errors import SpecError
from evosub.run.champion import load_champion

ROOT = Path(__file__).resolve().parents[2]
RUN = ROOT / "docs" / "results" / "r5" / "seed0"


def test_a_run_folder_and_its_champion_give_the_champion_with_its_period_and_body():
    champion = load_champion(RUN)
    readings = {c: np.full((1, w), 0.3) for c, w in champion.setup.controller().sensors.items()}
    outputs = []
    for path in (RUN, RUN / "champion.json"):
        loaded = load_controller(path)
        assert loaded.control_dt == champion.setup.world.control_dt == 0.1
        assert loaded.model is not None and loaded.model.name == "khepera"
        loaded.policy.reset(1, [np.random.default_rng(0)], scope="epoch")
        outputs.append(loaded.policy.step(readings)["wheels"])
    reference = champion.controller()
    reference.reset(1, [np.random.default_rng(0)], scope="epoch")
    np.testing.assert_array_equal(outputs[0], reference.step(readings)["wheels"])
    np.testing.assert_array_equal(outputs[0], outputs[1])


def test_an_exported_controller_knows_no_period_or_body():
    loaded = load_controller(ROOT / "examples" / "recharge_controller.json")
    assert loaded.control_dt is None and loaded.model is None
    assert loaded.controller.names == ("wander", "follow_light", "recharge", "avoid")
    assert loaded.period_warning(0.5) is None


def test_stepping_at_another_period_is_warned_about(caplog):
    loaded = load_controller(RUN)
    with caplog.at_level(logging.WARNING):
        loaded.check_period(0.1)
        assert not caplog.records
        loaded.check_period(0.5)
    assert len(caplog.records) == 1
    assert "evolved at a control period of 0.1 s, stepped every 0.5 s" in caplog.text


@pytest.mark.parametrize("text", ["{not json", '{"modules": 3}'])
def test_a_bad_file_is_one_line_naming_it(tmp_path, text):
    bad = tmp_path / "controller.json"
    bad.write_text(text)
    with pytest.raises(SpecError) as info:
        load_controller(bad)
    assert str(info.value).startswith(f"{bad}: not a")
    assert "\n" not in str(info.value)


TOP_LEVEL = """
import sys, time
start = time.perf_counter()
import evosub
took = time.perf_counter() - start
heavy = sorted(m for m in ("pybullet", "numba", "matplotlib", "yaml", "ray", "rclpy", "numpy")
               if m in sys.modules)
assert not heavy, heavy
assert "load_controller" in dir(evosub)
from evosub.adapters.controllers import load_controller
assert evosub.load_controller is load_controller
assert "pybullet" not in sys.modules and "numba" not in sys.modules
print(took)
"""


def test_load_controller_is_at_the_top_level_and_import_evosub_stays_light():
    res = subprocess.run([sys.executable, "-c", TOP_LEVEL], capture_output=True, text=True,
                         timeout=120)
    assert res.returncode == 0, res.stderr
    assert float(res.stdout) < 1.0  # nothing but the package's own __init__ (measured 50-80 ms)
