"""Smoothing filters for sampled curves: a zero-phase low-pass Butterworth filter and the
Savitzky-Golay filter, on plain ``(F, ...)`` arrays, time along axis 0.

They give what ``scipy.signal``'s ``butter`` with ``filtfilt`` (odd padding) and
``savgol_filter`` (``mode="interp"``) give, to rounding, and are built on numpy and LAPACK
alone: importing ``scipy.signal`` costs about a second (it imports scipy's statistics,
interpolation and optimisation), more than analysing a short take, on every command and every
corpus worker.

Butterworth. The analog prototype's ``n`` poles ``exp(i pi (2k + n + 1) / 2n)``, scaled to the
cutoff pre-warped for the bilinear transform (``2 fs tan(pi fc / fs)``) and mapped to the
z-plane by it, give the recursion ``sum_k a_k y[t-k] = sum_k b_k x[t-k]`` (``a_0 = 1``, the
``n`` zeros at ``z = -1``, unit gain at 0 Hz). Run forwards it starts in the steady state of
its first input sample (as if the input had been that value forever), then backwards over the
output from the steady state of its last sample (``scipy.signal.lfilter_zi``'s start), over
the curve padded at each end with its odd reflection. The recursion is a banded triangular
system in ``y``, solved by LAPACK's ``dtbtrs``.

Savitzky-Golay. Each sample is replaced by the value (or derivative) at its centre of the
polynomial of ``polyorder`` fitted by least squares to the ``window`` samples around it;
within ``window // 2`` of either end, by the polynomial fitted to the first (last) ``window``
samples, evaluated there.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.linalg import lapack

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
    band = np.empty((n + 1, length), order="F")  # the subdiagonals in LAPACK's lower band storage, as it takes them
    band[:] = a[:, None]
    y, info = lapack.dtbtrs(band, driven.T, uplo="L", diag="U", overwrite_b=1)  # driven.T: (T, M) column-major, solved in place
    if info != 0:
        raise MotionscopeError(f"the filter's recursion could not be solved (LAPACK dtbtrs info {info})")
    return y.T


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
