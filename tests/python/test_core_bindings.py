"""The bindings reproduce the C++ core's results; bad parameters raise a ValueError naming the field."""

import math

import numpy as np
import pytest

import predstop
from predstop import _core


def paper_params(target: float = math.pi / 2) -> "_core.PredictiveStopParams":
    p = _core.PredictiveStopParams()
    p.target = target
    p.inertia = 5e-4
    p.brake_torque = 0.02
    p.dead_time = 0.02
    p.sample_period = 1e-3
    return p


def test_event_time_matches_closed_form():
    tau, status = _core.solve_event_time(1.0, 2.0, 0.0, 5.0)
    assert status == _core.Status.OK
    assert tau == pytest.approx(2.0, rel=1e-15)
    tau, status = _core.solve_event_time(0.0, 0.0, 2.0, 2.0)
    assert tau == pytest.approx(math.sqrt(2.0), rel=1e-15)
    assert _core.solve_event_time(0.0, 2.0, -2.0, 2.0)[1] == _core.Status.NOT_REACHED
    assert _core.solve_event_time(0.0, 2.0, 0.0, -1.0)[1] == _core.Status.ALREADY_PASSED


def test_event_time_vectorized_agrees_with_scalar():
    rng = np.random.default_rng(3)
    n = 1000
    theta, target = rng.uniform(-5, 5, n), rng.uniform(-5, 5, n)
    w, acc = rng.uniform(-10, 10, n), rng.uniform(-50, 50, n)
    tau, status = _core.solve_event_time_many(theta, w, acc, target)
    for i in range(0, n, 37):
        t_i, s_i = _core.solve_event_time(theta[i], w[i], acc[i], target[i])
        assert int(s_i) == status[i]
        assert (math.isinf(t_i) and math.isinf(tau[i])) or t_i == tau[i]
    ok = status == int(_core.Status.OK)
    residual = theta[ok] + w[ok] * tau[ok] + 0.5 * acc[ok] * tau[ok] ** 2 - target[ok]
    assert np.max(np.abs(residual)) < 1e-9 * 50


def test_kinematics_vectorize_and_limit():
    w = np.array([0.5, 2.5, 10.0])
    np.testing.assert_allclose(_core.braking_distance_constant(w, 40.0), w**2 / 80.0, rtol=1e-15)
    exact = _core.braking_distance_coulomb_viscous(w, 44.0, 0.2)
    b, a = 0.2, 44.0
    np.testing.assert_allclose(exact, w / b - a / b**2 * np.log1p(b * w / a), rtol=1e-9)
    np.testing.assert_allclose(_core.braking_distance_coulomb_viscous(w, 44.0, 0.0), w**2 / 88.0)


def test_predictive_fire_time_is_eq_15_16():
    ctrl = _core.PredictiveStop(paper_params())
    t = np.arange(0, 1.0, 1e-3)
    kind, fire = ctrl.step_many(t, 2.5 * t, np.full_like(t, 2.5), np.zeros_like(t))
    first = int(np.argmax(kind == int(_core.CommandKind.BRAKE)))
    expected = (math.pi / 2 - 2.5 * 0.02 - 2.5**2 / (2 * 0.02 / 5e-4)) / 2.5
    assert fire[first] == pytest.approx(expected, abs=1e-12)
    assert t[first] <= fire[first] < t[first] + 1e-3
    assert ctrl.phase == _core.StopPhase.BRAKING


def test_reactive_fires_at_first_sample_past_target():
    p = _core.ReactiveStopParams()
    p.target = 1.0
    ctrl = _core.ReactiveStop(p)
    cmd = None
    for k in range(1000):
        cmd = ctrl.step(_core.Estimate(time=k * 1e-3, angle=2.5 * k * 1e-3, speed=2.5))
        if cmd.kind == _core.CommandKind.BRAKE:
            break
    assert cmd is not None and cmd.fire_time == pytest.approx(0.4, abs=1e-12)


def test_nan_measurement_brakes_with_fault():
    ctrl = _core.PredictiveStop(paper_params())
    ctrl.step(_core.Estimate(time=0.001, angle=0.0025, speed=2.5))
    cmd = ctrl.step(_core.Estimate(time=0.002, angle=float("nan"), speed=2.5))
    assert cmd.kind == _core.CommandKind.BRAKE
    assert cmd.status == _core.Status.FAULT
    assert math.isfinite(cmd.fire_time)
    assert ctrl.fault_reason == _core.Status.NON_FINITE_MEASUREMENT


@pytest.mark.parametrize(
    ("field", "value"),
    [
        ("inertia", 0.0),
        ("inertia", -1.0),
        ("brake_torque", 0.0),
        ("dead_time", -0.001),
        ("sample_period", 0.0),
        ("sample_period", float("inf")),
        ("target", float("nan")),
    ],
)
def test_invalid_parameters_raise_value_error_naming_field(field, value):
    p = paper_params()
    setattr(p, field, value)
    with pytest.raises(ValueError, match=rf"\b{field}\b") as info:
        _core.PredictiveStop(p)
    assert isinstance(info.value, predstop.ParameterError)


