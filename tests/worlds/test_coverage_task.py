"""The generality paper's coverage fitness against hand-built paths: cells of 0.3 m over a 3 x 3 m
box."""

from __future__ import annotations

import numpy as np
import pytest

from evosub.worlds.tasks import CoverageGrid, TaskError, make_task, task_params

BOX = (-1.5, -1.5, 1.5, 1.5)


def _task(batch: int = 1, **params: object):
    task = make_task("coverage", task_params("coverage", params), life=10)
    task.reset(batch, BOX)
    task.start_trial(0, np.zeros(batch, dtype=np.int64))
    return task


def _walk(task, path: np.ndarray) -> None:
    """Feed ``path`` ``(T, P, 3)`` as the episode runner does: start pose, then one per step."""
    task.see_poses(path[0])
    for pose in path[1:]:
        task.step({}, {}, {})
        task.see_poses(pose)


def test_the_grid_of_a_3_m_box_has_100_cells_of_0_3_m() -> None:
    grid = CoverageGrid(BOX, 0.3, batch=2)
    assert (grid.nx, grid.ny, grid.total) == (10, 10, 100)
    assert CoverageGrid(BOX, 0.4, 1).total == 64  # 7.5 cells a side: a last partial one
    assert CoverageGrid((-np.inf, -np.inf, np.inf, np.inf), 0.3, 1).total == 0


def test_a_straight_row_across_the_box_visits_ten_cells_and_the_start_counts() -> None:
    x = np.linspace(-1.4, 1.4, 57)  # 5 cm steps along y = 1.35 (the top row of cells)
    path = np.stack([x, np.full_like(x, 1.35), np.zeros_like(x)], axis=1)[:, None, :]
    task = _task()
    task.see_poses(path[0])
    assert task.fitness()[0] == pytest.approx(0.01)  # the start cell alone
    _walk(task, path)
    assert task.fitness()[0] == pytest.approx(0.10)


def test_a_diagonal_visits_the_cells_it_crosses_and_revisits_count_once() -> None:
    # corner to corner and back: the 10 diagonal cells plus one neighbour per crossing of a
    # grid corner is avoided by staying 1 cm off the exact diagonal's corners
    t = np.linspace(0.0, 1.0, 301)
    xy = np.stack([-1.45 + 2.9 * t, -1.45 + 2.9 * t + 0.01], axis=1)
    back = xy[::-1]
    path = np.concatenate([xy, back])
    poses = np.concatenate([path, np.zeros((len(path), 1))], axis=1)[:, None, :]
    cells = {(int(np.floor((x + 1.5) / 0.3)), int(np.floor((y + 1.5) / 0.3))) for x, y in path}
    task = _task()
    _walk(task, poses)
    assert task.fitness()[0] == pytest.approx(len(cells) / 100)
    assert 10 <= len(cells) <= 19


def test_entries_are_independent_and_points_outside_the_box_count_nothing() -> None:
    a = np.array([[-1.4, -1.4, 0.0], [-1.0, -1.4, 0.0], [-0.6, -1.4, 0.0]])  # 3 cells
    b = np.array([[5.0, 5.0, 0.0], [5.0, 5.0, 0.0], [0.1, 0.1, 0.0]])  # 1 cell, 2 outside
    task = _task(batch=2)
    _walk(task, np.stack([a, b], axis=1))
    np.testing.assert_allclose(task.fitness(), [0.03, 0.01])


def test_a_robot_that_did_not_move_for_a_step_is_done_and_counts_no_more() -> None:
    still = np.array([[-1.4, -1.4, 0.3], [-1.0, -1.4, 0.3], [-1.0, -1.4, 0.3], [0.5, 0.5, 0.3]])
    moving = still + np.arange(4)[:, None] * np.array([0.0, 0.3, 0.0])
    task = _task(batch=2, stop_when_stuck=True)
    task.see_poses(np.stack([still[0], moving[0]]))
    assert not task.done().any()
    for k in range(1, 4):
        task.see_poses(np.stack([still[k], moving[k]]))
        if k == 2:
            np.testing.assert_array_equal(task.done(), [True, False])
    # entry 0 jumped after it was done (no controller could make it): not counted
    np.testing.assert_allclose(task.fitness(), [0.02, 0.04])
    task.start_trial(1, np.zeros(2, dtype=np.int64))
    assert not task.done().any()
    off = _task(batch=1)
    _walk(off, still[:, None, :])
    assert not off.done().any() and off.fitness()[0] == pytest.approx(0.03)


def test_bad_parameters_and_an_unwalled_arena_are_task_errors() -> None:
    with pytest.raises(TaskError, match=r"cell: got 0.0 \(expected a length > 0\)"):
        task_params("coverage", {"cell": 0.0})
    with pytest.raises(TaskError, match="no parameter"):
        task_params("coverage", {"cells": 0.3})
    task = make_task("coverage", task_params("coverage", {}), life=5)
    with pytest.raises(TaskError, match="walled arena"):
        task.reset(1, (-np.inf, -np.inf, np.inf, np.inf))
