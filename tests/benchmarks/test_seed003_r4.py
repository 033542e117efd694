"""R4's report script: its two-tailed t-test against tabulated values."""

from __future__ import annotations

import numpy as np
import pytest
from script_loader import load_script

r4 = load_script("benchmarks/seed003_r4.py")


@pytest.mark.parametrize("t, df, p", [
    (2.228, 10, 0.05),    # Student's t table: the two-tailed 5 % point at 10 df
    (3.169, 10, 0.01),
    (1.812, 10, 0.10),
    (2.086, 20, 0.05),
])
def test_the_t_distribution_s_tails_match_the_table(t, df, p):
    # two-tailed p of Student's t = I_{df / (df + t^2)}(df / 2, 1 / 2)
    assert r4.incomplete_beta(df / 2, 0.5, df / (df + t * t)) == pytest.approx(p, abs=5e-4)


def test_a_t_test_of_two_hand_built_samples():
    a = np.array([1.0, 2.0, 3.0, 4.0, 5.0, 6.0])
    b = a + 3.0
    t, p = r4.t_test(a, b)
    # pooled sd = sqrt(3.5), se = sqrt(3.5 * (2 / 6)) = 1.0801: t = -3 / 1.0801
    assert t == pytest.approx(-2.7775, abs=1e-4)
    assert 0.01 < p < 0.05 and p == pytest.approx(0.0195, abs=5e-4)
    assert r4.t_test(a, a) == (0.0, pytest.approx(1.0))
