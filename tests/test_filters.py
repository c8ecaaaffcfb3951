"""The smoothing filters and the peak finder against scipy.signal's (an independent
implementation of the same definitions), on real takes' bone angles and on curves built to
have plateaus, gaps and edge cases; and the analysis of a take without importing scipy."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest
import scipy.signal

import motionscope
import motionscope.features.angles as angles
import motionscope.features.symmetry as symmetry
import motionscope.keyframes.robust as robust
from motionscope.errors import MotionscopeError
from motionscope.features.angles import bone_angles
from motionscope.filters import butterworth_lowpass, savitzky_golay, zero_phase
from motionscope.keyframes import extract_keyframes
from motionscope.peaks import prominent_peaks

TAKES = (
    "bvh/bandai-2/dataset-2_raise-up-left-hand_normal_001.bvh",
    "bvh/bandai-1/dataset-1_dance-short_normal_001.bvh",
    "asf_amc/cmu/02_01.amc",
    "asf_amc/hdm05/HDM_bd_depositFloorR_001_120.amc",
)


def raw_angles(data_dir, take: str) -> tuple[np.ndarray, float]:
    motion = motionscope.load(data_dir / take)
    return bone_angles(motion)[1], motion.fps


@pytest.mark.parametrize(
    ("order", "cutoff_hz", "fps"), [(4, 6.0, 120.0), (4, 3.0, 30.0), (2, 10.0, 100.0), (1, 5.0, 60.0), (6, 20.0, 480.0)]
)
def test_butterworth_design_is_scipys(order, cutoff_hz, fps):
    b, a = butterworth_lowpass(order, cutoff_hz, fps)
    b_ref, a_ref = scipy.signal.butter(order, cutoff_hz, fs=fps)
    np.testing.assert_allclose(b, b_ref, rtol=1e-12, atol=1e-18)
    np.testing.assert_allclose(a, a_ref, rtol=1e-12, atol=1e-12)
    assert a[0] == 1.0 and np.isclose(b.sum() / a.sum(), 1.0)  # unit gain at 0 Hz


@pytest.mark.parametrize("take", TAKES)
def test_zero_phase_is_filtfilt_on_real_bone_angles(data_dir, take):
    raw, fps = raw_angles(data_dir, take)
    for cutoff_hz in (3.0, 6.0):
        b, a = butterworth_lowpass(4, cutoff_hz, fps)
        for padlen in (0, 17, len(raw) - 1):
            ours = zero_phase(b, a, raw, padlen)
            theirs = scipy.signal.filtfilt(b, a, raw, axis=0, padlen=padlen)
            np.testing.assert_allclose(ours, theirs, rtol=0, atol=1e-9 * np.abs(theirs).max())


@pytest.mark.parametrize(
    ("order", "cutoff_hz", "fps"), [(4, 6.0, 1000.0), (4, 6.0, 2000.0), (3, 6.0, 120.0), (1, 5.0, 60.0), (6, 20.0, 480.0)]
)
def test_zero_phase_is_filtfilt_at_high_rates_and_other_orders(order, cutoff_hz, fps):
    """Poles crowded near 1 (6 Hz at 1,000 and 2,000 fps, where a fourth-order recursion is ill
    conditioned: LAPACK's sequential solve is within 5e-10 of an exact one at 2,000 fps), a
    real pole (odd orders), many of the recursion's blocks and a length that is no multiple of
    them: within 1e-7 of the output's largest value (1e-9 at the rates of real takes, above)."""
    curve = np.cumsum(np.random.default_rng(7).standard_normal((20_011, 2)), axis=0)
    b, a = butterworth_lowpass(order, cutoff_hz, fps)
    ours = zero_phase(b, a, curve, 3000)
    theirs = scipy.signal.filtfilt(b, a, curve, axis=0, padlen=3000)
    np.testing.assert_allclose(ours, theirs, rtol=0, atol=1e-7 * np.abs(theirs).max())


def test_zero_phase_keeps_shape_and_a_constant():
    b, a = butterworth_lowpass(4, 6.0, 120.0)
    constant = np.full((50, 2, 3), 7.25)
    out = zero_phase(b, a, constant, 20)
    assert out.shape == constant.shape
    np.testing.assert_allclose(out, 7.25, rtol=1e-12)  # steady state at both ends: nothing to settle
    with pytest.raises(MotionscopeError, match="padding"):
        zero_phase(b, a, constant, 50)


@pytest.mark.parametrize(("window", "polyorder"), [(5, 2), (7, 3), (31, 3), (61, 4)])
def test_savitzky_golay_is_scipys(data_dir, window, polyorder):
    raw, fps = raw_angles(data_dir, TAKES[2])
    for deriv in range(3):
        ours = savitzky_golay(raw, window, polyorder, deriv, 1 / fps)
        theirs = scipy.signal.savgol_filter(raw, window, polyorder, deriv=deriv, delta=1 / fps, axis=0)
        np.testing.assert_allclose(ours, theirs, rtol=0, atol=1e-8 * np.abs(theirs).max())


def test_savitzky_golay_is_exact_on_its_polynomial():
    """A cubic is its own fit: value, slope and curvature come back exactly, ends included."""
    t = np.arange(40) / 10.0
    cubic = 2 - t + 0.5 * t**2 - 0.25 * t**3
    for deriv, expected in enumerate((cubic, -1 + t - 0.75 * t**2, 1 - 1.5 * t)):
        np.testing.assert_allclose(savitzky_golay(cubic, 9, 3, deriv, 0.1), expected, atol=1e-9)
    with pytest.raises(MotionscopeError, match="odd"):
        savitzky_golay(cubic, 8, 3)


def curves_with_edge_cases() -> list[np.ndarray]:
    rng = np.random.default_rng(3)
    walk = np.cumsum(rng.normal(size=5000))
    walk[100:140] = walk[100]  # a long plateau
    walk[700] = np.nan  # a gap of one frame
    walk[900:905] = np.nan  # and of five
    steps = np.round(rng.normal(size=3000) * 2)  # many plateaus of every height
    return [walk, -walk, steps, np.array([1.0, 2, 2, 1]), np.array([1.0, 2, 2, 2]), np.array([np.nan, 2, 1, 3, 1]),
            np.array([0.0, 1.0]), np.array([3.0, 3, 3])]


@pytest.mark.parametrize("prominence", [0.0, 0.5, 2.0, 10.0])
def test_prominent_peaks_are_find_peaks(prominence):
    for curve in curves_with_edge_cases():
        expected, _ = scipy.signal.find_peaks(curve, prominence=prominence)
        np.testing.assert_array_equal(prominent_peaks(curve, prominence), expected)


def test_prominent_peaks_on_a_known_curve():
    """Two hills of height 3 and 5 over a valley at 1: the lower one's prominence is 2."""
    curve = np.array([0.0, 3, 1, 5, 0])
    np.testing.assert_array_equal(prominent_peaks(curve, 2.0), [1, 3])
    np.testing.assert_array_equal(prominent_peaks(curve, 2.5), [3])


@pytest.mark.parametrize("take", TAKES)
def test_keyframes_are_those_scipy_signal_gives(data_dir, take, monkeypatch):
    """Robust and paper keyframes of real takes are the same frames as with scipy.signal's
    filtfilt and find_peaks in place of ours."""
    motion = motionscope.load(data_dir / take)
    ours = {method: extract_keyframes(motion, method).frames.tolist() for method in ("robust", "paper")}
    monkeypatch.setattr(angles, "zero_phase", lambda b, a, x, padlen: scipy.signal.filtfilt(b, a, x, axis=0, padlen=padlen))
    monkeypatch.setattr(robust, "prominent_peaks", lambda curve, depth: scipy.signal.find_peaks(curve, prominence=depth)[0])
    for method, frames in ours.items():
        assert extract_keyframes(motion, method).frames.tolist() == frames


@pytest.mark.parametrize("take", TAKES)
def test_symmetry_lags_are_those_scipy_signal_gives(data_dir, take, monkeypatch):
    """The left hand's lag behind the right, whole and per second of the take, is the same
    shift with correlations equal to rounding, with scipy.signal.correlate in place of ours."""
    motion = motionscope.load(data_dir / take)
    seconds = [(start, start + int(motion.fps)) for start in range(0, len(motion.positions) - int(motion.fps), int(motion.fps))]
    ours = symmetry.symmetry_summary(motion, seconds)
    monkeypatch.setattr(symmetry, "_correlation", scipy.signal.correlate)
    theirs = symmetry.symmetry_summary(motion, seconds)
    for mine, reference in zip([ours, *ours["segments"]], [theirs, *theirs["segments"]], strict=True):
        assert mine["lag_s"] == reference["lag_s"] and mine["lag_note"] == reference["lag_note"]
        if reference["lag_correlation"] is not None:
            assert mine["lag_correlation"] == pytest.approx(reference["lag_correlation"], abs=1e-9)


@pytest.mark.parametrize("take", [TAKES[0], TAKES[2]], ids=["bvh", "asf_amc"])
def test_analysing_a_take_imports_no_scipy(data_dir, take):
    """Reading a take, its features, its symmetry and the three keyframe methods import no part
    of scipy (``scipy.linalg`` alone took 0.13-0.18 s): the filters are numpy's."""
    code = (
        "import sys, motionscope\n"
        "from motionscope.features.table import feature_table\n"
        "from motionscope.features.symmetry import symmetry_summary\n"
        "from motionscope.keyframes import extract_keyframes\n"
        f"motion = motionscope.load({str(data_dir / take)!r})\n"
        "feature_table(motion)\n"
        "half = motion.n_frames // 2\n"
        "symmetry_summary(motion, [(0, half), (half, motion.n_frames)])\n"
        "for method in ('paper', 'robust', 'simplify'):\n"
        "    extract_keyframes(motion, method)\n"
        "print(sorted(m for m in sys.modules if m.split('.')[0] == 'scipy'))\n"
    )
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert result.stdout.strip() == "[]"
