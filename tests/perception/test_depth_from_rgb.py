"""Depth from RGB on frames rendered by the simulator's camera, against its depth camera."""

import numpy as np
import pytest

from oceanchat.bench.depth_bench import run_depth_bench
from oceanchat.core.errors import ConfigError, OceanChatError
from oceanchat.perception import (
    AttenuationDepthEstimator,
    CalibrationFrame,
    OnnxDepthEstimator,
    depth_metrics,
)


@pytest.fixture(scope="module")
def report():
    # calibration on two canyon worlds, evaluation on a third
    return run_depth_bench(water_types=("I", "II"), frames_per_world=10, calib_seeds=(0, 1), test_seeds=(2,))


def test_clear_water_error_is_bounded(report):
    bs = report["water_types"]["I"]["backscatter"]
    # stated bound for clear (Jerlov I) water: within 5 m, relative error under 25 %
    assert bs["0-5_m"]["abs_rel"] < 0.25 and bs["0-5_m"]["delta_1_25"] > 0.7
    assert bs["5-15_m"]["abs_rel"] < 0.35


def test_estimator_beats_a_constant_near_the_vehicle(report):
    for wt in ("I", "II"):
        row = report["water_types"][wt]
        assert row["backscatter"]["0-5_m"]["abs_rel"] < 0.5 * row["constant"]["0-5_m"]["abs_rel"], wt


def test_metrics_on_known_values():
    t = np.array([[1.0, 2.0], [4.0, 10.0]])
    p = np.array([[1.0, 2.2], [8.0, 10.0]])
    m = depth_metrics(p, t, np.ones_like(t, bool))
    assert m["abs_rel"] == pytest.approx((0 + 0.1 + 1.0 + 0) / 4)
    assert m["delta_1_25"] == pytest.approx(0.75)
    assert m["rmse_m"] == pytest.approx(np.sqrt((0.04 + 16) / 4))


def test_bad_use_is_explained(tmp_path):
    with pytest.raises(ConfigError, match="not calibrated"):
        AttenuationDepthEstimator().predict(np.zeros((4, 4, 3), np.uint8))
    with pytest.raises(ConfigError, match="kind"):
        AttenuationDepthEstimator.fit(
            [CalibrationFrame(np.zeros((4, 4, 3), np.uint8), np.ones((4, 4)), np.ones((4, 4), bool))],
            kind="magic",
        )  # type: ignore[arg-type]
    with pytest.raises(ConfigError, match="rgb"):
        est = AttenuationDepthEstimator(fitted=True)
        est.predict(np.zeros((4, 4), np.uint8))
    with pytest.raises(OceanChatError, match="does not exist"):
        OnnxDepthEstimator(tmp_path / "missing.onnx")
    bogus = tmp_path / "bogus.onnx"
    bogus.write_bytes(b"not a model")
    with pytest.raises(OceanChatError, match="onnx"):
        OnnxDepthEstimator(bogus)
