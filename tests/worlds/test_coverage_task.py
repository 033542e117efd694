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


def _row(y: float) -> np.ndarray:
    """A walk across the box along ``y`` in 5 cm steps, as ``(T, 1, 3)`` poses."""
    x = np.linspace(-1.4, 1.4, 57)
    return np.stack([x, np.full_like(x, y), np.zeros_like(x)], axis=1)[:, None, :]


def _reach_task(reach: float, walls: list[list[float]]):
    task = _task(reach=reach)
    task.see_walls(np.array(walls, dtype=float).reshape(-1, 4))
    return task


def test_a_reach_counts_the_cells_a_disc_round_the_centre_overlaps() -> None:
    # along the middle of the top row: the centre alone enters 10 cells; the body (6.5 cm)
    # stays inside the row; the body and its 20 cm of IR reach 1.085 m, into the next row
    for reach, cells in ((0.0, 10), (0.065, 10), (0.265, 20)):
        task = _reach_task(reach, [])
        _walk(task, _row(1.35))
        assert task.fitness()[0] == pytest.approx(cells / 100), reach
    # 3 cm above a row boundary the body overlaps both rows
    task = _reach_task(0.065, [])
    _walk(task, _row(1.23))
    assert task.fitness()[0] == pytest.approx(0.20)


def test_a_wall_hides_the_cells_behind_it_and_a_gap_shows_them() -> None:
    # a wall on the boundary y = 0.9 between the second and third rows; the walk 10 cm
    # above it reaches 0.735 m, into the third row, but may not see it
    whole = [[-1.5, 0.9, 1.5, 0.9]]
    task = _reach_task(0.265, whole)
    _walk(task, _row(1.0))
    assert task.fitness()[0] == pytest.approx(0.20)  # the rows at 1.2-1.5 and 0.9-1.2
    open_ = _reach_task(0.265, [])
    _walk(open_, _row(1.0))
    assert open_.fitness()[0] == pytest.approx(0.30)
    # a 0.6 m gap at x in [-0.3, 0.3] shows the two cells under it (and, aslant through the
    # gap, at most one more either side)
    gapped = _reach_task(0.265, [[-1.5, 0.9, -0.3, 0.9], [0.3, 0.9, 1.5, 0.9]])
    _walk(gapped, _row(1.0))
    seen = round(gapped.fitness()[0] * 100) - 20
    assert 2 <= seen <= 4
    visited = gapped._grid.visited[0].reshape(10, 10)  # rows by y, columns by x
    assert visited[7, 4] and visited[7, 5]             # y 0.6-0.9, x -0.3-0.3
    assert not visited[7, :3].any() and not visited[7, 7:].any()


def test_a_reach_without_the_walls_is_an_error_not_a_silent_count() -> None:
    task = _task(reach=0.265)
    with pytest.raises(TaskError, match="needs the arena's walls"):
        task.see_poses(np.zeros((1, 3)))
    with pytest.raises(TaskError, match=r"reach: got -0.1"):
        task_params("coverage", {"reach": -0.1})


def test_obstacles_hide_what_is_behind_them_too() -> None:
    from evosub.spec.scenes import load_scene
    from evosub.worlds.tasks import scene_walls

    scene, _, _ = load_scene("coverage_f")  # four pillars of 0.15 m and a 0.3 m block
    walls = scene_walls(scene)
    assert walls.shape == (4 + 4 * 16 + 4, 4)
    # 7 cm below the pillar at (-0.6, 0.6): the two cells above the pillar's centre (y 0.6-0.9)
    # are 0.22 m away, within reach, but behind the pillar; the four of the robot's own row
    # and the row below are in sight
    at = np.array([[-0.6, 0.6 - 0.15 - 0.07]])
    seen, bare = CoverageGrid(BOX, 0.3, 1), CoverageGrid(BOX, 0.3, 1)
    seen.visit(at, reach=0.265, walls=walls)
    bare.visit(at, reach=0.265)
    above = [7 * 10 + 2, 7 * 10 + 3]  # row y 0.6-0.9, columns x -0.9-(-0.6) and -0.6-(-0.3)
    assert bare.visited[0, above].all() and not seen.visited[0, above].any()
    assert seen.counts()[0] == bare.counts()[0] - 2 == 4


def test_a_box_outline_turns_with_its_yaw_in_degrees(tmp_path) -> None:
    from evosub.spec.scenes import load_scene
    from evosub.worlds.tasks import scene_walls

    text = (
        "name: turned\narena: {size: [3.0, 3.0], wall_thickness: 0.05}\n"
        "control_dt: 0.1\nphysics_dt: 0.025\n"
        "obstacles:\n  - {shape: box, position: [0.5, 0.0], size: [0.6, 0.1], yaw: 90}\n"
        "robots:\n  - {model: type1, pose: [-1.0, -1.0, 0]}\n"
    )
    path = tmp_path / "turned.yaml"
    path.write_text(text)
    scene, _, _ = load_scene(path)
    box = scene_walls(scene)[4:]  # after the arena's four sides
    xs, ys = box[:, [0, 2]], box[:, [1, 3]]
    # turned a quarter: 0.1 m across in x, 0.6 m along y
    np.testing.assert_allclose([xs.min(), xs.max()], [0.45, 0.55], atol=1e-12)
    np.testing.assert_allclose([ys.min(), ys.max()], [-0.3, 0.3], atol=1e-12)
