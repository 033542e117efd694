"""The compiled parts of one control step of the stock locomotion modules (numba).

Three kernels, with numpy's transcendental functions between them: on this kind of machine
(AVX-512) numpy computes ``tanh``, ``exp`` and ``arctan2`` with its own SIMD code, whose last
bits differ from the C library's that numba calls (measured: 1-40 % of random inputs), while
its ``cos`` and ``hypot`` agree (``tests/accel/test_compiled.py`` holds them to numpy's, since
the kernels compute those two themselves). So the step is

1. :func:`networks`: every module's activation network up to the ``tanh`` argument, and the
   light sensors' population vector;
2. numpy: ``tanh`` of the stacked arguments, ``arctan2`` of the population vector;
3. :func:`decide`: sigmoid, latch, idle, sanitising, arbitration, time slices, every
   generator but the avoid learner's softmax, and the commands;
4. numpy: ``exp`` of the avoid learner's shifted logits, for the entries it drives;
5. :func:`sample`: its softmax, its draw and its wheels.

Every sum, minimum, maximum and comparison is numpy's, done the way numpy does it
(:mod:`evosub.accel.exact`), so the kernels' numbers are the numpy path's bit for bit.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from evosub.accel.exact import clip, maximum, minimum, pairwise, pairwise_at, row_max, uniform_at

STRAIGHT, LIGHT, FREEZE, AVOID = 0, 1, 2, 3
"""Generator kinds (``kinds`` column ``K_KIND``)."""

K_KIND, K_NIN, K_RECURRENT, K_LATCH, K_EXCLUSIVE, K_SLICE, K_DRIVES = range(7)
"""Columns of the modules' integer table. ``K_LATCH``: 0 none, 1 a charging latch that holds,
2 a charging latch switched off (never holds)."""

F_LEVEL, F_FULL, F_SPEED, F_TURN_SPEED, F_GAIN, F_MIN_LIGHT, F_NEAR = range(7)
"""Columns of the modules' float table."""

G_THRESHOLD, G_LR, G_LR_PENALTY, G_BETA, G_LOW, G_RESUME, G_PAUSE = range(7)
"""The global floats: the activity threshold, then the avoid learner's settings."""

G_BATTERY, G_FLOOR, G_PROXIMITY_SUM, G_MODE, G_HAS_PAUSE, G_WHEELS = range(6)
"""The global integers: the input block's battery and floor columns, then the avoid
learner's (``G_MODE``: 0 on, 1 off, 2 auto; ``G_WHEELS``: the wheels' resource index)."""


@njit(cache=True, error_model="numpy", inline="always")
def _copy(src, x, start):  # type: ignore[no-untyped-def]
    for p in range(src.shape[0]):
        for k in range(src.shape[1]):
            x[p, start + k] = src[p, k]


@njit(cache=True, error_model="numpy")
def networks(  # type: ignore[no-untyped-def]
    c0, c1, c2, c3, c4, c5, starts, x, cols, ints, weights, w_self, bias, prev, light_cols,
    vectors, args, light,
):
    """Lay the channels ``c0 … c5`` (``(P, width)`` each; the first ``len(starts)`` are
    used) side by side in ``x (P, C)`` from their ``starts``, then each module's
    ``0.5 · (w·x + w_self·prev + bias)`` into ``args (M, P)`` and the light population
    vector ``(vx, vy)`` into ``light (2, P)`` (when ``light_cols`` is not empty).

    ``cols (M, N)`` are the columns of ``x`` each network reads. (Separate arguments rather
    than one ``np.concatenate``: at a population's batch size numpy copies rows of 1 to 8
    values one call at a time.)
    """
    n_ch = starts.shape[0]
    for s in range(n_ch):
        if s == 0:
            _copy(c0, x, starts[0])
        elif s == 1:
            _copy(c1, x, starts[1])
        elif s == 2:
            _copy(c2, x, starts[2])
        elif s == 3:
            _copy(c3, x, starts[3])
        elif s == 4:
            _copy(c4, x, starts[4])
        else:
            _copy(c5, x, starts[5])
    n_mod, batch = args.shape
    buf = np.empty(max(cols.shape[1], 8))
    n_light = light_cols.shape[0]
    for p in range(batch):
        for m in range(n_mod):
            n = ints[m, K_NIN]
            for k in range(n):
                buf[k] = x[p, cols[m, k]] * weights[m, p, k]
            s = pairwise(buf, n)
            if ints[m, K_RECURRENT] != 0:
                s = s + w_self[m, p] * prev[m, p]
            args[m, p] = 0.5 * (s + bias[m, p])
        if n_light:
            for axis in range(2):
                for k in range(8):
                    buf[k] = x[p, light_cols[k]] * vectors[k, axis]
                light[axis, p] = pairwise(buf, 8)


