"""Smoothing filters for sampled curves: a zero-phase low-pass Butterworth filter and the
Savitzky-Golay filter, on plain ``(F, ...)`` arrays, time along axis 0.

They give what ``scipy.signal``'s ``butter`` with ``filtfilt`` (odd padding) and
``savgol_filter`` (``mode="interp"``) give, to rounding, and are built on numpy alone:
importing ``scipy.signal`` costs about a second (it imports scipy's statistics, interpolation
and optimisation), more than analysing a short take, on every command and every corpus worker,
and even ``scipy.linalg`` 0.13-0.18 s.

Butterworth. The analog prototype's ``n`` poles ``exp(i pi (2k + n + 1) / 2n)``, scaled to the
cutoff pre-warped for the bilinear transform (``2 fs tan(pi fc / fs)``) and mapped to the
z-plane by it, give the recursion ``sum_k a_k y[t-k] = sum_k b_k x[t-k]`` (``a_0 = 1``, the
``n`` zeros at ``z = -1``, unit gain at 0 Hz). Run forwards it starts in the steady state of
its first input sample (as if the input had been that value forever), then backwards over the
output from the steady state of its last sample (``scipy.signal.lfilter_zi``'s start), over
the curve padded at each end with its odd reflection. The recursion runs as a cascade of
second-order ones, one per pair of poles (``1 + a1 z^-1 + a2 z^-2``), each well conditioned
where the whole fourth-order one, its poles crowded near 1 at high frame rates, is not; each
is solved ``BLOCK`` samples at a time: a block's response to its own inputs is one matrix
product with the recursion's impulse response, and what each block hands the next (its last
two outputs) follows from the blocks before it in ``log2(blocks)`` doubling steps. Against an
exact solve (in long double) of the fourth-order recursion at 6 Hz, the result is within 3e-13
of the output's largest value at 120 fps, 2e-10 at 1,000 fps (LAPACK's sequential banded solve,
``dtbtrs``: 4e-14 and 5e-11).

Savitzky-Golay. Each sample is replaced by the value (or derivative) at its centre of the
polynomial of ``polyorder`` fitted by least squares to the ``window`` samples around it;
within ``window // 2`` of either end, by the polynomial fitted to the first (last) ``window``
samples, evaluated there.
"""

from __future__ import annotations

import functools
import math

import numpy as np

from motionscope.errors import MotionscopeError


def butterworth_lowpass(order: int, cutoff_hz: float, fps: float) -> tuple[np.ndarray, np.ndarray]:
    """``(b, a)``: the ``(order + 1,)`` numerator and denominator of the digital low-pass
    Butterworth filter of ``order`` at ``cutoff_hz`` for samples at ``fps`` (``a[0] == 1``)."""
    k = np.arange(order)
    prototype = np.exp(1j * np.pi * (2 * k + order + 1) / (2 * order))
    warped = 2 * fps * math.tan(math.pi * cutoff_hz / fps)
    analog = warped * prototype
    poles = (2 * fps + analog) / (2 * fps - analog)
    gain = np.real(warped**order / np.prod(2 * fps - analog))
    b = gain * np.poly(-np.ones(order))
    a = np.real(np.poly(poles))
    return b, a


def zero_phase(b: np.ndarray, a: np.ndarray, curve: np.ndarray, padlen: int) -> np.ndarray:
    """``curve`` (``(F, ...)``, ``F > padlen``) filtered by ``(b, a)`` forwards and backwards,
    over its ends padded by ``padlen`` samples of odd reflection; the same shape."""
    if not 0 <= padlen < len(curve):
        raise MotionscopeError(f"padding of {padlen} samples needs a curve longer than that, got {len(curve)}")
    series = np.asarray(curve, dtype=np.float64).reshape(len(curve), -1).T  # (M, F)
    length = series.shape[1]
    padded = np.empty((len(series), length + 2 * padlen))  # (M, F + 2 padlen): each curve's samples contiguous
    padded[:, padlen : padlen + length] = series
    padded[:, :padlen] = 2 * series[:, :1] - series[:, padlen:0:-1]
    padded[:, padlen + length :] = 2 * series[:, -1:] - series[:, -2 : -padlen - 2 : -1]
    forwards = _recursion(b, a, padded)
    backwards = _recursion(b, a, np.ascontiguousarray(forwards[:, ::-1]))
    return np.ascontiguousarray(backwards[:, length + padlen - 1 : padlen - 1 if padlen else None : -1].T).reshape(curve.shape)


