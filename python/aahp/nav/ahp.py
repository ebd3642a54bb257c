"""The AHP decision layer (paper eqs. 1-8, Sec. III-A), computed by the Rust core.

Objectives are always in the order (distance, rotation, safety): distance and rotation are costs,
safety is a benefit.

- :func:`priority_vector`, :func:`consistency_ratio`: weights of a pairwise comparison matrix
  (eqs. 1-3) and Saaty's consistency ratio.
- :func:`full_weight_set`: the 637 weight vectors of Sec. III-A; :func:`reduced_weight_set`: our
  documented median-per-cell reduction (53 vectors at cell 0.1; see ``docs/ahp.md`` for why the
  paper's 46 cannot be derived from its text).
- :func:`candidate_weights`: one objective's candidate weights (eqs. 4-6).
- :func:`select`: eq. 8 for many weight vectors at once.

Inputs are normalised here (real numeric arrays become C-contiguous float64); every problem is
raised as a subclass of :class:`aahp.AahpError` (itself a ``ValueError``).

>>> import numpy as np
>>> from aahp import ahp
>>> rm = np.array([[1, 3, 3], [1 / 3, 1, 1], [1 / 3, 1, 1]])
>>> ahp.priority_vector(rm).round(6).tolist()
[0.6, 0.2, 0.2]
"""

from __future__ import annotations

import numbers
from typing import Any, overload

import numpy as np
import numpy.typing as npt

from aahp import _aahp

__all__ = [
    "candidate_weights",
    "consistency_ratio",
    "full_weight_set",
    "priority_vector",
    "reduced_weight_set",
    "select",
]

FloatArray = npt.NDArray[np.float64]


def _real_array(x: Any, name: str, shape_error: type[Exception]) -> FloatArray:
    """``x`` as a C-contiguous float64 array; not array-like, ragged or non-real raises."""
    try:
        a = np.asarray(x)
    except (TypeError, ValueError) as e:  # ragged nested sequences
        raise shape_error(f"{name} is not a rectangular array: {e}") from None
    if a.dtype.kind not in "iuf":
        raise _aahp.ShapeError(f"{name} must be a real numeric array, got dtype {a.dtype}")
    # Not ascontiguousarray: it turns a 0-d input into shape (1,).
    return np.asarray(a, dtype=np.float64, order="C")


def _matrix(rm: Any) -> FloatArray:
    a = _real_array(rm, "rm", _aahp.InvalidMatrixError)
    if a.ndim != 2 or a.shape[0] != a.shape[1]:
        raise _aahp.InvalidMatrixError(f"rm must be a square 2-D matrix, got shape {a.shape}")
    return a


def _str(x: Any, name: str) -> str:
    if not isinstance(x, str):
        raise _aahp.UnknownMethodError(f"{name} must be a string, got {x!r}")
    return x


def _flag(x: Any, name: str) -> bool:
    if not isinstance(x, (bool, np.bool_)):
        raise _aahp.InvalidValueError(f"{name} must be True or False, got {x!r}")
    return bool(x)


def _float(x: Any, name: str) -> float:
    if isinstance(x, np.ndarray) and x.ndim == 0:
        x = x[()]
    if isinstance(x, (bool, np.bool_)) or not isinstance(x, numbers.Real):
        raise _aahp.InvalidValueError(f"{name} must be a real number, got {x!r}")
    return float(x)


def priority_vector(rm: npt.ArrayLike, method: str = "mean") -> FloatArray:
    """Weights of a pairwise comparison matrix (paper eqs. 1-3), summing to 1.

    Parameters
    ----------
    rm : array_like, shape (n, n)
        A positive reciprocal matrix: finite entries ``> 0``, ``rm[i, i] = 1`` and
        ``rm[j, i] = 1 / rm[i, j]`` within ``1e-9`` (``|a_ij * a_ji - 1| <= 1e-9``), typically on
        Saaty's 1-9 scale and its reciprocals. Write ``1/3``, not ``0.333``.
    method : {"mean", "eigen"}
        ``"mean"``: the paper's eqs. 2-3, divide each column by its sum and average each row.
        ``"eigen"``: Saaty's principal right eigenvector, normalised to sum 1.

    Returns
    -------
    ndarray, shape (n,), float64
        The weights. For a consistent matrix ``rm[i, j] = w[i] / w[j]`` both methods give
        ``w / w.sum()``.

    Raises
    ------
    InvalidMatrixError
        Not a square 2-D matrix, empty, or an entry that is not finite, not positive or not
        reciprocal (the message names it).
    ShapeError
        A non-numeric dtype.
    UnknownMethodError
        ``method`` is not ``"mean"`` or ``"eigen"``.
    TooLargeError
        ``method="eigen"`` with ``n > 512``.

    Examples
    --------
    >>> import numpy as np
    >>> rm = np.array([[1, 2, 4], [1 / 2, 1, 4], [1 / 4, 1 / 4, 1]])
    >>> priority_vector(rm).round(4).tolist()
    [0.5438, 0.346, 0.1103]
    >>> priority_vector(rm, method="eigen").round(4).tolist()
    [0.5469, 0.3445, 0.1085]
    """
    return _aahp.priority_vector(_matrix(rm), _str(method, "method"))


