"""Generate bench/embedded/blend_inputs.inc: the blend landing's input set (blend.cpp).

Predictive mode "blend" adds two calls to a drive's chain (the engine's BlendTrim): every sample
of the move, the landing's own current observer (the measured current less the landing model's
brake, T_b(t)/K_t along the motion); from the brake's actuation until rest, BlendLanding::step.
Its inputs are replayed from closed-loop blend runs (t_s, theta_meas_rad, current_meas_a,
decoder_flags as `predstop run --mode blend --csv` writes them), cut AFTER_ACTUATION samples after
the actuation. The settings are the engine's for the run's first move
(`_core.blend_landing_settings`: the landing with its σ of θ̂, ω̂ and d̂, and its observer); the
actuation instant is the run's, and σ_p, the stop's predicted σ of the brake alone's landing, is
that of the same run in brake mode (the two fire at the same instant; a trimmed landing does not
report it). Every float as its IEEE-754 bit pattern.

Run: python bench/embedded/make_blend_inputs.py   (needs the predstop package)
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

import predstop.experiments as experiments
import predstop.scenario as scenario_mod
from predstop import _core

from make_chain_inputs import assignments, bits, fields, inc_header, samples_array, write_inc

HERE = Path(__file__).resolve().parent
OUT = HERE / "blend_inputs.inc"
AFTER_ACTUATION = 300  # samples kept after the actuation (the landing ends at rest well before)

# (name, scenario, --set overrides, the trim must engage): the model's own plant, where the
# brake alone is the more exact landing; a weaker and a stronger brake than the model; a reverse
# move; 250 Hz; `field`, whose per-stop scatter the band knows (the trim engages at once).
CASES = [
    ("paper", "paper", {}, False),
    ("weak_brake", "paper", {"brake.delivered_pct": 75.0}, True),
    ("strong_brake", "paper", {"brake.delivered_pct": 130.0, "motion.speed_dps": 400.0,
                               "motion.target_deg": 360.0}, True),
    ("reverse_weak", "paper", {"brake.delivered_pct": 75.0, "motion.speed_dps": -200.0,
                               "motion.target_deg": -120.0}, True),
    ("weak_250hz", "paper", {"brake.delivered_pct": 75.0, "simulation.sample_rate_hz": 250.0}, True),
    ("field", "field", {}, True),
]
SEED = 1


def raw_run(sc, mode: str) -> tuple[dict, "_core.ExperimentConfig"]:
    cfg = experiments.build_config(sc, "predictive", mode)
    return _core.Experiment(cfg).run(), cfg


def main() -> None:
    out = inc_header("make_blend_inputs.py",
                     f"The blend landing, seed {SEED}: {', '.join(c[0] for c in CASES)}", "blend_inputs")
    cases = []
    for name, scenario, overrides, engages in CASES:
        sc = scenario_mod.load_scenario(scenario, [f"{k}={v}" for k, v in overrides.items()], seed=SEED)
        raw, cfg = raw_run(sc, "blend")
        brake_raw, _ = raw_run(sc, "brake")
        if raw["brake_fire_time_s"] != brake_raw["brake_fire_time_s"]:
            raise SystemExit(f"{name}: blend and brake mode fire at different instants")
        landing, observer = _core.blend_landing_settings(cfg)
        t = np.asarray(raw["t_s"])
        actuation = float(raw["actuation_time_s"])
        k_act = int(np.searchsorted(t, actuation))  # the first sample at or after it: the engine actuates there
        end = min(len(t), k_act + AFTER_ACTUATION)
        direction = 1.0 if cfg.target_rad >= 0 else -1.0
        sigma_p = float(brake_raw["predicted_error_std_rad"])
        out.append(samples_array(name, [raw[k] for k in ("t_s", "theta_meas_rad", "current_meas_a",
                                                          "decoder_flags")], end))
        out.append(f"""inline void configure_{name}(predstop::BlendLandingParams<float>& l,
    predstop::CurrentObserverParams<float>& o, Case& c) {{
  {assignments('l', fields(landing))}
  {assignments('o', fields(observer))}
  c.torque_constant = f32({bits(cfg.current_observer.torque_constant)}); c.direction = {direction:+.1f}f;
  c.actuation_time = f32({bits(actuation)}); c.actuation_sample = {k_act};
  c.brake_landing_std = {f"f32({bits(sigma_p)})" if math.isfinite(sigma_p) else "__builtin_inff()"};
  c.engages = {'true' if engages else 'false'}; c.samples = {end};
}}""")
        cases.append((name, end, k_act))
    write_inc(OUT, out, "blend_inputs", [(name, n) for name, n, _ in cases],
              [f"// case {i} {name}: {n} samples, the actuation at sample {k_act}"
               for i, (name, n, k_act) in enumerate(cases)])

if __name__ == "__main__":
    main()