def _recursion(b: np.ndarray, a: np.ndarray, x: np.ndarray) -> np.ndarray:
    """``(M, T)`` outputs ``y`` of ``sum_k a_k y[t-k] = sum_k b_k x[t-k]`` for ``(M, T)``
    C-ordered inputs ``x`` (time along axis 1), started in the steady state of ``x[:, 0]``
    (the inputs before it ``x[:, 0]``, the outputs before it ``x[:, 0]`` times the gain at 0 Hz)."""
    n = len(a) - 1
    length = x.shape[1]
    start = x[:, :1]
    settled = start * (b.sum() / a.sum())
    driven = x * b[0]  # sum_k b_k x[t-k] less the settled outputs before t = 0: the recursion's right-hand side
    term = np.empty_like(driven)
    for k in range(1, n + 1):
        shift = min(k, length)
        np.multiply(x[:, : length - shift], b[k], out=term[:, shift:])
        term[:, :shift] = b[k] * start - a[k] * settled
        driven += term
    for a1, a2 in _sections(tuple(a.tolist())):
        driven = _second_order(a1, a2, driven)
    return driven


BLOCK = 32
"""Samples a second-order recursion is solved for at a time (``_second_order``): a block costs
``BLOCK`` multiply-adds a sample, and there are ``log2(T / BLOCK)`` doubling steps."""


@functools.lru_cache(maxsize=64)
def _sections(a: tuple[float, ...]) -> tuple[tuple[float, float], ...]:
    """``1 + a_1 z^-1 + ... + a_n z^-n`` as the product of ``(a1, a2)`` factors
    ``1 + a1 z^-1 + a2 z^-2``: one per pair of complex poles, real poles two by two, a last one
    alone (``a2 = 0``)."""
    poles = np.roots(np.asarray(a))
    pairs = [(-2 * pole.real, abs(pole) ** 2) for pole in sorted(poles[poles.imag > 0], key=lambda pole: pole.real)]
    real = sorted(poles[poles.imag == 0].real)
    while len(real) >= 2:
        first, second = real.pop(), real.pop()
        pairs.append((-(first + second), first * second))
    if real:
        pairs.append((-real[0], 0.0))
    return tuple((float(a1), float(a2)) for a1, a2 in pairs)


