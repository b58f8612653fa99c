"""Band-averaged water optics per Jerlov water type, derived from the ``jerlov`` package.

The RGB camera uses the revised underwater image formation model of Akkaynak & Treibitz
("A Revised Underwater Image Formation Model", CVPR 2018), per colour channel c::

    I_c = J_c * exp(-beta^D_c * z) + B^inf_c * (1 - exp(-beta^B_c * z))

with z the range along the line of sight. Their point is that the *band* coefficients beta^D_c and
beta^B_c differ, even though the spectral beam attenuation c(lambda) is one function: the direct
signal and the backscatter have different spectra, so a wide camera band averages c(lambda) with
different weights. We derive both from spectra, once per water type, exactly in that spirit.

Derivation (all spectra on 400-700 nm at 5 nm):

* Absorption a and scattering b: Solonenko & Mobley (2015, Appl. Opt. 54, 5392, Table 7), the only
  source in ``jerlov`` that covers all ten Jerlov types. Where their table has gaps (3C at 675-700 nm,
  5C at 600-700 nm) a is taken from Williamson & Hollins (2022) for the same type. c = a + b.
* Backscattering: b_b = b_w/2 + 0.0183 (b - b_w), with b_w the pure sea-water scattering of Morel (as
  given by Boss & Pegau 2001, ``jerlov.pure_water_scattering``; water backscatters half of it) and
  0.0183 the backscatter ratio of Petzold's average-particle phase function (quoted in ``jerlov``).
* Downwelling diffuse attenuation Kd: Jerlov (1976), ``jerlov.water(t, source="jerlov1976")``.
* Surface downwelling irradiance E0: CIE D65 (``jerlov.d65``), a stand-in for daylight.
* Camera: three Gaussian bands (centres 600, 540, 460 nm, sigma 25 nm), a generic RGB sensor
  (an assumption, not a measured camera), white-balanced so that E0 gives (1, 1, 1).
* Veiling light B^inf(lambda) = b_b E_d / (2 pi c), the single-scattering estimate of
  ``jerlov.veiling_radiance_estimate``.

Band coefficients, fitted by least squares through the origin over ranges 0.5-20 m (and depths
0-60 m for Kd), at a reference depth of 10 m (where the Jerlov classification is defined):

* Kd_c:      -ln( sum S_c E0 exp(-Kd z) / sum S_c E0 ) ~ Kd_c z
* beta^D_c:  -ln( sum S_c E_d(10 m) exp(-c r) / sum S_c E_d(10 m) ) ~ beta^D_c r   (grey target)
* beta^B_c:  -ln( 1 - sum S_c B^inf (1 - exp(-c r)) / sum S_c B^inf ) ~ beta^B_c r
* B^inf_c / E_c: the band veiling radiance per unit band downwelling irradiance at 10 m; the renderer
  scales it by the camera's own band irradiance exp(-Kd_c depth).

The results are cached per water type (a memo of a pure function of an immutable key): compute once,
never per frame.
"""

from __future__ import annotations

import functools
import warnings
from dataclasses import dataclass

import jerlov
import numpy as np

from oceanchat.core.errors import ConfigError
from oceanchat.core.frames import FloatArray
from oceanchat.sensors.config import WATER_TYPES

BAND_CENTRES_NM: tuple[float, float, float] = (600.0, 540.0, 460.0)
BAND_SIGMA_NM = 25.0
PETZOLD_BACKSCATTER_RATIO = 0.0183
REFERENCE_DEPTH_M = 10.0
FIT_RANGE_M: tuple[float, float] = (0.5, 20.0)
FIT_DEPTH_M: tuple[float, float] = (0.0, 60.0)


