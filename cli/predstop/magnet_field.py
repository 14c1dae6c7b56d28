"""Field table of a diametrically polarized cylinder magnet over one turn (magpylib).

The magnet turns about its axis z; the sensor sits `air_gap_mm` above the top face, displaced
`radial_offset_mm` from the axis along x, and reads the in-plane field (bx, by). A radial offset
makes the two channels unequal: mostly a 2nd-harmonic angle error (eq. 11).
magpylib is optional and imported only here.
"""

from __future__ import annotations

import numpy as np

from predstop.errors import ParameterError, require

_MM = 1e-3  # [m/mm]


def cylinder_field_table(
    diameter_mm: float,
    height_mm: float,
    polarization_t: float,
    air_gap_mm: float,
    radial_offset_mm: float = 0.0,
    samples: int = 3600,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Return (angle_rad, bx, by) for `samples` shaft angles evenly spread over one turn.

    angle_rad is the shaft angle [rad] in [0, 2π); bx, by the in-plane flux density [T]. At
    angle 0 the polarization points along +x.
    """
    for name, value in (("diameter_mm", diameter_mm), ("height_mm", height_mm),
                        ("polarization_t", polarization_t)):
        if not np.isfinite(value) or value <= 0:
            raise ParameterError(f"{name}: must be finite and > 0, got {value!r}")
    if not np.isfinite(air_gap_mm) or air_gap_mm <= 0:
        raise ParameterError(f"air_gap_mm: must be finite and > 0, got {air_gap_mm!r}")
    if not np.isfinite(radial_offset_mm):
        raise ParameterError(f"radial_offset_mm: must be finite, got {radial_offset_mm!r}")
    if isinstance(samples, bool) or not isinstance(samples, int) or samples < 3:
        raise ParameterError(f"samples: must be an integer >= 3, got {samples!r}")
    magpylib = require("magpylib", "magnet", "magnet.model = \"magpylib\"")

    angle = np.arange(samples) * (2.0 * np.pi / samples)
    magnet = magpylib.magnet.Cylinder(
        polarization=(polarization_t, 0.0, 0.0),
        dimension=(diameter_mm * _MM, height_mm * _MM),
    )
    # A path of rotations about the magnet's own axis: one field evaluation per shaft angle.
    magnet.rotate_from_angax(np.degrees(angle), "z", anchor=0, start=0)
    sensor = (radial_offset_mm * _MM, 0.0, (0.5 * height_mm + air_gap_mm) * _MM)
    field = np.asarray(magnet.getB(sensor))
    return angle, field[:, 0].copy(), field[:, 1].copy()


__all__ = ["cylinder_field_table"]
