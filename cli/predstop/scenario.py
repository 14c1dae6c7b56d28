"""Scenarios: TOML files whose keys carry their units, validated against one schema.

A scenario is a set of sections (motion, plant, motor, drive, brake, load, sensor, observer,
controller, simulation). Built-ins ship in ``predstop/scenarios``; a built-in may start with
``extends = "paper"`` and list only what differs. ``--set section.key=value`` overrides apply last.
"""

from __future__ import annotations

import difflib
import math
import tomllib
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Any

import tomli_w

from predstop.errors import ScenarioError
from predstop.keys import (AUTO, CONTROLLERS, DEFAULTS, INT_LIMIT, KEYS, MODES, OBSERVERS, PREDICTORS, SCHEMA,
                           SECTIONS, Key)

DEFAULT_SCENARIO = "paper"  # built in: the key table's defaults (keys.py)
PAPER_ABOUT = ("The reference scenario `paper`: a small 12 V DC servo with a spring-applied electromagnetic "
               "brake, a 12-bit magnetic angle sensor and a 1 kHz control loop, chosen so that the purely "
               "reactive stop overshoots 6–8° as the source paper reports; the key table's defaults "
               "(cli/predstop/keys.py), equal to the C++ defaults (cpp/sim/include/predstop/sim/paper.hpp), "
               "where each number carries its source.")
MAX_SCENARIO_BYTES = 1 << 20  # a scenario file is a page of TOML; refuse anything over 1 MiB


@dataclass(frozen=True)
class Scenario:
    """A complete, validated scenario: every schema key has a value."""

    name: str
    values: Mapping[str, Any]  # "section.key" → value

    def __getitem__(self, path: str) -> Any:
        return self.values[path]

    def section(self, name: str) -> dict[str, Any]:
        prefix = name + "."
        return {p[len(prefix):]: v for p, v in self.values.items() if p.startswith(prefix)}

    def to_toml(self, comments: bool = True) -> str:
        """Render as TOML, one comment per key (meaning and unit)."""
        lines = [f"# predstop scenario {self.name!r}"]
        for section in SECTIONS:
            lines.append("")
            lines.append(f"[{section}]")
            for key in SCHEMA:
                if key.section != section:
                    continue
                text = tomli_w.dumps({key.name: self.values[key.path]}).rstrip("\n")
                if comments:
                    unit = f" [{key.unit}]" if key.unit else ""
                    text = f"{text:<40} # {key.help}{unit}"
                lines.append(text)
        return "\n".join(lines) + "\n"


def builtin_names() -> list[str]:
    """Names of the scenarios shipped with predstop: `paper` (the key table's defaults) and the
    files in predstop/scenarios."""
    folder = resources.files("predstop") / "scenarios"
    files = [p.name[: -len(".toml")] for p in folder.iterdir() if p.name.endswith(".toml")]
    return sorted({DEFAULT_SCENARIO, *files})


def builtin_about(name: str) -> str:
    """What a built-in scenario is: `paper`'s description, or a file's leading comment lines."""
    if name == DEFAULT_SCENARIO:
        return PAPER_ABOUT
    text = (resources.files("predstop") / "scenarios" / f"{name}.toml").read_text(encoding="utf-8")
    head = []
    for line in text.splitlines():
        if not line.startswith("#"):
            break
        head.append(line.lstrip("#").strip())
    return " ".join(head)


def _read_toml(source: str) -> tuple[str, dict[str, Any]]:
    """Parse a built-in name or a TOML file path → (name, raw tables)."""
    if source in builtin_names():
        text = (resources.files("predstop") / "scenarios" / f"{source}.toml").read_text(encoding="utf-8")
        name = source
    else:
        path = Path(source)
        if not path.is_file():
            raise ScenarioError(source, f"no such scenario file or built-in (built-ins: {', '.join(builtin_names())})")
        try:
            if path.stat().st_size > MAX_SCENARIO_BYTES:
                raise ScenarioError(source, f"larger than {MAX_SCENARIO_BYTES} bytes: not a scenario file")
            text = path.read_text(encoding="utf-8")
        except UnicodeDecodeError as exc:
            raise ScenarioError(source, f"not UTF-8 text (byte {exc.start}): not a TOML scenario") from None
        except OSError as exc:
            raise ScenarioError(source, f"cannot read: {exc.strerror or exc}") from None
        name = path.stem
    try:
        return name, tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ScenarioError(source, f"malformed TOML: {exc}") from None
    except RecursionError:
        raise ScenarioError(source, "malformed TOML: arrays or tables nested too deeply") from None


