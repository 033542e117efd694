"""R2 can be done by hand: the hand-set collect architecture picks objects up and releases them
outside the arena in the shipped world, above the paper's 1.5 (issue 11)."""

from __future__ import annotations

from script_loader import load_script

collect = load_script("benchmarks/seed003_collect.py")

EPISODES = 20  # the benchmark's own episodes (seeds 1000-1019); about 10 s on the kinematic engine


def test_hand_set_collect_architecture_collects_objects_in_the_shipped_world():
    got = collect.score(EPISODES, "kinematic")
    fitness, outside = got["fitness"], got["objects_outside"]
    # at least one object grasped and released outside in a seeded episode, and that episode
    # scores what the paper says it should: above 1.5
    assert outside.max() >= 1
    assert (fitness[outside >= 1] > 1.5).any()
    # not a lucky one: most episodes pass 1.5 (issue 11: "the hand-set collect architecture
    # above 1.5 in most episodes first"), and the robot still recharges while it collects
    assert (fitness > 1.5).sum() > EPISODES // 2
    assert got["full_recharges"].mean() >= 0.5
