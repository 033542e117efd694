"""R1's world rewards what the paper shows: a hand-set robot that explores and comes back to
recharge beats one that camps at the charger and one that never recharges (issue 11)."""

from __future__ import annotations

from script_loader import load_script

strategies = load_script("benchmarks/seed003_strategies.py")

EPISODES = 8


def test_explore_and_return_beats_camping_and_sprinting_in_the_shipped_world():
    got = {name: strategies.score(name, EPISODES, "kinematic") for name in strategies.STRATEGIES}
    explorer, camper, sprinter = (got[n] for n in ("explore-and-return", "camper", "sprinter"))
    # by a clear margin in Φ (20 episodes: 0.465 against 0.303 and 0.346)
    assert explorer["fitness"].mean() > camper["fitness"].mean() + 0.08
    assert explorer["fitness"].mean() > sprinter["fitness"].mean() + 0.06
    # and by what each one does: the explorer sees more of the arena than the camper, and it
    # recharges, which the sprinter never does
    assert explorer["coverage"].mean() > camper["coverage"].mean() + 0.15
    assert explorer["full_recharges"].mean() >= 0.75
    assert sprinter["full_recharges"].sum() == 0
    assert camper["charger_share"].mean() > 0.6 > explorer["charger_share"].mean()