def _flatten(raw: Mapping[str, Any], origin: str) -> dict[str, Any]:
    flat: dict[str, Any] = {}
    for section, table in raw.items():
        if section == "extends":
            continue
        if not isinstance(table, dict):
            raise ScenarioError(section, f"expected a [{section}] table in {origin}")
        for key, value in table.items():
            flat[f"{section}.{key}"] = value
    return flat


def _unknown(path: str) -> ScenarioError:
    near = difflib.get_close_matches(path, list(KEYS), n=1)
    hint = f" (did you mean {near[0]}?)" if near else ""
    return ScenarioError(path, f"unknown key{hint}")


def _resolve(source: str, seen: tuple[str, ...] = ()) -> tuple[str, dict[str, Any]]:
    if source in seen:
        raise ScenarioError(source, "circular 'extends'")
    if source == DEFAULT_SCENARIO:
        return source, dict(DEFAULTS)
    name, raw = _read_toml(source)
    flat: dict[str, Any] = {}
    parent = raw.get("extends")
    if parent is not None:
        if not isinstance(parent, str):
            raise ScenarioError("extends", f"expected a scenario name, got {parent!r}")
        flat.update(_resolve(parent, (*seen, source))[1])
    flat.update(_flatten(raw, source))
    return name, flat


def parse_override(text: str) -> tuple[str, Any]:
    """Parse ``section.key=value`` (value in TOML syntax; bare words are strings)."""
    if "=" not in text:
        raise ScenarioError(text, "expected section.key=value")
    path, _, raw_value = text.partition("=")
    path, raw_value = path.strip(), raw_value.strip()
    if path not in KEYS:
        raise _unknown(path)
    try:
        value = tomllib.loads(f"v = {raw_value}")["v"]
    except tomllib.TOMLDecodeError:
        value = raw_value
    except RecursionError:
        raise ScenarioError(path, "value nested too deeply") from None
    return path, value


def load_scenario(source: str = DEFAULT_SCENARIO, overrides: Iterable[str] = (), seed: int | None = None) -> Scenario:
    """Load a built-in or a TOML file, apply ``section.key=value`` overrides and an optional seed."""
    name, flat = _resolve(source)
    for text in overrides:
        path, value = parse_override(text)
        flat[path] = value
    if seed is not None:
        flat["simulation.seed"] = seed
    return validate(name, flat)