@njit(cache=True, error_model="numpy")
def decide(  # type: ignore[no-untyped-def]
    x, th, light, bearing, ints, floats, gi, gf, ir_cols, links, drives, res,
    level, flags, counts, avoid_f, slices, last, weights, feats, policy, buf, streams, targets,
    levels_pm, info_b, info_i, signal, logits, rows,
):
    """Phase 1 after the sigmoid's ``tanh`` (``th (M, P)``), arbitration, time slices and
    phase 2 for every module; the avoid learner (at most one) up to its shifted logits, which
    go to ``logits`` for the entries it drives (listed in ``rows``).

    State, read and written in place (the controller's own arrays, :mod:`.compiled`):
    ``level (M, P)``; ``flags (2M + 2, P)`` bool: each module's control, each module's lock,
    the learner's pending action and learning switch; ``counts (M + 3, P)``: each module's
    non-finite count, the learner's action, window position and window count; ``avoid_f
    (2, P)``: the learner's last proximity and reinforcement; ``slices (2, P, R)``: holders
    and hold counts; ``last (R, P, 2)``: the commands; ``streams (2, P)``: the learner's
    random keys and counters. Written fresh: ``levels_pm (P, M)``, ``info_b (2, P, M)``
    (active, suppressed), ``info_i (2, P, R)`` (fresh winners, winners), ``signal (P, 1)``.

    Returns:
        How many entries the avoid learner drives (rows of ``logits`` to exponentiate).
    """
    n_mod, batch = th.shape
    n_res = drives.shape[1]
    threshold = gf[G_THRESHOLD]
    battery_col, floor_col = gi[G_BATTERY], gi[G_FLOOR]
    reach = np.zeros(n_mod, dtype=np.int64)
    edge = np.zeros(n_mod, dtype=np.int64)
    score = np.empty(n_mod)
    defer = np.zeros(n_mod, dtype=np.bool_)
    out = np.zeros((n_mod, 2))
    ir = np.empty(8)
    zbuf = np.empty(9)
    window = buf.shape[1]
    n_rows = 0
    for p in range(batch):
        ir_max = row_max(x, p, ir_cols) if ir_cols.shape[0] else 0.0
        # ---- phase 1: sigmoid, latch, idle, sanitise (Module.gate, compute_activation)
        act_bits = 0
        lock_bits = 0
        for m in range(n_mod):
            lv = 0.5 * (1.0 + th[m, p])
            latch = ints[m, K_LATCH]
            if latch == 1:
                is_held = (flags[m, p] and x[p, battery_col] < floats[m, F_FULL]
                           and x[p, floor_col] > 0.5)
                flags[n_mod + m, p] = is_held and ints[m, K_EXCLUSIVE] != 0
                if is_held:
                    lv = maximum(lv, floats[m, F_LEVEL])
            elif latch == 2:
                flags[n_mod + m, p] = False
            if ints[m, K_KIND] == AVOID and ir_max <= floats[m, F_NEAR]:
                lv = 0.0
            if not np.isfinite(lv):
                counts[m, p] += 1
                lv = 0.0
            lv = minimum(maximum(lv, 0.0), 1.0)
            level[m, p] = lv
            levels_pm[p, m] = lv
            a = lv > threshold
            info_b[0, p, m] = a
            if a:
                act_bits |= 1 << m
                if ints[m, K_EXCLUSIVE] != 0 and flags[n_mod + m, p]:
                    lock_bits |= 1 << m
                score[m] = 2.0 if (lock_bits >> m) & 1 else lv
            else:
                score[m] = -np.inf
        # ---- arbitration (evosub.arbitration.arbitrate's rule), with bit sets
        targets_open = act_bits & ~lock_bits
        any_edge = 0
        for a in range(n_mod):
            e = links[p, a] & targets_open if (act_bits >> a) & 1 else 0
            edge[a] = e
            reach[a] = e
            any_edge |= e
        supp_bits = 0
        if any_edge:
            for k in range(n_mod):
                rk = reach[k]
                for i in range(n_mod):
                    if (reach[i] >> k) & 1:
                        reach[i] |= rk
            for a in range(n_mod):
                e = edge[a]
                for b in range(n_mod):
                    if (e >> b) & 1:
                        if (reach[b] >> a) & 1:  # one cycle: only an outranking edge acts
                            if score[a] > score[b] or (score[a] == score[b] and a < b):
                                supp_bits |= 1 << b
                        else:
                            supp_bits |= 1 << b
        for m in range(n_mod):
            info_b[1, p, m] = (supp_bits >> m) & 1 != 0
        eligible = act_bits & ~supp_bits
        # ---- winners, then time slices (evosub.arbitration.timeslice)
        for r in range(n_res):
            best = -1
            best_score = -np.inf
            for m in range(n_mod):
                if (eligible >> m) & 1 and drives[m, r]:
                    if best < 0 or score[m] > best_score:
                        best = m
                        best_score = score[m]
            info_i[0, p, r] = best
            h = slices[0, p, r]
            keep = h >= 0 and (act_bits >> h) & 1 != 0 and slices[1, p, r] < ints[h, K_SLICE]
            w = h if keep else best
            if w < 0:
                slices[1, p, r] = 0
            elif w == h:
                slices[1, p, r] += 1
            else:
                slices[1, p, r] = 1
            slices[0, p, r] = w
            info_i[1, p, r] = w
        # ---- phase 2: who has control, each generator, the commands
        for m in range(n_mod):
            if ints[m, K_DRIVES] != 0:
                c = False
                for r in range(n_res):
                    if drives[m, r] and info_i[1, p, r] == m:
                        c = True
            else:
                c = level[m, p] > threshold
            flags[m, p] = c
            kind = ints[m, K_KIND]
            defer[m] = False
            if kind == STRAIGHT:  # finite (make_plan checks): nothing to sanitise
                out[m, 0] = floats[m, F_SPEED]
                out[m, 1] = floats[m, F_SPEED]
            elif kind == LIGHT:
                vx, vy, b = light[0, p], light[1, p], bearing[p]
                if c or not (np.isfinite(vx) and np.isfinite(vy) and np.isfinite(b)):
                    # (with finite inputs and settings the output is finite, and unused
                    # unless the module has control)
                    speed = floats[m, F_SPEED]
                    turn = clip(floats[m, F_GAIN] * b / (np.pi / 2), -1.0, 1.0) * floats[
                        m, F_TURN_SPEED]
                    forward = speed * clip(np.cos(b), 0.0, 1.0)
                    if np.hypot(vx, vy) < floats[m, F_MIN_LIGHT]:
                        out[m, 0] = speed
                        out[m, 1] = speed
                    else:
                        out[m, 0] = clip(forward - turn, -1.0, 1.0)
                        out[m, 1] = clip(forward + turn, -1.0, 1.0)
                    if not (np.isfinite(out[m, 0]) and np.isfinite(out[m, 1])):
                        counts[m, p] += 1  # Module._sanitise
                        out[m, 0] = 0.0
                        out[m, 1] = 0.0
                        defer[m] = True
            elif kind == FREEZE:
                defer[m] = True
            else:  # AVOID: the reinforcement of the last executed action, learning
                for k in range(8):
                    ir[k] = x[p, ir_cols[k]]
                prox = pairwise(ir, 8) if gi[G_PROXIMITY_SUM] else ir_max
                had = flags[2 * n_mod, p]
                rein = 1.0 if (prox < avoid_f[0, p] or prox <= gf[G_LOW]) else -1.0
                avoid_f[1, p] = rein if had else 0.0
                if had:
                    pos = counts[n_mod + 1, p]
                    buf[p, pos] = rein
                    counts[n_mod + 1, p] = (pos + 1) % window
                    counts[n_mod + 2, p] = min(counts[n_mod + 2, p] + 1, window)
                    if flags[2 * n_mod + 1, p]:
                        a = counts[n_mod, p]
                        good = rein > 0
                        step = gf[G_LR] if good else gf[G_LR_PENALTY]
                        target = 0 if good else 1
                        for j in range(4):
                            t = targets[target, a, j] - policy[p, j]
                            for k in range(9):
                                weights[p, j, k] = weights[p, j, k] + step * (t * feats[p, k])
                n_in = counts[n_mod + 2, p]
                mean = pairwise_at(buf, p, window) / np.float64(max(n_in, 1))
                if gi[G_MODE] == 2 and n_in >= window:
                    if mean < gf[G_RESUME]:
                        flags[2 * n_mod + 1, p] = True
                    if gi[G_HAS_PAUSE] and mean >= gf[G_PAUSE]:
                        flags[2 * n_mod + 1, p] = False
                if np.isfinite(mean):
                    signal[p, 0] = mean
                else:
                    signal[p, 0] = 0.0
                    counts[m, p] += 1
                streams[1, p] += np.uint64(1)
                if c:  # its policy's shifted logits, for the entries it drives
                    for k in range(8):
                        feats[p, k] = ir[k]
                    feats[p, 8] = 1.0
                    for j in range(4):
                        for k in range(9):
                            zbuf[k] = weights[p, j, k] * feats[p, k]
                        z = pairwise(zbuf, 9)
                        if gf[G_BETA] != 1.0:
                            z = z * gf[G_BETA]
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
                avoid_f[0, p] = prox
                flags[2 * n_mod, p] = c
        for r in range(n_res):
            w = info_i[1, p, r]
            if w >= 0 and not defer[w] and ints[w, K_KIND] != AVOID:
                for k in range(2):
                    last[r, p, k] = clip(out[w, k], res[1, r], res[2, r])
            elif res[0, r] == 0.0 or (w >= 0 and ints[w, K_KIND] == AVOID):
                for k in range(2):  # the default (wheels stop); the learner's: sample()
                    last[r, p, k] = 0.0
    return n_rows


@njit(cache=True, error_model="numpy")
def sample(e, rows, n_rows, streams, table, counts, policy, last, gi, res):  # type: ignore[no-untyped-def]
    """The avoid learner's softmax from ``e = exp(logits)``, its draw (the entry's stream,
    counter already advanced) and the wheels of the drawn action, for ``rows[:n_rows]``;
    ``counts[-3]`` is its action (see :func:`decide`)."""
    wheels = gi[G_WHEELS]
    action = counts.shape[0] - 3
    for i in range(n_rows):
        p = rows[i]
        s = 0.0
        for j in range(4):
            s += e[i, j]
        s = 0.0 + s
        u = uniform_at(streams[0, p], streams[1, p])
        c = 0.0
        n_above = 0
        for j in range(4):
            pj = e[i, j] / s
            policy[p, j] = pj
            c = pj if j == 0 else c + pj
            if u > c:
                n_above += 1
        a = min(n_above, 3)
        counts[action, p] = a
        for k in range(2):
            last[wheels, p, k] = clip(table[a, k], res[1, wheels], res[2, wheels])
