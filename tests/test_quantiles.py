"""``motionscope.quantiles`` against ``numpy.quantile`` and ``numpy.median`` (an independent implementation
of the same definition), to the last bit: on real takes' per-frame quantities, on built edge
cases (one value, ties, NaN, q at the ends), and over many random samples."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

import motionscope
from motionscope.features.angles import pose_speed
from motionscope.quantiles import median, quantile

TAKES = ("bvh/bandai-2/dataset-2_raise-up-left-hand_normal_001.bvh", "asf_amc/hdm05/HDM_bd_depositFloorR_001_120.amc")


@pytest.mark.parametrize("take", TAKES)
@pytest.mark.parametrize("q", [0.0, 0.05, 0.5, 0.95, 0.99, 1.0])
def test_a_real_takes_quantiles_are_numpys(data_dir, take, q):
    motion = motionscope.load(data_dir / take)
    head_height = motion.positions[:, motion.roles.index("head"), 2]
    for values in (head_height, pose_speed(motion)):
        assert quantile(values, q) == float(np.quantile(values, q))
        assert median(values) == float(np.median(values))
        assert median(values[1:]) == float(np.median(values[1:])), "the other parity"


def test_random_samples_are_numpys_to_the_bit():
    rng = np.random.default_rng(7)
    for size in [1, 2, 3, 10, 99, 100, 1001]:
        for _ in range(20):
            values = rng.standard_normal(size) * 10 ** rng.uniform(-3, 3)
            q = rng.uniform()
            assert quantile(values, q) == float(np.quantile(values, q)), (size, q)
            assert quantile(values, 0.95) == float(np.percentile(values, 95)), size
            assert median(values) == float(np.median(values)), size


def test_edge_cases():
    assert quantile(np.array([3.0]), 0.95) == 3.0
    assert quantile(np.array([1.0, 1.0, 2.0, 2.0]), 0.5) == float(np.quantile([1.0, 1.0, 2.0, 2.0], 0.5)) == 1.5
    assert np.isnan(quantile(np.array([1.0, np.nan, 2.0]), 0.5))
    assert np.isnan(np.quantile(np.array([1.0, np.nan, 2.0]), 0.5))
    assert median(np.array([3.0])) == 3.0
    assert median(np.array([1.0, 4.0])) == 2.5
    assert np.isnan(median(np.array([1.0, np.nan, 2.0, 5.0])))
    values = np.array([5.0, 1.0, 4.0])
    quantile(values, 0.5)
    assert values.tolist() == [5.0, 1.0, 4.0], "the caller's array is left as it was"


def test_info_does_not_import_numpy_ma(data_dir):
    code = ("import sys; from motionscope.cli import main; sys.argv = ['motionscope', 'info', sys.argv[1]]\n"
            "try:\n    main()\nexcept SystemExit:\n    pass\n"
            "print('numpy.ma' in sys.modules, file=sys.stderr)")
    result = subprocess.run([sys.executable, "-c", code, str(data_dir / TAKES[0])], capture_output=True, text=True, check=True)
    assert result.stderr.strip().splitlines()[-1] == "False"