def consistency_ratio(rm: npt.ArrayLike) -> float:
    """Saaty's consistency ratio ``CR = ((lambda_max - n) / (n - 1)) / RI(n)``.

    ``lambda_max`` is the principal eigenvalue; ``RI`` is Saaty's random index table
    (``RI(3) = 0.58``, ..., ``RI(15) = 1.59``; see ``docs/ahp.md``). CR is 0 for ``n <= 2`` and
    exactly 0 for a consistent matrix; below 0.1 is conventionally acceptable.

    Parameters
    ----------
    rm : array_like, shape (n, n)
        As for :func:`priority_vector`, with ``n <= 15``.

    Returns
    -------
    float

    Raises
    ------
    InvalidMatrixError
        As for :func:`priority_vector`, and for ``n > 15``.
    ShapeError
        A non-numeric dtype.

    Examples
    --------
    >>> consistency_ratio([[1, 2, 4], [1 / 2, 1, 2], [1 / 4, 1 / 2, 1]])
    0.0
    >>> round(consistency_ratio([[1, 2, 4], [1 / 2, 1, 4], [1 / 4, 1 / 4, 1]]), 4)
    0.0462
    """
    return _aahp.consistency_ratio(_matrix(rm))


def full_weight_set() -> FloatArray:
    """The paper's 637 weight vectors (Sec. III-A).

    All integer triples ``o = (o1, o2, o3)`` with ``1 <= oi <= 9`` and ``gcd(o1, o2, o3) = 1``
    (the "9^3 RMs" with repeated ratios removed), each giving ``W = o / sum(o)``; sorted
    lexicographically by ``o``.

    Returns
    -------
    ndarray, shape (637, 3), float64
        One weight vector (distance, rotation, safety) per row.

    Examples
    --------
    >>> w = full_weight_set()
    >>> w.shape
    (637, 3)
    >>> w[1].tolist()  # o = (1, 1, 2)
    [0.25, 0.25, 0.5]
    """
    return _aahp.full_weight_set()


def reduced_weight_set(cell: float = 0.1, *, min_members: int = 1) -> FloatArray:
    """Our median-per-cell reduction of the 637 vectors (53 at ``cell=0.1``).

    Each vector of :func:`full_weight_set` goes into the square cell
    ``(floor(W1 / cell), floor(W2 / cell))``, computed exactly (for ``cell = 1/k`` as the integer
    ``(k * o1) // (o1 + o2 + o3)``); each occupied cell with at least ``min_members`` vectors is
    represented by the component-wise median of its members' ``(W1, W2)``, with
    ``W3 = 1 - W1 - W2``. Rows are sorted by cell, ``floor(W1 / cell)`` first.

    The rule is ours: the paper reports 46 vectors but its text does not determine the rule (see
    ``docs/ahp.md``). ``min_members=2`` (dropping the 7 single-vector cells) happens to give 46.

    Parameters
    ----------
    cell : float
        The cell side, finite and ``> 0``. Cells below 1/1024 behave as 1/1024 (every vector in
        its own cell: all 637); cells of 1 or more give one vector.
    min_members : int, keyword-only
        The fewest vectors a cell needs to be kept, ``>= 1``.

    Returns
    -------
    ndarray, shape (m, 3), float64

    Raises
    ------
    InvalidValueError
        A non-finite or non-positive ``cell``, or ``min_members < 1``.

    Examples
    --------
    >>> reduced_weight_set().shape
    (53, 3)
    >>> reduced_weight_set(0.1, min_members=2).shape
    (46, 3)
    """
    if isinstance(min_members, (bool, np.bool_)) or not isinstance(min_members, (int, np.integer)):
        raise _aahp.InvalidValueError(f"min_members must be an integer, got {min_members!r}")
    if min_members < 1:
        raise _aahp.InvalidValueError(f"min_members must be >= 1, got {min_members}")
    return _aahp.reduced_weight_set(_float(cell, "cell"), min(int(min_members), 1 << 32))