@dataclass(frozen=True)
class WaterOptics:
    """Band (R, G, B) optical coefficients of one Jerlov water type, 1/m unless said otherwise."""

    water_type: str
    kd_per_m: FloatArray
    """Diffuse attenuation of downwelling irradiance (sunlight fading with depth)."""
    beta_d_per_m: FloatArray
    """Akkaynak–Treibitz attenuation of the direct signal."""
    beta_b_per_m: FloatArray
    """Akkaynak–Treibitz attenuation governing the growth of backscatter."""
    b_inf_per_irradiance: FloatArray
    """Veiling radiance at infinite range per unit band downwelling irradiance (1/sr)."""
    c_band_per_m: FloatArray
    """Beam attenuation averaged over each band with the camera response only (for reference)."""

    def downwelling(self, depth_m: FloatArray | float) -> FloatArray:
        """Band downwelling irradiance relative to the surface, exp(-Kd_c depth); shape (..., 3)."""
        d = np.maximum(np.asarray(depth_m, dtype=float), 0.0)
        return np.exp(-d[..., None] * self.kd_per_m)


def _fill_nan(wl: FloatArray, values: FloatArray) -> FloatArray:
    ok = np.isfinite(values)
    return np.interp(wl, wl[ok], values[ok])


def _fit_through_origin(x: FloatArray, y: FloatArray) -> FloatArray:
    """Least-squares slope k of y ~ k x for each column of y (x: (n,), y: (n, 3))."""
    return (x @ y) / float(x @ x)


@functools.cache
def water_optics(water_type: str) -> WaterOptics:
    """Band coefficients for a Jerlov type (``I``, ``IA``, ``IB``, ``II``, ``III``, ``1C`` ... ``9C``).

    Raises ConfigError naming ``water_type`` for an unknown type.
    """
    if water_type not in WATER_TYPES:
        raise ConfigError("water_type", f"got {water_type!r}; must be one of {', '.join(WATER_TYPES)}")
    wl = np.arange(400.0, 700.0 + 1e-9, 5.0)
    with warnings.catch_warnings():
        # The tables flag some samples (e.g. suspect or extrapolated values); we use them knowingly.
        warnings.simplefilter("ignore")
        iop = jerlov.water(water_type, source="solonenko2015")
        a = np.asarray(iop.a(wl), dtype=float)
        b = np.asarray(iop.b(wl), dtype=float)
        if np.isnan(a).any() and water_type in jerlov.get_source("williamson2022").water_types:
            fill = np.asarray(jerlov.water(water_type, source="williamson2022").a(wl), dtype=float)
            a = np.where(np.isnan(a), fill, a)
        a = _fill_nan(wl, a)
        b = _fill_nan(wl, b)
        kd = _fill_nan(wl, np.asarray(jerlov.water(water_type, source="jerlov1976").kd(wl), dtype=float))
        bw = np.asarray(jerlov.pure_water_scattering(wl), dtype=float)
        d65_wl, d65_power = jerlov.d65()
    c = a + b
    bb = 0.5 * bw + PETZOLD_BACKSCATTER_RATIO * np.maximum(b - bw, 0.0)
    e0 = np.interp(wl, d65_wl, d65_power)
    centres = np.asarray(BAND_CENTRES_NM)
    s = np.exp(-0.5 * ((wl[:, None] - centres[None, :]) / BAND_SIGMA_NM) ** 2)  # (n_wl, 3)

    def band(spectrum: FloatArray) -> FloatArray:
        """Band integrals of a spectrum (n_wl,) or spectra (n_wl, k) -> (3,) or (k, 3)."""
        return np.asarray(np.tensordot(spectrum, s, axes=([0], [0])))

    # Kd per band from the attenuation of D65 with depth.
    depths = np.linspace(FIT_DEPTH_M[0], FIT_DEPTH_M[1], 61)
    ed_z = e0[:, None] * np.exp(-kd[:, None] * depths[None, :])  # (n_wl, n_depth)
    kd_band = _fit_through_origin(depths, -np.log(band(ed_z) / band(e0)))

    ed_ref = e0 * np.exp(-kd * REFERENCE_DEPTH_M)
    ranges = np.linspace(FIT_RANGE_M[0], FIT_RANGE_M[1], 40)
    t = np.exp(-c[:, None] * ranges[None, :])  # (n_wl, n_range)
    beta_d = _fit_through_origin(ranges, -np.log(band(ed_ref[:, None] * t) / band(ed_ref)))
    b_inf_spec = bb * ed_ref / (2.0 * np.pi * c)
    # 1 - sum S B (1 - t) / sum S B, written without the cancellation of 1 - (1 - small).
    remaining = band(b_inf_spec[:, None] * t) / band(b_inf_spec)
    beta_b = _fit_through_origin(ranges, -np.log(np.clip(remaining, 1e-300, None)))
    b_inf_ratio = band(b_inf_spec) / band(ed_ref)
    c_band = band(c * 1.0) / band(np.ones_like(c))
    arrays = [np.asarray(v, dtype=float) for v in (kd_band, beta_d, beta_b, b_inf_ratio, c_band)]
    for v in arrays:
        v.setflags(write=False)
    return WaterOptics(water_type, *arrays)


