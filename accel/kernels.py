"""The compiled parts of one control step of the stock locomotion modules (numba).

Three kernels, with numpy's transcendental functions between them: on this kind of machine
(AVX-512) numpy computes ``tanh``, ``exp`` and ``arctan2`` with its own SIMD code, whose last
bits differ from the C library's that numba calls (``tests/accel/test_kernels.py`` checks that
``cos`` and ``hypot`` agree, and that those three do not). So the step is

1. :func:`networks`: every module's activation network up to the ``tanh`` argument, and the
   light sensors' population vector;
2. numpy: ``tanh`` of the stacked arguments, ``arctan2`` of the population vector;
3. :func:`decide`: sigmoid, latch, idle, sanitising, arbitration, time slices, every
   generator but the avoid learner's softmax, and the commands;
4. numpy: ``exp`` of the avoid learner's shifted logits, for the entries it drives;
5. :func:`sample`: its softmax, its draw and its wheels.

Every sum is numpy's: :func:`pairwise` is the order in which numpy adds a short row (below 8
values one by one; from 8 on, 8 running sums over the whole blocks of 8, combined pairwise,
then the rest one by one), so the kernels' numbers are the numpy path's bit for bit. Minimum,
maximum and comparisons follow numpy's NaN rules (a NaN propagates; a comparison with NaN is
false). Helpers live in this file, not imported: numba's cache does not notice edits to another
module that a cached kernel inlined.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from evosub.behaviours.streams import _GAMMA, _M1, _M2

STRAIGHT, LIGHT, FREEZE, AVOID = 0, 1, 2, 3
"""Generator kinds (``kinds`` column ``K_KIND``)."""

K_KIND, K_NIN, K_RECURRENT, K_LATCH, K_EXCLUSIVE, K_SLICE, K_DRIVES = range(7)
"""Columns of the modules' integer table. ``K_LATCH``: 0 none, 1 a charging latch that holds,
2 a charging latch switched off (never holds)."""

F_LEVEL, F_FULL, F_SPEED, F_TURN_SPEED, F_GAIN, F_MIN_LIGHT, F_NEAR = range(7)
"""Columns of the modules' float table."""

A_LR, A_LR_PENALTY, A_BETA, A_LOW, A_RESUME, A_PAUSE = range(6)
"""The avoid learner's floats."""

A_PROXIMITY_SUM, A_MODE, A_HAS_PAUSE, A_WHEELS = range(4)
"""The avoid learner's integers (``A_MODE``: 0 on, 1 off, 2 auto; ``A_WHEELS``: the wheels'
resource index)."""

_UNIT = 1.0 / 9007199254740992.0


@njit(cache=True, error_model="numpy", inline="always")
def pairwise(a, n):  # type: ignore[no-untyped-def]
    """numpy's sum of ``a[:n]`` (``pairwise_sum`` of its add reduction, for n <= 128)."""
    if n < 8:
        res = 0.0
        for i in range(n):
            res += a[i]
        return 0.0 + res
    r0, r1, r2, r3 = a[0], a[1], a[2], a[3]
    r4, r5, r6, r7 = a[4], a[5], a[6], a[7]
    i = 8
    whole = n - (n % 8)
    while i < whole:
        r0 += a[i]
        r1 += a[i + 1]
        r2 += a[i + 2]
        r3 += a[i + 3]
        r4 += a[i + 4]
        r5 += a[i + 5]
        r6 += a[i + 6]
        r7 += a[i + 7]
        i += 8
    res = ((r0 + r1) + (r2 + r3)) + ((r4 + r5) + (r6 + r7))
    while i < n:
        res += a[i]
        i += 1
    return 0.0 + res


@njit(cache=True, error_model="numpy", inline="always")
def _maximum(a, b):  # type: ignore[no-untyped-def]
    """``np.maximum`` of two floats (NaN propagates)."""
    if a != a:
        return a
    if b != b:
        return b
    return a if a >= b else b


@njit(cache=True, error_model="numpy", inline="always")
def _minimum(a, b):  # type: ignore[no-untyped-def]
    """``np.minimum`` of two floats (NaN propagates)."""
    if a != a:
        return a
    if b != b:
        return b
    return a if a <= b else b


@njit(cache=True, error_model="numpy", inline="always")
def _clip(a, low, high):  # type: ignore[no-untyped-def]
    return _minimum(_maximum(a, low), high)


