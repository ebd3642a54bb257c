"""Occupancy grids and 8-connected octile A*, computed by the Rust core.

Cells are ``(row, col)`` of a 2-D ``(rows, cols)`` occupancy array (``True`` = blocked). A step to
one of the 4 orthogonal neighbours costs 1, a step to one of the 4 diagonal neighbours costs
sqrt(2) and needs both orthogonal cells it passes to be free (no corner cutting, the MovingAI
benchmark convention). The search is exactly optimal; see ``docs/grid.md`` for the input rules,
the size limit and why the octile costs are exact.

>>> import numpy as np
>>> from aahp import grid
>>> occupied = np.zeros((3, 4), dtype=bool)
>>> occupied[1, :3] = True
>>> path, cost = grid.astar(occupied, (0, 0), (2, 0))  # around the wall, cutting no corner
>>> path.tolist()
[[0, 0], [0, 1], [0, 2], [0, 3], [1, 3], [2, 3], [2, 2], [2, 1], [2, 0]]
>>> cost
8.0
"""

from __future__ import annotations

from typing import Any

import numpy as np
import numpy.typing as npt

from aahp import _aahp

__all__ = ["MAX_CELLS", "astar"]

MAX_CELLS: int = _aahp.GRID_MAX_CELLS
"""Largest number of cells an occupancy grid may have (2**28); larger grids raise TooLargeError."""

IntArray = npt.NDArray[np.int64]
BoolArray = npt.NDArray[np.bool_]


def _occupancy(occupied: Any) -> BoolArray:
    """``occupied`` as a C-contiguous bool ``(rows, cols)`` array, or a GridError saying why not."""
    try:
        a = np.asarray(occupied)
    except (TypeError, ValueError) as e:  # ragged nested sequences
        raise _aahp.GridError(f"occupied is not a rectangular array: {e}") from None
    if a.ndim != 2:
        raise _aahp.GridError(
            f"occupied must be a 2-D (rows, cols) array, got {a.ndim}-D shape {a.shape}"
        )
    _aahp.check_grid_shape(*a.shape)  # GridError if empty, TooLargeError above MAX_CELLS
    if a.dtype == np.bool_:
        return np.ascontiguousarray(a)
    if a.dtype.kind not in "iuf":
        raise _aahp.GridError(
            f"occupied must be a bool array or hold only the numbers 0 and 1, got dtype {a.dtype}"
        )
    binary = (a == 0) | (a == 1)
    if not binary.all():
        row, col = (int(i) for i in np.argwhere(~binary)[0])
        raise _aahp.GridError(
            f"occupied must hold only 0 and 1 (1 = occupied), got {a[row, col].item()!r} "
            f"at (row {row}, col {col})"
        )
    return np.ascontiguousarray(a != 0)


def _cell(x: Any, name: str, shape: tuple[int, ...]) -> tuple[int, int]:
    """``x`` as a ``(row, col)`` pair of ints inside ``shape``, or an EndpointError."""
    if isinstance(x, np.ndarray):
        x = x.tolist() if x.ndim == 1 else x
    if not isinstance(x, (tuple, list)) or len(x) != 2:
        raise _aahp.EndpointError(f"{name} must be a (row, col) pair of ints, got {x!r}")
    for v in x:
        if isinstance(v, (bool, np.bool_)) or not isinstance(v, (int, np.integer)):
            raise _aahp.EndpointError(f"{name} must be a (row, col) pair of ints, got {x!r}")
    row, col = int(x[0]), int(x[1])
    rows, cols = shape
    if not (0 <= row < rows and 0 <= col < cols):
        raise _aahp.EndpointError(f"{name} ({row}, {col}) is outside the {rows}x{cols} grid")
    return row, col


def astar(occupied: Any, start: Any, goal: Any) -> tuple[IntArray, float] | None:
    """Shortest 8-connected octile path between two cells of an occupancy grid.

    Parameters
    ----------
    occupied : array_like, shape (rows, cols)
        ``True`` (or 1) = blocked. A bool array, or an integer or float array holding only 0 and 1.
        At least 1x1 and at most :data:`MAX_CELLS` cells.
    start, goal : (int, int)
        ``(row, col)`` cells (tuple, list or 1-D array of two ints), inside the grid and free.

    Returns
    -------
    (path, cost) or None
        ``path`` is an ``(K, 2)`` int64 array of the cells ``start..goal`` (``K = 1`` when they are
        equal), ``cost`` its octile length (1 per orthogonal step, sqrt(2) per diagonal one, in
        cells). ``None`` when the goal cannot be reached.

    Raises
    ------
    GridError
        ``occupied`` is not a 2-D array, is empty, has a non-numeric dtype or values other than 0/1.
    TooLargeError
        ``occupied`` has more than :data:`MAX_CELLS` cells.
    EndpointError
        ``start`` or ``goal`` is not a pair of ints, lies outside the grid or on an occupied cell.

    Notes
    -----
    The grid is copied into the Rust core and searched without holding the GIL.

    Examples
    --------
    >>> import numpy as np
    >>> from aahp import grid
    >>> path, cost = grid.astar(np.zeros((3, 5), dtype=bool), (0, 0), (2, 4))
    >>> path.tolist(), round(cost, 6)
    ([[0, 0], [1, 1], [2, 2], [2, 3], [2, 4]], 4.828427)
    >>> wall = np.array([[0, 1, 0], [0, 1, 0]])
    >>> grid.astar(wall, (0, 0), (0, 2)) is None
    True
    """
    grid = _occupancy(occupied)
    found = _aahp.astar(grid, _cell(start, "start", grid.shape), _cell(goal, "goal", grid.shape))
    return found