def validate(name: str, flat: Mapping[str, Any]) -> Scenario:
    """Check every key (known, typed, in range) and the cross-key rules."""
    for path in flat:
        if path not in KEYS:
            raise _unknown(path)
    missing = [p for p in KEYS if p not in flat]
    if missing:
        raise ScenarioError(missing[0], "missing (every scenario key needs a value; use extends = \"paper\")")
    values = {p: KEYS[p].check(flat[p]) for p in KEYS}
    if values["plant.static_torque_nm"] < values["plant.coulomb_torque_nm"]:
        raise ScenarioError("plant.static_torque_nm", "must be >= plant.coulomb_torque_nm")
    if values["motion.speed_dps"] == 0.0:
        raise ScenarioError("motion.speed_dps", "must be non-zero (its sign is the direction)")
    if values["motion.target_deg"] * math.copysign(1.0, values["motion.speed_dps"]) <= 0.0:
        raise ScenarioError("motion.target_deg", "must lie ahead of 0° in the direction of motion.speed_dps")
    if values["magnet.model"] != "ideal" and values["magnet.channels"] == 1 and values["magnet.calibration"] == "fit":
        raise ScenarioError("magnet.calibration", "fit needs two channels (magnet.channels = 2)")
    if values["load.spring_nm_per_rad"] > 0.0 and values["load.step_by"] != "none":
        raise ScenarioError("load.step_by", "a load is either a spring or a step, not both")
    if values["motion.step_deg"] == 0.0:
        raise ScenarioError("motion.step_deg", "must be non-zero or \"auto\" [deg]")
    if values["motion.speed_random_max_dps"] > 0.0 and not (
            0.0 < values["motion.speed_random_min_dps"] <= values["motion.speed_random_max_dps"]):
        raise ScenarioError("motion.speed_random_min_dps", "must be > 0 and <= motion.speed_random_max_dps")
    # --- per-stop actuation scatter: a σ no larger than its mean ---
    for std, mean in (("brake.dead_time_std_s", "brake.dead_time_s"), ("brake.lag_std_s", "brake.lag_s")):
        if values[std] > values[mean]:
            raise ScenarioError(std, f"must be <= {mean} ({values[mean]:g} s): a σ no larger than its mean")
    # --- end of the actuation scatter ---
    _check_load_holdable(values)
    _check_drive_model_samples(values)
    return Scenario(name=name, values=values)


DRIVE_MODEL_MAX_SAMPLES = 1e6  # samples the drive predictor steps through per prediction (core bound)


def _check_drive_model_samples(values: Mapping[str, Any]) -> None:
    """The drive predictor steps its model sample by sample through the dead time and the
    horizon; the core bounds each to DRIVE_MODEL_MAX_SAMPLES samples (τ·f_s <= 10⁶), so the sample
    rate's bound is 10⁶ / the longer of the two."""
    if values["controller.predictor"] != "drive":
        return
    span_key = max(("controller.model_dead_time_s", "controller.prediction_horizon_s"), key=lambda k: values[k])
    span = values[span_key]
    rate = values["simulation.sample_rate_hz"]
    # As the core counts them: τ / Ts with Ts = 1/f_s (0.1 s at 1e7 Hz is 1e6 + 1e-10 samples).
    if span > 0.0 and span / (1.0 / rate) > DRIVE_MODEL_MAX_SAMPLES:
        raise ScenarioError("simulation.sample_rate_hz",
                            f"must be < {DRIVE_MODEL_MAX_SAMPLES / span:.6g} Hz with controller.predictor = drive: "
                            f"the drive model steps through {span_key} = {span:g} s sample by sample, at most "
                            f"{DRIVE_MODEL_MAX_SAMPLES:.0e} samples (or controller.predictor = constant_speed)")


def _check_load_holdable(values: Mapping[str, Any]) -> None:
    """The largest load torque on the way to the target must be less than what the brake and the
    Coulomb friction together oppose (|T_L| < T_b + T_c); a larger load runs away from the brake."""
    hold = values["brake.torque_nm"] + values["plant.coulomb_torque_nm"]
    base = values["load.torque_nm"]
    loads = [("load.torque_nm", abs(base))]
    if values["load.step_by"] != "none":
        loads.append(("load.step_torque_nm", abs(base + values["load.step_torque_nm"])))
    k = values["load.spring_nm_per_rad"]
    if k > 0.0:
        zero = math.radians(values["load.spring_zero_deg"])
        for angle in (0.0, math.radians(values["motion.target_deg"])):
            loads.append(("load.spring_nm_per_rad", abs(base + k * (angle - zero))))
    key, torque = max(loads, key=lambda item: item[1])
    if not torque < hold:
        raise ScenarioError(key, f"load torque {torque:g} N·m on the way to the target is more than the brake can hold "
                                 f"(brake.torque_nm + plant.coulomb_torque_nm = {hold:g} N·m)")


__all__ = ["AUTO", "CONTROLLERS", "DEFAULT_SCENARIO", "INT_LIMIT", "KEYS", "MODES", "OBSERVERS", "PREDICTORS",
           "SCHEMA", "SECTIONS", "Key", "Scenario", "builtin_about", "builtin_names", "load_scenario", "parse_override", "validate"]