def test_core_parameter_error_carries_the_component_field_and_reason():
    p = paper_params()
    p.brake_torque = -1.0
    with pytest.raises(predstop.ParameterError) as info:
        _core.PredictiveStop(p)
    assert info.value.field == "PredictiveStopParams.brake_torque"
    assert info.value.reason == "must be finite and > 0 [N*m]"
    assert str(info.value) == f"{info.value.field}: {info.value.reason}"


def test_parameter_error_keeps_field_and_reason_through_pickle():
    import pickle

    err = _core.ParameterError("drive_model.horizon: must be finite and >= 0 [s]",
                               "drive_model.horizon", "must be finite and >= 0 [s]")
    back = pickle.loads(pickle.dumps(err))
    assert type(back) is _core.ParameterError
    assert (str(back), back.field, back.reason) == (str(err), err.field, err.reason)
    # Raised by the Python package with a message only: no field, no reason.
    plain = _core.ParameterError("controller: unknown 'x'")
    assert (str(plain), plain.field, plain.reason) == ("controller: unknown 'x'", None, None)


def test_status_enum_is_the_core_table():
    members = _core.Status.__members__
    assert len(members) == _core.STATUS_COUNT
    assert sorted(int(s) for s in members.values()) == list(range(_core.STATUS_COUNT))
    for name, status in members.items():
        assert _core.status_name(status) == name.lower()  # the fault reasons use name.lower()
        assert _core.status_message(status)
    assert int(_core.Status.OK) == 0
    assert int(_core.Status.INVALID_REST_COMPLIANCE) == 67
    assert _core.status_field(_core.Status.INVALID_BRAKE_SHARE) == "brake_share"
    assert _core.status_field(_core.Status.INVALID_ITERATIONS) == "iterations"


def test_pid_bindings_saturate():
    p = _core.PidParams()
    p.target = 10.0
    p.ki = 100.0
    pid = _core.Pid(p)
    for k in range(1000):
        cmd = pid.step(_core.Estimate(time=k * 1e-3, angle=0.0))
    assert cmd.speed_reference == pytest.approx(p.output_limit)
    assert abs(pid.integral) <= p.output_limit


def paper_drive_aware() -> "_core.DriveAwareStopParams":
    """The engine's drive-aware stop on `paper`: its belief and the drive's own settings."""
    c = _core.ExperimentConfig()
    p = _core.DriveAwareStopParams()
    p.stop = c.predictive
    p.drive = c.drive_model
    p.drive.cruise_speed = c.drive.cruise_speed_rad_s
    p.drive.start_acceleration = c.drive.start_acceleration_rad_s2
    p.drive.speed_kp = c.drive.speed_kp_v_s_per_rad
    p.drive.speed_ki = c.drive.speed_ki_v_per_rad
    p.drive.supply_voltage = c.drive.supply_voltage_v
    p.horizon = c.prediction_horizon_s
    p.average_delay = c.fire_time_average_delay_s
    return p


def cruising(stop: "_core.DriveAwareStop", t: float, angle: float, speed: float) -> "_core.Command":
    est = _core.Estimate()
    est.time, est.angle, est.speed = t, angle, speed
    # At cruise: the reference is reached, the PI holds the voltage that balances friction.
    return stop.step(est, _core.DriveSignals(speed, 0.05, 0.1))


def test_drive_aware_stop_predicts_the_drive_then_brakes():
    p = paper_drive_aware()
    stop = _core.DriveAwareStop(p)
    speed = p.drive.cruise_speed
    assert math.isnan(stop.onset_speed)
    far = cruising(stop, 0.0, 0.2, speed)
    assert far.kind == _core.CommandKind.DRIVE
    assert far.fire_time > 0.0  # the command instant lies ahead
    assert stop.onset_speed == pytest.approx(speed, rel=0.2)  # the drive holds its cruise
    assert stop.phase == _core.StopPhase.DRIVING
    near = cruising(stop, 1e-3, p.stop.target, speed)  # on the target: too late, brake now
    assert near.kind == _core.CommandKind.BRAKE
    assert stop.phase in (_core.StopPhase.STOP_SCHEDULED, _core.StopPhase.BRAKING)
    assert stop.params.stop.target == p.stop.target


def test_drive_aware_stop_nan_estimate_faults_and_bad_params_name_the_field():
    stop = _core.DriveAwareStop(paper_drive_aware())
    est = _core.Estimate()
    est.angle = float("nan")
    assert stop.step(est, _core.DriveSignals(0.0)).kind == _core.CommandKind.BRAKE
    assert stop.phase == _core.StopPhase.FAULT
    assert stop.fault_reason != _core.Status.OK
    p = paper_drive_aware()
    p.drive.resistance = 0.0
    with pytest.raises(predstop.ParameterError, match="resistance"):
        _core.DriveAwareStop(p)
