"""Every shipped scene, on every engine, and the cart-pole keep the World contract."""

from __future__ import annotations

import numpy as np
import pytest

from evosub.spec.scenes import load_scene, stock_scenes
from evosub.worlds.contract import ContractError, check_world
from evosub.worlds.engines import ENGINES, make_world
from evosub.worlds.pole import PoleWorld, double_pole


@pytest.mark.parametrize("engine", sorted(ENGINES))
@pytest.mark.parametrize("scene", stock_scenes())
def test_every_stock_scene_keeps_the_world_contract(scene, engine):
    spec, _, _ = load_scene(scene)
    check_world(lambda batch: make_world(spec, batch, engine), steps=6)


def test_the_cart_pole_keeps_the_world_contract():
    config = double_pole(initial_angle_spread_deg=2.0)  # seeded starts, so seeds matter
    check_world(lambda batch: PoleWorld(config, batch), steps=20)


class _Leaky(PoleWorld):
    """A world whose entries share one random stream: entry i depends on its batch."""

    def reset(self, seeds, mask=None):
        shared = np.random.default_rng(len(seeds))
        return super().reset([int(shared.integers(1000)) + i for i in range(len(seeds))], mask)


def test_a_world_whose_entries_depend_on_the_batch_is_caught():
    config = double_pole(initial_angle_spread_deg=2.0)
    with pytest.raises(ContractError, match="reset|entry 1"):
        check_world(lambda batch: _Leaky(config, batch), steps=5)