def candidate_weights(
    values: npt.ArrayLike,
    benefit: bool = False,
    offset: float = 0.0,
    relative: bool = False,
    method: str = "closed",
) -> FloatArray:
    """One objective's weights over g candidates (paper eqs. 4-6), summing to 1.

    With ``q = values - (values.min() if relative else 0) + offset``, the ratio quantity of eq. 4
    is ``p = 1 / q`` for a cost and ``p = q`` for a benefit; the ratio matrix
    ``E[l, m] = p[l] / p[m]`` is consistent, so eqs. 5-6 give ``p / p.sum()``. ``offset`` softens
    the ratios (a larger offset pulls the weights towards uniform); ``relative`` measures values
    from the best cost (the worst benefit). With ``offset = 0`` the undefined cases are the limit
    ``offset -> 0+``: zero costs share all the weight equally (the others get 0); benefits that
    are all zero give uniform weights. Never NaN.

    Parameters
    ----------
    values : array_like, shape (g,)
        The objective's value per candidate: finite and ``>= 0``, ``g >= 1``.
    benefit : bool
        ``True`` for a benefit (safety), ``False`` for a cost (distance, rotation).
    offset : float
        The softening constant, finite and ``>= 0``.
    relative : bool
        Shift the values by their minimum first.
    method : {"closed", "pairwise"}
        ``"closed"``: the O(g) form ``p / p.sum()``. ``"pairwise"``: the literal O(g^2) ratio
        matrix, column normalisation and row means (at most 4096 candidates).

    Returns
    -------
    ndarray, shape (g,), float64

    Raises
    ------
    InvalidValueError
        Empty values; a NaN, infinite or negative value; a NaN, infinite or negative offset; a
        non-bool flag.
    ShapeError
        ``values`` not 1-D, or a non-numeric dtype.
    UnknownMethodError
        ``method`` is not ``"closed"`` or ``"pairwise"``.
    TooLargeError
        More than 4096 candidates with ``method="pairwise"``.

    Examples
    --------
    >>> candidate_weights([1.0, 2.0, 4.0]).round(4).tolist()
    [0.5714, 0.2857, 0.1429]
    >>> candidate_weights([0.0, 100.0, 100.0], benefit=True).tolist()
    [0.0, 0.5, 0.5]
    >>> candidate_weights([0.0, 0.3, 0.0]).tolist()  # zero costs share the weight
    [0.5, 0.0, 0.5]
    >>> candidate_weights([2.0, 3.0, 5.0], offset=1.0, relative=True).round(4).tolist()
    [0.5714, 0.2857, 0.1429]
    """
    v = _real_array(values, "values", _aahp.ShapeError)
    if v.ndim != 1:
        raise _aahp.ShapeError(f"values must be 1-D, got shape {v.shape}")
    return _aahp.candidate_weights(
        v,
        _flag(benefit, "benefit"),
        _float(offset, "offset"),
        _flag(relative, "relative"),
        _str(method, "method"),
    )


@overload
def select(w_cand: npt.ArrayLike, w_obj: tuple[float, float, float]) -> int: ...
@overload
def select(w_cand: npt.ArrayLike, w_obj: npt.ArrayLike) -> npt.NDArray[np.int64] | int: ...
def select(w_cand: npt.ArrayLike, w_obj: npt.ArrayLike) -> npt.NDArray[np.int64] | int:
    """The chosen candidate per weight vector (paper eq. 8): argmax of ``w_cand @ w_obj.T``.

    One ``(g, 3) @ (3, K)`` product and a column-wise argmax, in one pass in the core. Ties go to
    the **smaller candidate index** (the first maximum, like ``numpy.argmax``).

    Parameters
    ----------
    w_cand : array_like, shape (g, 3)
        Each candidate's weights on (distance, rotation, safety) (eq. 7), ``g >= 1``, finite.
    w_obj : array_like, shape (K, 3) or (3,)
        K objective-weight vectors, or a single one.

    Returns
    -------
    ndarray, shape (K,), int64, or int
        The chosen candidate index per vector; a plain ``int`` when ``w_obj`` is a single
        ``(3,)`` vector.

    Raises
    ------
    ShapeError
        ``w_cand`` not ``(g, 3)``, ``w_obj`` not ``(K, 3)`` or ``(3,)``, or a non-numeric dtype.
    InvalidValueError
        An empty ``w_cand``, or a NaN or infinite entry.

    Examples
    --------
    >>> w_cand = [[0.5, 0.2, 0.3], [0.2, 0.5, 0.3], [0.3, 0.3, 0.4]]
    >>> select(w_cand, [[0.6, 0.2, 0.2], [0.2, 0.6, 0.2], [0.2, 0.2, 0.6]]).tolist()
    [0, 1, 2]
    >>> select(w_cand, (0.6, 0.2, 0.2))
    0
    """
    c = _real_array(w_cand, "w_cand", _aahp.ShapeError)
    o = _real_array(w_obj, "w_obj", _aahp.ShapeError)
    if c.ndim != 2 or c.shape[1] != 3:
        raise _aahp.ShapeError(f"w_cand must have shape (g, 3), got {c.shape}")
    if o.shape == (3,):
        return int(_aahp.select(c, o.reshape(1, 3))[0])
    if o.ndim != 2 or o.shape[1] != 3:
        raise _aahp.ShapeError(f"w_obj must have shape (K, 3) or (3,), got {o.shape}")
    return _aahp.select(c, o)
