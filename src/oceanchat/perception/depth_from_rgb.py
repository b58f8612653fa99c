"""Depth from a single underwater RGB image, from the light-attenuation prior.

The paper used the UDepth network. We ship two classical estimators calibrated on simulator frames
(the camera's gamma and exposure are known, as on a calibrated vehicle) and a pluggable interface for
a learned model in ONNX format that the user supplies.

* ``ulap``: the underwater light-attenuation prior (Song et al., 2018): red light is absorbed fastest,
  so scene distance grows with the difference between the blue-green maximum and red:
  ``d = mu0 + mu1 * max(G, B) + mu2 * R`` on display values, with the mu's fitted by least squares.
* ``backscatter`` (ours, from the Akkaynak–Treibitz model): with distance z every channel tends to the
  veiling light ``B_inf``, as ``|B_inf - I_c| ~ |B_inf - J_c| * exp(-beta_c z)``; and at depth, where
  the vehicle's lamp lights the scene, ``log I_c ~ log(albedo) - 2 log z - 2 beta_c z``. The fit is
  ``log z = a0 + sum_c a_c log(|B_inf,c - I_c| + eps) + b_c log I_c`` on linear intensities (least
  squares in log-range, so relative errors count), with ``B_inf`` estimated per water type from the
  open-water pixels of the calibration frames.

Estimates are ranges along each pixel's ray (what the image formation depends on); :func:`to_z_depth`
turns them into the z-depth a depth camera reports.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal, Protocol

import numpy as np

from oceanchat.core.errors import ConfigError, OceanChatError
from oceanchat.core.frames import FloatArray

EstimatorKind = Literal["ulap", "backscatter"]


class DepthEstimator(Protocol):
    """Anything that turns an (H, W, 3) uint8 image into an (H, W) range estimate in metres."""

    def predict(self, rgb: np.ndarray) -> FloatArray: ...


@dataclass(frozen=True)
class CalibrationFrame:
    """One rendered frame: the image and the true range along each pixel ray (-1 where no hit)."""

    rgb: np.ndarray  # (H, W, 3) uint8
    range_m: np.ndarray  # (H, W) float
    valid: np.ndarray  # (H, W) bool
    exposure: float | None = None
    """The exposure the frame was taken at (an auto-exposing camera reports it); None: the estimator's."""


def _linear(rgb: np.ndarray, gamma: float, exposure: float) -> FloatArray:
    return (np.asarray(rgb, dtype=float) / 255.0) ** gamma / exposure


@dataclass
class AttenuationDepthEstimator:
    """A calibrated light-attenuation depth estimator (``ulap`` or ``backscatter``)."""

    kind: EstimatorKind = "backscatter"
    gamma: float = 2.2
    exposure: float = 20.0
    max_range_m: float = 60.0
    noise_sigma: float = 0.002  # camera read noise in display units (0..1), as in RGBCameraSpec
    coef: FloatArray = field(default_factory=lambda: np.zeros(4))
    b_inf: FloatArray = field(default_factory=lambda: np.zeros(3))
    visibility_m: float = 0.0  # range beyond which a surface is indistinguishable from open water
    fitted: bool = False

    def informative(self, rgb: np.ndarray, exposure: float | None = None) -> np.ndarray:
        """(H, W) mask of pixels that differ from the veiling light by more than the camera noise:
        only those carry range information; the rest are 'beyond visibility'. ``exposure``: the
        frame's, if the camera meters (default: the calibrated fixed exposure)."""
        img = np.asarray(rgb)
        exp = self._exposure(exposure)
        lin = _linear(img.reshape(-1, 3), self.gamma, exp)
        # one grey level or three noise sigmas (display units), whichever is larger
        thresh = max(3.0 * self.noise_sigma, 1.0 / 255.0) / exp
        return (np.abs(lin - self.b_inf[None, :]).max(axis=1) > thresh).reshape(img.shape[:2])

    def _exposure(self, exposure: float | None) -> float:
        if exposure is None:
            return float(self.exposure)
        if not np.isfinite(exposure) or exposure <= 0.0:
            raise ConfigError("exposure", f"must be a positive number, got {exposure!r}")
        return float(exposure)

    def _features(self, rgb: np.ndarray, exposure: float | None = None) -> FloatArray:
        img = np.asarray(rgb)
        exp = self._exposure(exposure)
        if img.ndim != 3 or img.shape[2] != 3:
            raise ConfigError("rgb", f"expected an (H, W, 3) image, got shape {img.shape}")
        flat = img.reshape(-1, 3)
        if self.kind == "ulap":
            v = flat.astype(float) / 255.0
            return np.column_stack([np.ones(len(v)), np.maximum(v[:, 1], v[:, 2]), v[:, 0]])
        lin = _linear(flat, self.gamma, exp)
        eps = 1e-4 * max(float(self.b_inf.max()), 1e-6)
        floor = 0.5 / 255.0 / exp  # half a grey level: below it the camera sees nothing
        return np.column_stack(
            [
                np.ones(len(lin)),
                np.log(np.abs(self.b_inf[None, :] - lin) + eps),  # approach to the veiling light
                np.log(np.maximum(lin, floor)),  # the lamp's inverse-square, attenuated fall-off
            ]
        )

    @classmethod
    def fit(
        cls, frames: Sequence[CalibrationFrame], kind: EstimatorKind = "backscatter", **kwargs: Any
    ) -> AttenuationDepthEstimator:
        """Least-squares calibration on rendered frames (pixels with a true hit within ``max_range_m``)."""
        if kind not in ("ulap", "backscatter"):
            raise ConfigError("kind", f"unknown estimator {kind!r}; choose ulap or backscatter")
        if not frames:
            raise ConfigError("frames", "need at least one calibration frame")
        est = cls(kind=kind, **kwargs)
        far = [_linear(f.rgb[~f.valid], est.gamma, est._exposure(f.exposure)) for f in frames if (~f.valid).any()]
        if far:
            est.b_inf = np.concatenate(far).mean(axis=0)
        else:  # no open water in view: the farthest pixels stand in for the veiling light
            px = np.concatenate(
                [_linear(f.rgb[f.valid & (f.range_m > np.percentile(f.range_m[f.valid], 99))], est.gamma,
                         est._exposure(f.exposure)) for f in frames]
            )
            est.b_inf = px.mean(axis=0)
        xs, ys, far_ranges = [], [], []
        for f in frames:
            usable = f.valid & (f.range_m > 0) & (f.range_m <= est.max_range_m)
            info = est.informative(f.rgb, f.exposure)
            m = usable.ravel()  # dark pixels carry information too: near-but-unlit vs far
            xs.append(est._features(f.rgb, f.exposure)[m])
            ys.append(f.range_m.ravel()[m])
            far_ranges.append(f.range_m[f.valid & ~info])
        x, y = np.concatenate(xs), np.concatenate(ys)
        if len(y) < x.shape[1] * 10:
            raise ConfigError("frames", f"only {len(y)} usable pixels; render frames that look at terrain")
        far_all = np.concatenate(far_ranges)
        # surfaces that could not be told from open water: most were at least this far away
        est.visibility_m = (
            float(min(np.percentile(far_all, 10), est.max_range_m)) if len(far_all) else est.max_range_m
        )
        target = np.log(y) if kind == "backscatter" else y  # relative errors matter: fit log-range
        # Near surfaces are rare in view but matter most: weight pixels so that each log-range bin
        # (a factor 1.5 in range) counts the same.
        bins = np.floor(np.log(y) / np.log(1.5)).astype(int)
        _, inv, counts = np.unique(bins, return_inverse=True, return_counts=True)
        w = np.sqrt(1.0 / counts[inv])
        est.coef, *_ = np.linalg.lstsq(x * w[:, None], target * w, rcond=None)
        est.fitted = True
        return est

    def predict(self, rgb: np.ndarray, exposure: float | None = None) -> FloatArray:
        """Range (m) per pixel of ``rgb``; ``exposure``: the frame's, if the camera metered it (the
        backscatter estimator works on radiance, so it follows; ULAP works on display values)."""
        if not self.fitted:
            raise ConfigError("estimator", "not calibrated: call AttenuationDepthEstimator.fit(frames) first")
        img = np.asarray(rgb)
        z = self._features(img, exposure) @ self.coef
        if self.kind == "backscatter":
            z = np.exp(np.clip(z, -5.0, np.log(self.max_range_m)))
        return np.clip(z, 0.1, self.max_range_m).reshape(img.shape[:2])