@njit(cache=True, error_model="numpy", inline="always")
def _row_max(x, p, cols):  # type: ignore[no-untyped-def]
    """``max`` of ``x[p, cols]`` with numpy's NaN rule."""
    m = x[p, cols[0]]
    for k in range(1, cols.shape[0]):
        v = x[p, cols[k]]
        if m != m:
            return m
        if v != v or v > m:
            m = v
    return m


@njit(cache=True, error_model="numpy", inline="always")
def _mix(z):  # type: ignore[no-untyped-def]
    """SplitMix64's finaliser (:func:`evosub.behaviours.streams._mix`)."""
    z = z ^ (z >> np.uint64(30))
    z = z * _M1
    z = z ^ (z >> np.uint64(27))
    z = z * _M2
    return z ^ (z >> np.uint64(31))


@njit(cache=True, error_model="numpy")
def uniform(keys, counter):  # type: ignore[no-untyped-def]
    """``EntryRandom.uniform(1)[:, 0]`` for these keys and (already advanced) counters."""
    out = np.empty(keys.shape[0])
    for i in range(keys.shape[0]):
        out[i] = _uniform(keys[i], counter[i])
    return out


@njit(cache=True, error_model="numpy", inline="always")
def _uniform(key, count):  # type: ignore[no-untyped-def]
    base = _mix(key ^ _mix(count * _GAMMA))
    return np.float64(_mix(base + _GAMMA) >> np.uint64(11)) * _UNIT


@njit(cache=True, error_model="numpy")
def pairwise_rows(x):  # type: ignore[no-untyped-def]
    """``x.sum(axis=1)`` by :func:`pairwise` (for the tests)."""
    out = np.empty(x.shape[0])
    for p in range(x.shape[0]):
        out[p] = pairwise(x[p], x.shape[1])
    return out


@njit(cache=True, error_model="numpy")
def networks(x, cols, ints, weights, w_self, bias, prev, light_cols, vectors, args, light):  # type: ignore[no-untyped-def]
    """Each module's ``0.5 · (w·x + w_self·prev + bias)`` into ``args (M, P)`` and the light
    population vector ``(vx, vy)`` into ``light (2, P)`` (when ``light_cols`` is not empty).

    ``x (P, C)`` is every channel side by side, ``cols (M, N)`` the columns each network reads.
    """
    n_mod, batch = args.shape
    buf = np.empty(max(cols.shape[1], 8))
    for m in range(n_mod):
        n = ints[m, K_NIN]
        recurrent = ints[m, K_RECURRENT] != 0
        for p in range(batch):
            for k in range(n):
                buf[k] = x[p, cols[m, k]] * weights[m, p, k]
            s = pairwise(buf, n)
            if recurrent:
                s = s + w_self[m, p] * prev[m, p]
            args[m, p] = 0.5 * (s + bias[m, p])
    if light_cols.shape[0]:
        for p in range(batch):
            for axis in range(2):
                for k in range(8):
                    buf[k] = x[p, light_cols[k]] * vectors[k, axis]
                light[axis, p] = pairwise(buf, 8)


