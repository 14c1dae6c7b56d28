"""Generate bench/embedded/inputs.inc: the shared input set of the embedded benchmark.

The same file is compiled into the Cortex-M4F image and into the x86 float build of the driver,
so both run bit-identical float inputs and parameters. Every float is written as its IEEE-754
bit pattern (no decimal round trip). Deterministic: a fixed seed, the simulator's own paper run.

Cases:
  recorded   raw field (bx, by) of the `paper` scenario's closed-loop predictive run (its true
             angle through a two-channel sensor with offsets, gain mismatch, non-orthogonality,
             0.07 mT noise and a 12-bit ADC), decoded with a calibration fitted on a slow turn.
  synthetic  noise-free field of a start ramp (25 rad/s²), a cruise with a slow speed drift
             (±0.5 rad/s²) and a brake to rest: the observer's ε̂ is nonzero on every sample.
  newton     estimates (t, θ, ω, ε) straight into the stop: |ε| up to 20 rad/s² either way,
             speeds 0.2–5 rad/s, command instants 2 ms–0.8 s ahead (Newton with ε ≠ 0), the
             speed at the command at least 30 % of the present one.

Run: python bench/embedded/make_inputs.py   (needs the predstop package, e.g. .venv/bin/python)
"""

from __future__ import annotations

import math
import struct
from pathlib import Path

import numpy as np

import predstop.experiments as experiments
from predstop import _core
import predstop.scenario as scenario_mod
from predstop.calibration import calibrate

HERE = Path(__file__).resolve().parent
OUT = HERE / "inputs.inc"
SEED = 20261216

B0_T = 0.082            # field amplitude at the sensor [T] (paper.hpp magnet_amplitude_t)
NOISE_T = 7e-5          # white noise per channel [T] (paper.hpp magnet_field_noise_rms_t)
FULL_SCALE_T = 0.2      # ADC range ±[T] (paper.hpp magnet_adc_full_scale_t)
ADC_BITS = 12
OFFSET_X_T = 0.01 * B0_T   # 1 % offset → ≈ 0.57° first harmonic without calibration
OFFSET_Y_T = -0.005 * B0_T
GAIN_RATIO = 1.01          # 1 % gain mismatch → ≈ 0.29° second harmonic
PHASE_RAD = math.radians(0.3)
LATENCY_S = 1e-4           # sensor latency (paper.hpp sensor_latency_s)


def f32_bits(x: float) -> int:
    return struct.unpack("<I", struct.pack("<f", float(np.float32(x))))[0]


def field(theta: np.ndarray, rng: np.random.Generator | None) -> tuple[np.ndarray, np.ndarray]:
    """Two-channel sensor: bx = ox + B0 cos θ, by = oy + g·B0 sin(θ + φ), noise, 12-bit ADC."""
    bx = OFFSET_X_T + B0_T * np.cos(theta)
    by = OFFSET_Y_T + GAIN_RATIO * B0_T * np.sin(theta + PHASE_RAD)
    if rng is not None:
        bx = bx + rng.normal(0.0, NOISE_T, bx.shape)
        by = by + rng.normal(0.0, NOISE_T, by.shape)
    lsb = 2 * FULL_SCALE_T / 2**ADC_BITS
    return np.round(bx / lsb) * lsb, np.round(by / lsb) * lsb


def synthetic_angle(t: np.ndarray) -> np.ndarray:
    """Start ramp to 2.4 rad/s at 25 rad/s², cruise with a ±0.5 rad/s² drift, brake at 44 rad/s²."""
    theta = np.empty_like(t)
    omega = 0.0
    angle = 0.0
    dt = t[1] - t[0]
    for k, tk in enumerate(t):
        theta[k] = angle
        if tk < 0.096:
            acc = 25.0
        elif tk < 0.64:
            acc = 0.5 * math.sin(2 * math.pi * tk / 0.25)
        else:
            acc = -44.0 if omega > 0 else 0.0
        new_omega = max(omega + acc * dt, 0.0) if tk >= 0.64 else omega + acc * dt
        angle += 0.5 * (omega + new_omega) * dt
        omega = new_omega
    return theta


def newton_states(rng: np.random.Generator, n: int) -> np.ndarray:
    """(t, θ, ω, ε) rows whose command instant lies 2 ms–0.8 s ahead for the paper's stop."""
    rows = []
    target = math.pi / 2
    while len(rows) < n:
        speed = rng.uniform(0.2, 5.0)
        acc = rng.uniform(-20.0, 20.0)
        lead = rng.uniform(0.002, 0.8)  # approximate time to the command [s]
        reach = speed * 0.02 + speed * speed / (2 * 44.0) + speed * 0.005
        travel = speed * lead + 0.5 * acc * lead * lead
        # Keep clear of the decision boundary ω(τ) = 0 at the command, where the outcome
        # (fire at τ, or keep driving because the approach stops first) flips on a rounding.
        if travel <= 0 or speed + 1.5 * acc * lead <= 0.3 * speed:
            continue
        angle = target - reach - travel
        rows.append((rng.uniform(0.0, 2.0), angle, speed, acc))
    return np.asarray(rows)


