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


# ------------------------------------------------------------------ frames of a flown mission (issue 14)


@pytest.fixture(scope="module")
def flown_run(tmp_path_factory):
    from oceanchat.harness.mission import MissionConfig, run_mission

    run_dir = tmp_path_factory.mktemp("flown") / "run"
    res = run_mission(MissionConfig(scenario="canyon-short-v0", run_dir=run_dir))
    assert res.summary["outcome"] == "success"
    return run_dir


def test_flown_frames_are_scored_against_the_depth_camera(flown_run):
    from oceanchat.bench.depth_bench import run_flown_depth_bench

    out = run_flown_depth_bench([flown_run], frames_per_run=8, calib_frames=6)
    (row,) = out["runs"]
    assert row["scenario"] == "canyon-short-v0" and row["water_type"] == "II" and row["frames"] == 8
    assert 0.0 < row["surface_fraction"] <= 1.0
    assert row["within_visibility_fraction"] <= row["surface_fraction"]
    # in the 60 m canyon the forward-down camera sees floor and walls 8-30 m off; the calibrated
    # backscatter estimator, told each frame's exposure, beats one constant range where it has pixels
    bands = row["estimators"]["backscatter"]
    scored = [b for b, m in bands.items() if m["pixels"] > 500]
    assert scored
    for b in scored:
        assert bands[b]["abs_rel"] < row["estimators"]["constant"][b]["abs_rel"], b


def test_a_folder_that_is_not_a_run_is_refused(tmp_path):
    from oceanchat.bench.depth_bench import flown_poses

    with pytest.raises(ConfigError, match="not a run folder"):
        flown_poses(tmp_path, 4)


def test_the_backscatter_estimator_follows_the_frame_exposure():
    # the same radiance taken at two exposures reads as the same range once the exposure is given
    rng = np.random.default_rng(0)
    rgb_lo = rng.integers(20, 120, size=(6, 8, 3)).astype(np.uint8)
    lin = (rgb_lo / 255.0) ** 2.2 / 20.0
    rgb_hi = np.rint(255.0 * np.clip(lin * 80.0, 0, 1) ** (1 / 2.2)).astype(np.uint8)
    est = AttenuationDepthEstimator(kind="backscatter", coef=np.array([1.0, 0.1, 0.2, 0.3, -0.1, 0.05, 0.02]),
                                    b_inf=np.array([1e-3, 2e-3, 3e-3]), fitted=True)
    a = est.predict(rgb_lo, 20.0)
    b = est.predict(rgb_hi, 80.0)
    assert np.allclose(a, b, rtol=0.05)
    assert not np.allclose(est.predict(rgb_hi), a, rtol=0.05)  # read at the fixed exposure it is wrong
    with pytest.raises(ConfigError, match="exposure"):
        est.predict(rgb_lo, -1.0)