DEFAULT_CONTRAST_THRESHOLD = 0.02
"""Koschmieder's contrast threshold (Middleton 1952), the default of :func:`visibility_range_m`."""


def visibility_range_m(water_type: str, contrast_threshold: float = DEFAULT_CONTRAST_THRESHOLD) -> float:
    """Range [m] at which a target's direct-signal contrast against the water falls to a threshold.

    Definition (Koschmieder's law as Duntley applied it under water): the apparent contrast of a
    target against the background along a horizontal line of sight decays as
    ``C(z) = C0 exp(-beta z)``. In the Akkaynak–Treibitz model used by the RGB camera,
    ``I_c - B^inf_c = (J_c - B^inf_c) exp(-beta^D_c z) + B^inf_c (exp(-beta^D_c z) - exp(-beta^B_c z))``,
    and the second term is negligible here (the band beta^D and beta^B of each water type differ by
    at most 1.2 % in types II, III and 1C-9C, by 10 % in IB and 20 % in I and IA, where both are
    small and the backscatter they govern is faint). So a black target (``C0 = -1``, the limiting and
    conventional case) reaches ``|C| = contrast_threshold`` at::

        z_vis = ln(1 / contrast_threshold) / mean_c(beta^D_c)

    with beta^D the band attenuation coefficients of :func:`water_optics`, averaged over the three
    camera bands (the photo is judged as a whole, not by its clearest band; the mean is close to the
    green band, which dominates luminance). A brighter-than-water target of inherent contrast C0
    stays visible ln(|C0|) / beta further; lamp and sun only change C0, not the decay.

    The default threshold 0.02 is Koschmieder's (Middleton, *Vision through the Atmosphere*, 1952),
    the meteorological visual range ``3.912 / sigma``. For a camera it is about one grey level of an
    exposed 8-bit image, the noise floor of :mod:`oceanchat.sensors.cameras`. A human diver sights a
    black disk horizontally further, at ``4.8 / c`` (Davies-Colley, *Limnol. Oceanogr.* 33, 616, 1988),
    i.e. a threshold of ``exp(-4.8) ~ 0.008``. References: S. Q. Duntley, "Light in the sea",
    *J. Opt. Soc. Am.* 53, 214 (1963); Zaneveld & Pegau, *Opt. Express* 11, 2997 (2003).

    Values for the ten Jerlov types at the default threshold (``tests/sensors/test_visibility.py``
    checks them against this table)::

        type   I     IA    IB    II    III   1C    3C    5C    7C    9C
        z_vis  65.7  61.9  33.3  8.56  3.48  8.09  3.22  2.57  1.54  1.19   (m)

    Parameters
    ----------
    water_type : str
        A Jerlov type (see :func:`water_optics`).
    contrast_threshold : float
        The contrast at which the target is lost, in (0, 1).

    Returns
    -------
    float
        The visibility range in metres.

    Raises
    ------
    ConfigError
        For an unknown water type or a threshold outside (0, 1).
    """
    if not 0.0 < float(contrast_threshold) < 1.0:
        raise ConfigError("contrast_threshold", f"must be in (0, 1), got {contrast_threshold!r}")
    beta_d = float(np.mean(water_optics(water_type).beta_d_per_m))
    return float(np.log(1.0 / float(contrast_threshold)) / beta_d)