@functools.lru_cache(maxsize=64)
def _block_responses(a1: float, a2: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """For ``y[t] + a1 y[t-1] + a2 y[t-2] = d[t]`` over a block of ``BLOCK`` samples:
    ``(BLOCK, BLOCK)`` the response to the block's own inputs (``y = d @ response``, the
    outputs before it zero), ``(2, BLOCK)`` the response to the two outputs before it
    (``[y[-1], y[-2]] @ carried``) and ``(2, 2)`` what of them reaches the block's last two
    outputs (``[y[W-1], y[W-2]]``)."""
    impulse = np.zeros(BLOCK)
    impulse[0] = 1.0
    for t in range(1, BLOCK):
        impulse[t] = -a1 * impulse[t - 1] - (a2 * impulse[t - 2] if t > 1 else 0.0)
    lags = np.subtract.outer(np.arange(BLOCK), np.arange(BLOCK))  # row j, column t: j - t
    response = np.where(lags <= 0, impulse[np.clip(-lags, 0, BLOCK - 1)], 0.0)
    # The outputs before the block act as inputs at its start: y[-1] = 1 as d[0] = -a1,
    # d[1] = -a2; y[-2] = 1 as d[0] = -a2.
    kicks = np.zeros((2, BLOCK))
    kicks[0, :2] = -a1, -a2
    kicks[1, 0] = -a2
    carried = kicks @ response
    return response, carried, np.ascontiguousarray(carried[:, [BLOCK - 1, BLOCK - 2]])


def _second_order(a1: float, a2: float, driven: np.ndarray) -> np.ndarray:
    """``(M, T)`` ``y`` of ``y[t] + a1 y[t-1] + a2 y[t-2] = driven[t]``, the outputs before
    ``t = 0`` zero, for ``(M, T)`` ``driven``: each block's response to its own inputs, then
    the last two outputs each block hands the next, by doubling (after step ``k`` a block's
    holds what the ``2^k`` blocks up to it gave), then what they add to the block after."""
    curves, length = driven.shape
    blocks = -(-length // BLOCK)
    response, carried, last_two = _block_responses(a1, a2)
    padded = np.zeros((curves, blocks * BLOCK))
    padded[:, :length] = driven
    out = padded.reshape(curves, blocks, BLOCK) @ response
    handed = out[:, :, [BLOCK - 1, BLOCK - 2]]  # (M, blocks, 2): each block's last two outputs
    step, power = 1, last_two
    while step < blocks:
        handed[:, step:] += handed[:, :-step] @ power
        step, power = 2 * step, power @ power
    out[:, 1:] += handed[:, :-1] @ carried
    return out.reshape(curves, blocks * BLOCK)[:, :length]


def savitzky_golay(curve: np.ndarray, window: int, polyorder: int, deriv: int = 0, delta: float = 1.0) -> np.ndarray:
    """``curve`` (``(F, ...)``) smoothed by the Savitzky-Golay filter of an odd ``window``
    (``polyorder < window <= F``), or its ``deriv``-th derivative for samples ``delta``
    apart; the same shape."""
    if window % 2 != 1 or not deriv <= polyorder < window <= len(curve):
        raise MotionscopeError(
            f"a Savitzky-Golay window of {window} samples must be odd, above the order {polyorder} (at least the "
            f"derivative {deriv}) and within the {len(curve)} samples"
        )
    shape = curve.shape
    flat = np.asarray(curve, dtype=np.float64).reshape(len(curve), -1)
    half = window // 2
    offsets = np.arange(-half, half + 1) / half  # the window's samples on [-1, 1]: a well-conditioned fit
    fit = np.linalg.pinv(np.vander(offsets, polyorder + 1, increasing=True))  # (order + 1, window)
    step = half * delta  # the time between samples at offsets 1 apart
    weights = fit[deriv] * math.factorial(deriv) / step**deriv
    out = np.empty_like(flat)
    for column in range(flat.shape[1]):
        out[half : len(flat) - half, column] = np.convolve(flat[:, column], weights[::-1], mode="valid")
    for edge, at in ((flat[:window], slice(0, half)), (flat[-window:], slice(len(flat) - half, len(flat)))):
        coefficients = fit @ edge  # (order + 1, M): the polynomial in the window's offsets
        positions = offsets[:half] if at.start == 0 else offsets[half + 1 :]
        out[at] = _derivative_at(coefficients, positions, deriv) / step**deriv
    return out.reshape(shape)


def _derivative_at(coefficients: np.ndarray, positions: np.ndarray, deriv: int) -> np.ndarray:
    """``(P, M)``: the ``deriv``-th derivative at ``positions`` of the polynomials whose
    increasing-power ``coefficients`` are ``(order + 1, M)``."""
    powers = np.arange(deriv, len(coefficients))
    factors = np.array([math.perm(int(p), deriv) for p in powers], dtype=np.float64)
    return (positions[:, None] ** (powers - deriv)[None, :] * factors) @ coefficients[deriv:]