@njit(cache=True, error_model="numpy")
def decide(  # type: ignore[no-untyped-def]
    x, th, light, bearing, ints, floats, battery_col, floor_col, ir_cols, threshold,
    links, drives, hold, low, high,
    prev_control, prev_locked, nonfinite, holder, held, last,
    levels, levels_pm, active, suppressed, fresh, winners, control, locked, commands,
    av, ai, reward_target, penalty_target, weights, action, reinforcement,
    feats, policy, prox_prev, pending, buf, pos, count, learning, counter, signal,
    logits, rows,
):
    """Phase 1 after the sigmoid's ``tanh`` (``th (M, P)``), arbitration, time slices and
    phase 2 for every module; the avoid learner (at most one: its floats ``av`` and
    integers ``ai``) up to its shifted logits, which go to ``logits`` for the entries it drives (listed in ``rows``).

    Returns:
        How many entries the avoid learner drives (rows of ``logits`` to exponentiate).
    """
    n_mod, batch = th.shape
    n_res = drives.shape[1]
    act = np.zeros(n_mod, dtype=np.bool_)
    lock = np.zeros(n_mod, dtype=np.bool_)
    edge = np.zeros((n_mod, n_mod), dtype=np.bool_)
    reach = np.zeros((n_mod, n_mod), dtype=np.bool_)
    score = np.empty(n_mod)
    supp = np.zeros(n_mod, dtype=np.bool_)
    defer = np.zeros(n_mod, dtype=np.bool_)
    out = np.zeros((n_mod, 2))
    ir = np.empty(8)
    zbuf = np.empty(9)
    window = buf.shape[1]
    n_rows = 0
    for p in range(batch):
        # ---- phase 1: sigmoid, latch, idle, sanitise (Module.gate, compute_activation)
        for m in range(n_mod):
            level = 0.5 * (1.0 + th[m, p])
            kind = ints[m, K_KIND]
            latch = ints[m, K_LATCH]
            if latch == 1:
                is_held = (prev_control[m, p] and x[p, battery_col] < floats[m, F_FULL]
                           and x[p, floor_col] > 0.5)
                locked[m, p] = is_held and ints[m, K_EXCLUSIVE] != 0
                if is_held:
                    level = _maximum(level, floats[m, F_LEVEL])
            elif latch == 2:
                locked[m, p] = False
            else:
                locked[m, p] = prev_locked[m, p]
            if kind == AVOID and _row_max(x, p, ir_cols) <= floats[m, F_NEAR]:
                level = 0.0
            if not np.isfinite(level):
                nonfinite[m, p] += 1
                level = 0.0
            level = _minimum(_maximum(level, 0.0), 1.0)
            levels[m, p] = level
            levels_pm[p, m] = level
        # ---- arbitration (evosub.arbitration.arbitrate's rule)
        for m in range(n_mod):
            act[m] = levels[m, p] > threshold
            active[p, m] = act[m]
            lock[m] = ints[m, K_EXCLUSIVE] != 0 and locked[m, p] and act[m]
        for a in range(n_mod):
            for b in range(n_mod):
                e = links[p, a, b] and act[a] and act[b] and not lock[b]
                edge[a, b] = e
                reach[a, b] = e
        for k in range(n_mod):
            for i in range(n_mod):
                if reach[i, k]:
                    for j in range(n_mod):
                        if reach[k, j]:
                            reach[i, j] = True
        for m in range(n_mod):
            if lock[m]:
                score[m] = 2.0
            elif act[m]:
                score[m] = levels[m, p]
            else:
                score[m] = -np.inf
            supp[m] = False
        for a in range(n_mod):
            for b in range(n_mod):
                if edge[a, b]:
                    if reach[a, b] and reach[b, a]:  # one cycle: only the outranking edge
                        if score[a] > score[b] or (score[a] == score[b] and a < b):
                            supp[b] = True
                    else:
                        supp[b] = True
        for m in range(n_mod):
            suppressed[p, m] = supp[m]
        # ---- time slices (evosub.arbitration.timeslice)
        for r in range(n_res):
            best = -1
            best_score = -np.inf
            for m in range(n_mod):
                if act[m] and not supp[m] and drives[m, r]:
                    if best < 0 or score[m] > best_score:
                        best = m
                        best_score = score[m]
            fresh[p, r] = best
            h = holder[p, r]
            keep = h >= 0 and act[h] and held[p, r] < ints[h, K_SLICE]
            w = h if keep else best
            if w < 0:
                held[p, r] = 0
            elif w == h:
                held[p, r] = held[p, r] + 1
            else:
                held[p, r] = 1
            holder[p, r] = w
            winners[p, r] = w
        # ---- phase 2: who has control, each generator, the commands
        for m in range(n_mod):
            if ints[m, K_DRIVES] != 0:
                c = False
                for r in range(n_res):
                    if drives[m, r] and winners[p, r] == m:
                        c = True
            else:
                c = levels[m, p] > threshold
            control[m, p] = c
            kind = ints[m, K_KIND]
            defer[m] = False
            if kind == STRAIGHT:
                out[m, 0] = floats[m, F_SPEED]
                out[m, 1] = floats[m, F_SPEED]
            elif kind == LIGHT:
                b = bearing[p]
                vx, vy = light[0, p], light[1, p]
                turn = _clip(floats[m, F_GAIN] * b / (np.pi / 2), -1.0, 1.0) * floats[
                    m, F_TURN_SPEED]
                forward = floats[m, F_SPEED] * _clip(np.cos(b), 0.0, 1.0)
                if np.hypot(vx, vy) < floats[m, F_MIN_LIGHT]:
                    out[m, 0] = floats[m, F_SPEED]
                    out[m, 1] = floats[m, F_SPEED]
                else:
                    out[m, 0] = _clip(forward - turn, -1.0, 1.0)
                    out[m, 1] = _clip(forward + turn, -1.0, 1.0)
            elif kind == FREEZE:
                defer[m] = True
                out[m, 0] = 0.0
                out[m, 1] = 0.0
            else:  # AVOID: the reinforcement of the last executed action, learning
                out[m, 0] = 0.0
                out[m, 1] = 0.0
                for k in range(8):
                    ir[k] = x[p, ir_cols[k]]
                prox = pairwise(ir, 8) if ai[A_PROXIMITY_SUM] else _row_max(x, p, ir_cols)
                had = pending[p]
                rein = 1.0 if (prox < prox_prev[p] or prox <= av[A_LOW]) else -1.0
                reinforcement[p] = rein if had else 0.0
                if had:
                    buf[p, pos[p]] = rein
                    pos[p] = (pos[p] + 1) % window
                    count[p] = min(count[p] + 1, window)
                    if learning[p]:
                        a = action[p]
                        good = rein > 0
                        step = av[A_LR] if good else av[A_LR_PENALTY]
                        for j in range(4):
                            t = (reward_target[a, j] if good else penalty_target[a, j]) - (
                                policy[p, j])
                            for k in range(9):
                                weights[p, j, k] = weights[p, j, k] + step * (t * feats[p, k])
                mean = pairwise(buf[p], window) / np.float64(max(count[p], 1))
                if ai[A_MODE] == 2 and count[p] >= window:
                    if mean < av[A_RESUME]:
                        learning[p] = True
                    if ai[A_HAS_PAUSE] and mean >= av[A_PAUSE]:
                        learning[p] = False
                if np.isfinite(mean):
                    signal[p, 0] = mean
                else:
                    signal[p, 0] = 0.0
                    nonfinite[m, p] += 1
                counter[p] += np.uint64(1)
                if c:  # its policy's shifted logits, for the entries it drives
                    for k in range(8):
                        feats[p, k] = ir[k]
                    feats[p, 8] = 1.0
                    for j in range(4):
                        for k in range(9):
                            zbuf[k] = weights[p, j, k] * feats[p, k]
                        z = pairwise(zbuf, 9)
                        if av[A_BETA] != 1.0:
                            z = z * av[A_BETA]
                        logits[n_rows, j] = z
                    zmax = logits[n_rows, 0]
                    for j in range(1, 4):
                        z = logits[n_rows, j]
                        if zmax != zmax:
                            break
                        if z != z or z > zmax:
                            zmax = z
                    for j in range(4):
                        logits[n_rows, j] = logits[n_rows, j] - zmax
                    rows[n_rows] = p
                    n_rows += 1
                prox_prev[p] = prox
                pending[p] = c
            if kind == STRAIGHT or kind == LIGHT:  # Module._sanitise
                if not (np.isfinite(out[m, 0]) and np.isfinite(out[m, 1])):
                    nonfinite[m, p] += 1
                    out[m, 0] = 0.0
                    out[m, 1] = 0.0
                    defer[m] = True
        for r in range(n_res):
            w = winners[p, r]
            for k in range(2):
                commands[r, p, k] = last[r, p, k] if hold[r] else 0.0
            if w >= 0 and drives[w, r] and not defer[w] and ints[w, K_KIND] != AVOID:
                for k in range(2):
                    commands[r, p, k] = _clip(out[w, k], low[r], high[r])
    return n_rows


@njit(cache=True, error_model="numpy")
def sample(e, rows, n_rows, keys, counter, table, action, policy, commands, wheels, low, high):  # type: ignore[no-untyped-def]
    """The avoid learner's softmax from ``e = exp(logits)``, its draw (the entry's stream,
    counter already advanced) and the wheels of the drawn action, for ``rows[:n_rows]``."""
    for i in range(n_rows):
        p = rows[i]
        s = 0.0
        for j in range(4):
            s += e[i, j]
        s = 0.0 + s
        u = _uniform(keys[p], counter[p])
        c = 0.0
        n_above = 0
        for j in range(4):
            pj = e[i, j] / s
            policy[p, j] = pj
            c = pj if j == 0 else c + pj
            if u > c:
                n_above += 1
        a = min(n_above, 3)
        action[p] = a
        for k in range(2):
            commands[wheels, p, k] = _clip(table[a, k], low[wheels], high[wheels])
