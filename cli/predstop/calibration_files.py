"""Magnet calibration from and to files — the work behind ``predstop calibrate`` and
``predstop decode``: CSV columns ``bx``, ``by`` (any unit), optionally ``angle_ref_deg`` and
``time_s``; the calibration as JSON; the decoded, unwrapped ``angle_deg``. Outputs are atomic."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from predstop import _core
from predstop.calibration import Calibration, calibrate
from predstop.output import atomic_writer, write_columns_csv
from predstop.tables import InputError, read_numeric_columns


def calibrate_csv(input_path: Path, output_path: Path) -> Calibration:
    """Fit a calibration from the slow turn in `input_path`; write it as JSON to `output_path`."""
    cols = read_numeric_columns(input_path, ("bx", "by"), ("angle_ref_deg", "time_s"))
    angle = np.deg2rad(cols["angle_ref_deg"]) if "angle_ref_deg" in cols else None
    cal = calibrate(cols["bx"], cols["by"], angle=angle, time=cols.get("time_s"))
    with atomic_writer(output_path) as out:
        out.write(cal.to_json() + "\n")
    return cal


def read_calibration(path: Path) -> Calibration:
    """A calibration JSON written by calibrate_csv (InputError naming the file if unreadable)."""
    try:
        text = Path(path).read_text(encoding="utf-8")
    except (FileNotFoundError, UnicodeDecodeError) as exc:
        raise InputError(f"{path}: cannot read calibration ({exc})") from None
    return Calibration.from_json(text)


def flag_names(flags: int) -> str:
    """DecoderFlag bits as names joined by "+" (field_low, field_high, non_finite, out_of_range,
    not_configured), "ok" for 0."""
    names = [name.lower() for name, flag in _core.DecoderFlag.__members__.items() if flags & int(flag)]
    return "+".join(names) if names else "ok"


def decode_csv(calibration_path: Path, input_path: Path, csv_path: Path) -> int:
    """Decode the bx, by samples of `input_path` into `csv_path`; returns the number of samples.
    Columns: bx, by, angle_deg (empty for a flagged sample: no angle was measured there), flags
    (the decoder's DecoderFlag bits, 0 = good) and health (their names, "ok" when good). An empty
    cell of bx or by is NaN, which the decoder flags non_finite."""
    cal = read_calibration(calibration_path)
    cols = read_numeric_columns(input_path, ("bx", "by"))
    angle, flags = cal.decode_with_flags(cols["bx"], cols["by"])
    write_columns_csv(csv_path, {"bx": cols["bx"], "by": cols["by"], "angle_deg": np.rad2deg(angle),
                                 "flags": flags.astype(np.int64), "health": [flag_names(int(f)) for f in flags]},
                      nan_as="")
    return len(angle)