def emit_array(name: str, values: np.ndarray) -> str:
    flat = [f"0x{f32_bits(v):08x}u" for v in np.ravel(values)]
    lines = [", ".join(flat[i:i + 8]) for i in range(0, len(flat), 8)]
    body = ",\n    ".join(lines)
    return f"inline constexpr std::uint32_t {name}[] = {{\n    {body}}};\n"


def main() -> None:
    rng = np.random.default_rng(SEED)
    sc = scenario_mod.load_scenario("paper")
    cfg = _core.prepared(experiments.build_config(sc, "predictive", "brake"))  # the belief applied
    result = experiments.run(sc, "predictive", "brake")
    t = np.asarray(result.arrays["t_s"])
    theta = np.asarray(result.arrays["theta_rad"])
    theta_seen = np.interp(t - LATENCY_S, t, theta)  # the sensor reads the angle LATENCY_S ago
    rec_bx, rec_by = field(theta_seen, rng)

    turn = np.linspace(0.0, 2 * math.pi, 720, endpoint=False)
    cal_bx, cal_by = field(turn, rng)
    cal = calibrate(cal_bx, cal_by, angle=turn)

    ts = cfg.predictive.sample_period
    t_syn = np.arange(0, 900) * ts
    syn_bx, syn_by = field(synthetic_angle(t_syn), None)

    states = newton_states(rng, 200)

    p = cfg.predictive
    o = cfg.observer
    k = cfg.kalman
    scalars = {
        "kTarget": p.target, "kInertia": p.inertia, "kBrakeTorque": p.brake_torque,
        "kCoulombTorque": p.coulomb_torque, "kViscous": p.viscous_coefficient,
        "kLoadTorque": p.load_torque, "kDeadTime": p.dead_time, "kBrakeLag": p.brake_lag,
        "kSamplePeriod": p.sample_period, "kRestSpeed": p.rest_speed,
        "kFireTimeFilter": p.fire_time_filter,
        "kBandwidth": o.bandwidth, "kLatency": o.latency,
        "kAccelerationFilter": o.acceleration_filter_time,
        "kProcessNoise": k.process_noise, "kMeasurementNoise": k.measurement_noise,
        "kInitialSpeedStd": k.initial_speed_std,
        "kInitialAccelerationStd": k.initial_acceleration_std,
        "kCalOffsetX": cal.offset_x, "kCalOffsetY": cal.offset_y,
        "kCalAmplitude": cal.amplitude, "kCalGainRatio": cal.gain_ratio,
        "kCalPhase": cal.phase, "kCalAngleOffset": cal.angle_offset,
    }
    out = [
        "// Generated by bench/embedded/make_inputs.py: do not edit. Float bit patterns (IEEE-754).",
        f"// paper scenario, predictive stop, brake mode; seed {SEED}.",
        "#pragma once",
        "#include <cstdint>",
        "namespace inputs {",
        f"inline constexpr bool kPaperUsesAcceleration = {'true' if p.use_acceleration else 'false'};",
    ]
    for name, value in scalars.items():
        out.append(f"inline constexpr std::uint32_t {name} = 0x{f32_bits(value):08x}u;  // {value!r}")
    out.append(emit_array("kCalHarmonicCos", np.asarray(cal.harmonic_cos)))
    out.append(emit_array("kCalHarmonicSin", np.asarray(cal.harmonic_sin)))
    out.append(f"inline constexpr int kRecordedSamples = {len(t)};")
    out.append(emit_array("kRecordedField", np.column_stack([rec_bx, rec_by])))
    out.append(f"inline constexpr int kSyntheticSamples = {len(t_syn)};")
    out.append(emit_array("kSyntheticField", np.column_stack([syn_bx, syn_by])))
    out.append(f"inline constexpr int kNewtonStates = {len(states)};")
    out.append(emit_array("kNewtonState", states))
    out.append("}  // namespace inputs")
    OUT.write_text("\n".join(out) + "\n")
    print(f"wrote {OUT.relative_to(HERE.parent.parent)}: {len(t)} recorded, {len(t_syn)} synthetic, "
          f"{len(states)} newton states")


if __name__ == "__main__":
    main()