class OnnxDepthEstimator:
    """A learned monocular depth model in ONNX format, supplied by the user (e.g. an exported UDepth).

    The model takes a float32 NCHW image in [0, 1] and returns depth (N, 1, H', W') or (N, H', W');
    ``scale_m`` turns its output into metres, and the result is resized to the input size. Needs
    ``onnxruntime`` (``pip install onnxruntime``); nothing is downloaded.
    """

    def __init__(self, path: str | Path, scale_m: float = 1.0) -> None:
        p = Path(path)
        if not p.is_file():
            raise OceanChatError(f"ONNX depth model {p} does not exist; pass the path of a .onnx file")
        try:
            import onnxruntime
        except ImportError:
            raise OceanChatError(
                "onnxruntime is not installed; run `pip install onnxruntime` to use an ONNX depth model"
            ) from None
        try:
            self._session = onnxruntime.InferenceSession(str(p), providers=["CPUExecutionProvider"])
        except Exception as exc:
            raise OceanChatError(f"{p} is not a usable ONNX model: {str(exc).splitlines()[0]}") from None
        self._input = self._session.get_inputs()[0].name
        self.scale_m = float(scale_m)

    def predict(self, rgb: np.ndarray) -> FloatArray:
        img = np.asarray(rgb, dtype=np.float32) / 255.0
        out = np.asarray(self._session.run(None, {self._input: img.transpose(2, 0, 1)[None]})[0], dtype=float)
        d = out.reshape(out.shape[-2], out.shape[-1]) * self.scale_m
        h, w = img.shape[:2]
        ii = (np.arange(h) * d.shape[0] / h).astype(int)
        jj = (np.arange(w) * d.shape[1] / w).astype(int)
        return d[np.ix_(ii, jj)]


def to_z_depth(range_m: np.ndarray, axis_cos: np.ndarray) -> FloatArray:
    """Range along each pixel ray -> distance along the optical axis (what a depth camera reports)."""
    return np.asarray(range_m, float) * np.asarray(axis_cos, float).reshape(np.shape(range_m))


def depth_metrics(pred_m: np.ndarray, true_m: np.ndarray, mask: np.ndarray) -> dict[str, float]:
    """Absolute relative error, RMSE (m) and the share of pixels with max(p/t, t/p) < 1.25."""
    m = np.asarray(mask, bool) & (np.asarray(true_m) > 0)
    p, t = np.asarray(pred_m, float)[m], np.asarray(true_m, float)[m]
    if len(t) == 0:
        return {"abs_rel": float("nan"), "rmse_m": float("nan"), "delta_1_25": float("nan"), "pixels": 0}
    ratio = np.maximum(p / t, t / np.maximum(p, 1e-9))
    return {
        "abs_rel": float(np.mean(np.abs(p - t) / t)),
        "rmse_m": float(np.sqrt(np.mean((p - t) ** 2))),
        "delta_1_25": float(np.mean(ratio < 1.25)),
        "pixels": len(t),
    }
