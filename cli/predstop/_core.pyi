"""
predstop compiled core: controllers, event-time estimation, plant simulation
"""
from __future__ import annotations
import collections.abc
import numpy
import numpy.typing
import typing
__all__: list[str] = ['ActuationScatterParams', 'AdaptationKind', 'AdaptationParams', 'BlendLanding', 'BlendLandingParams', 'BlendParams', 'BrakeSupervisionParams', 'BrakingFit', 'BrakingLearner', 'BrakingLearnerParams', 'BrakingModel', 'BrakingScatter', 'BridgeCutoff', 'BridgeCutoffParams', 'CalibrationFit', 'CalibrationSource', 'Command', 'CommandKind', 'ControllerBelief', 'ControllerKind', 'CurrentObserver', 'CurrentObserverParams', 'CurrentSensorParams', 'DecoderFlag', 'DecoderMode', 'DriveAwareStop', 'DriveAwareStopParams', 'DriveIdentifier', 'DriveIdentifierParams', 'DriveModelParams', 'DriveParams', 'DriveSignals', 'Estimate', 'Experiment', 'ExperimentConfig', 'KalmanObserver', 'KalmanObserverParams', 'LandingKind', 'LandingParams', 'LoadKind', 'LoadParams', 'MAX_HARMONIC', 'MagnetCalibration', 'MagnetDecoder', 'MagnetDecoderParams', 'MagnetReading', 'MagnetSensorParams', 'MoveSequenceParams', 'ObserverKind', 'PLANT_STATE_NAMES', 'ParameterError', 'Pid', 'PidParams', 'PlantParams', 'PlantState', 'PredictiveStop', 'PredictiveStopParams', 'PredictorKind', 'RampStop', 'RampStopParams', 'ReactiveStop', 'ReactiveStopParams', 'STATUS_COUNT', 'SensorModel', 'SensorParams', 'SimulationError', 'SimulationParams', 'Status', 'StopPhase', 'TOLERANCE_BAND_Z', 'TerminalCorrection', 'TerminalCorrectionParams', 'TrackingObserver', 'TrackingObserverParams', 'acceleration_noise_gain', 'blend_landing_settings', 'brake_share_of', 'brake_transient_stop_time', 'brake_transient_travel', 'brake_transient_viscous_loss', 'braking_distance_constant', 'braking_distance_coulomb_viscous', 'braking_model_of', 'bridge_cutoff_params', 'calibrate', 'prepared', 'replay', 'simulate_plant', 'solve_event_time', 'solve_event_time_many', 'status_field', 'status_message', 'status_name', 'stop_time_coulomb_viscous', 'travel_during_delay', 'validate_calibration', 'with_braking_model']
class ParameterError(ValueError):
    """
    An invalid parameter: .field names it (for the engine, its dotted path in the engine's
        config, e.g. "current_observer.disturbance_hold_time"), .reason is the rule it breaks and
        str() is "field: reason". Raised with a message only, .field and .reason are None.
    """
    field: str | None
    reason: str | None
    def __init__(self, message: str, field: str | None = None, reason: str | None = None) -> None:
        ...
class SimulationError(RuntimeError):
    pass
class Status:
    """
    Members:
    
      OK
    
      INVALID_INERTIA
    
      INVALID_BRAKE_TORQUE
    
      INVALID_DEAD_TIME
    
      INVALID_BRAKE_LAG
    
      INVALID_SAMPLE_PERIOD
    
      INVALID_TARGET
    
      INVALID_FRICTION
    
      INVALID_GAINS
    
      INVALID_OUTPUT_LIMIT
    
      INVALID_FILTER_TIME
    
      INVALID_REST_SPEED
    
      INVALID_LOAD_TORQUE
    
      INVALID_DECELERATION
    
      INVALID_BAND
    
      NOT_CONFIGURED
    
      NON_FINITE_MEASUREMENT
    
      NOT_REACHED
    
      ALREADY_PASSED
    
      FAULT
    
      OUTLIER_REJECTED
    
      INVALID_BANDWIDTH
    
      INVALID_LATENCY
    
      INVALID_ACCELERATION_FILTER_TIME
    
      INVALID_OUTLIER_GATE
    
      INVALID_PROCESS_NOISE
    
      INVALID_MEASUREMENT_NOISE
    
      INVALID_INITIAL_UNCERTAINTY
    
      NON_INCREASING_TIME
    
      INVALID_CALIBRATION
    
      INVALID_FIELD_BAND
    
      INVALID_SINGLE_CHANNEL_RANGE
    
      TOO_FEW_SAMPLES
    
      NON_FINITE_SAMPLE
    
      DEGENERATE_ELLIPSE
    
      INCOMPLETE_TURN
    
      INVALID_FIRE_TIME_FILTER
    
      INVALID_RESISTANCE
    
      INVALID_INDUCTANCE
    
      INVALID_TORQUE_CONSTANT
    
      INVALID_BACK_EMF
    
      INVALID_SUPPLY_VOLTAGE
    
      INVALID_SPEED_GAINS
    
      INVALID_CRUISE_SPEED
    
      INVALID_START_ACCELERATION
    
      INVALID_HORIZON
    
      NON_FINITE_DRIVE_SIGNAL
    
      INVALID_ELECTRICAL_TIME_CONSTANT
    
      INVALID_FORGETTING
    
      INVALID_COVARIANCE_BOUND
    
      INVALID_PLAUSIBILITY_BAND
    
      BRAKE_FAULT
    
      INVALID_BRAKE_FRACTION
    
      INVALID_MONITOR_WINDOW
    
      INVALID_COAST_DECELERATION
    
      INVALID_MONITOR_HISTORY
    
      INVALID_ANGLE_NOISE
    
      INVALID_CRUISE_BANDWIDTH
    
      INVALID_TORQUE_LIMIT
    
      INVALID_TAPER_SPEED
    
      INVALID_LANDING_FILTER_TIME
    
      INVALID_DISTURBANCE_BANDWIDTH
    
      INVALID_STATIC_FRICTION
    
      INVALID_CURRENT_CORRECTION
    
      INVALID_DISTURBANCE_HOLD
    
      INVALID_DISTURBANCE_HOLD_TIME
    
      INVALID_AVERAGE_DELAY
    
      INVALID_REST_COMPLIANCE
    
      INVALID_ITERATIONS
    
      INVALID_MIN_SAMPLES
    
      INVALID_BRAKE_SHARE
    
      INVALID_MONITOR_SPREAD
    
      INVALID_DEADBAND
    
      INVALID_CREEP_SPEED
    
      INVALID_CREEP_DECELERATION
    
      INVALID_CREEP_SETTLE_TIME
    
      INVALID_LANDING_NOISE
    
      INVALID_CURRENT_OFFSET_MEMORY
    
      INVALID_CUTOFF_GATE
    
      INVALID_CURRENT_SPIKE_GATE
    
      INVALID_MAX_CONSECUTIVE_OUTLIERS
    """
    ALREADY_PASSED: typing.ClassVar[Status]
    BRAKE_FAULT: typing.ClassVar[Status]
    DEGENERATE_ELLIPSE: typing.ClassVar[Status]
    FAULT: typing.ClassVar[Status]
    INCOMPLETE_TURN: typing.ClassVar[Status]
    INVALID_ACCELERATION_FILTER_TIME: typing.ClassVar[Status]
    INVALID_ANGLE_NOISE: typing.ClassVar[Status]
    INVALID_AVERAGE_DELAY: typing.ClassVar[Status]
    INVALID_BACK_EMF: typing.ClassVar[Status]
    INVALID_BAND: typing.ClassVar[Status]
    INVALID_BANDWIDTH: typing.ClassVar[Status]
    INVALID_BRAKE_FRACTION: typing.ClassVar[Status]
    INVALID_BRAKE_LAG: typing.ClassVar[Status]
    INVALID_BRAKE_SHARE: typing.ClassVar[Status]
    INVALID_BRAKE_TORQUE: typing.ClassVar[Status]
    INVALID_CALIBRATION: typing.ClassVar[Status]
    INVALID_COAST_DECELERATION: typing.ClassVar[Status]
    INVALID_COVARIANCE_BOUND: typing.ClassVar[Status]
    INVALID_CREEP_DECELERATION: typing.ClassVar[Status]
    INVALID_CREEP_SETTLE_TIME: typing.ClassVar[Status]
    INVALID_CREEP_SPEED: typing.ClassVar[Status]
    INVALID_CRUISE_BANDWIDTH: typing.ClassVar[Status]
    INVALID_CRUISE_SPEED: typing.ClassVar[Status]
    INVALID_CURRENT_CORRECTION: typing.ClassVar[Status]
    INVALID_CURRENT_OFFSET_MEMORY: typing.ClassVar[Status]
    INVALID_CURRENT_SPIKE_GATE: typing.ClassVar[Status]
    INVALID_CUTOFF_GATE: typing.ClassVar[Status]
    INVALID_DEADBAND: typing.ClassVar[Status]
    INVALID_DEAD_TIME: typing.ClassVar[Status]
    INVALID_DECELERATION: typing.ClassVar[Status]
    INVALID_DISTURBANCE_BANDWIDTH: typing.ClassVar[Status]
    INVALID_DISTURBANCE_HOLD: typing.ClassVar[Status]
    INVALID_DISTURBANCE_HOLD_TIME: typing.ClassVar[Status]
    INVALID_ELECTRICAL_TIME_CONSTANT: typing.ClassVar[Status]
    INVALID_FIELD_BAND: typing.ClassVar[Status]
    INVALID_FILTER_TIME: typing.ClassVar[Status]
    INVALID_FIRE_TIME_FILTER: typing.ClassVar[Status]
    INVALID_FORGETTING: typing.ClassVar[Status]
    INVALID_FRICTION: typing.ClassVar[Status]
    INVALID_GAINS: typing.ClassVar[Status]
    INVALID_HORIZON: typing.ClassVar[Status]
    INVALID_INDUCTANCE: typing.ClassVar[Status]
    INVALID_INERTIA: typing.ClassVar[Status]
    INVALID_INITIAL_UNCERTAINTY: typing.ClassVar[Status]
    INVALID_ITERATIONS: typing.ClassVar[Status]
    INVALID_LANDING_FILTER_TIME: typing.ClassVar[Status]
    INVALID_LANDING_NOISE: typing.ClassVar[Status]
    INVALID_LATENCY: typing.ClassVar[Status]
    INVALID_LOAD_TORQUE: typing.ClassVar[Status]
    INVALID_MAX_CONSECUTIVE_OUTLIERS: typing.ClassVar[Status]
    INVALID_MEASUREMENT_NOISE: typing.ClassVar[Status]
    INVALID_MIN_SAMPLES: typing.ClassVar[Status]
    INVALID_MONITOR_HISTORY: typing.ClassVar[Status]
    INVALID_MONITOR_SPREAD: typing.ClassVar[Status]
    INVALID_MONITOR_WINDOW: typing.ClassVar[Status]
    INVALID_OUTLIER_GATE: typing.ClassVar[Status]
    INVALID_OUTPUT_LIMIT: typing.ClassVar[Status]
    INVALID_PLAUSIBILITY_BAND: typing.ClassVar[Status]
    INVALID_PROCESS_NOISE: typing.ClassVar[Status]
    INVALID_RESISTANCE: typing.ClassVar[Status]
    INVALID_REST_COMPLIANCE: typing.ClassVar[Status]
    INVALID_REST_SPEED: typing.ClassVar[Status]
    INVALID_SAMPLE_PERIOD: typing.ClassVar[Status]
    INVALID_SINGLE_CHANNEL_RANGE: typing.ClassVar[Status]
    INVALID_SPEED_GAINS: typing.ClassVar[Status]
    INVALID_START_ACCELERATION: typing.ClassVar[Status]
    INVALID_STATIC_FRICTION: typing.ClassVar[Status]
    INVALID_SUPPLY_VOLTAGE: typing.ClassVar[Status]
    INVALID_TAPER_SPEED: typing.ClassVar[Status]
    INVALID_TARGET: typing.ClassVar[Status]
    INVALID_TORQUE_CONSTANT: typing.ClassVar[Status]
    INVALID_TORQUE_LIMIT: typing.ClassVar[Status]
    NON_FINITE_DRIVE_SIGNAL: typing.ClassVar[Status]
    NON_FINITE_MEASUREMENT: typing.ClassVar[Status]
    NON_FINITE_SAMPLE: typing.ClassVar[Status]
    NON_INCREASING_TIME: typing.ClassVar[Status]
    NOT_CONFIGURED: typing.ClassVar[Status]
    NOT_REACHED: typing.ClassVar[Status]
    OK: typing.ClassVar[Status]
    OUTLIER_REJECTED: typing.ClassVar[Status]
    TOO_FEW_SAMPLES: typing.ClassVar[Status]
    __members__: typing.ClassVar[dict[str, Status]]
    @typing.overload
    def __eq__(self, other: Status) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: Status) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class CommandKind:
    """
    Members:
    
      DRIVE
    
      BRAKE
    
      SPEED_REFERENCE
    
      TORQUE_REFERENCE
    
      HOLD
    """
    BRAKE: typing.ClassVar[CommandKind]
    DRIVE: typing.ClassVar[CommandKind]
    HOLD: typing.ClassVar[CommandKind]
    SPEED_REFERENCE: typing.ClassVar[CommandKind]
    TORQUE_REFERENCE: typing.ClassVar[CommandKind]
    __members__: typing.ClassVar[dict[str, CommandKind]]
    @typing.overload
    def __eq__(self, other: CommandKind) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: CommandKind) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class StopPhase:
    """
    Members:
    
      DRIVING
    
      STOP_SCHEDULED
    
      BRAKING
    
      STOPPED
    
      FAULT
    """
    BRAKING: typing.ClassVar[StopPhase]
    DRIVING: typing.ClassVar[StopPhase]
    FAULT: typing.ClassVar[StopPhase]
    STOPPED: typing.ClassVar[StopPhase]
    STOP_SCHEDULED: typing.ClassVar[StopPhase]
    __members__: typing.ClassVar[dict[str, StopPhase]]
    @typing.overload
    def __eq__(self, other: StopPhase) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: StopPhase) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class Estimate:
    """
    Shaft state estimate at one sample (SI units)
    """
    def __init__(self, time: typing.SupportsFloat | typing.SupportsIndex = 0.0, angle: typing.SupportsFloat | typing.SupportsIndex = 0.0, speed: typing.SupportsFloat | typing.SupportsIndex = 0.0, acceleration: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> None:
        ...
    @property
    def acceleration(self) -> float:
        """
        ε [rad/s²]
        """
    @acceleration.setter
    def acceleration(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def angle(self) -> float:
        """
        θ [rad]
        """
    @angle.setter
    def angle(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def speed(self) -> float:
        """
        ω [rad/s]
        """
    @speed.setter
    def speed(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def time(self) -> float:
        """
        t [s]
        """
    @time.setter
    def time(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class Command:
    """
    A controller's output for one sample
    """
    def __init__(self, kind: CommandKind = CommandKind.DRIVE, fire_time: typing.SupportsFloat | typing.SupportsIndex = 0.0, speed_reference: typing.SupportsFloat | typing.SupportsIndex = 0.0, torque_reference: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> None:
        ...
    @property
    def fire_time(self) -> float:
        """
        brake command instant [s]
        """
    @property
    def kind(self) -> CommandKind:
        ...
    @property
    def predicted_overshoot(self) -> float:
        """
        [rad]
        """
    @property
    def predicted_stop_angle(self) -> float:
        """
        [rad]
        """
    @property
    def speed_reference(self) -> float:
        """
        [rad/s]
        """
    @property
    def status(self) -> Status:
        ...
    @property
    def torque_reference(self) -> float:
        """
        [N·m]
        """
class PredictiveStopParams:
    """
    controller's belief of the drive (SI units)
    """
    use_acceleration: bool
    def __init__(self) -> None:
        ...
    @property
    def brake_lag(self) -> float:
        """
        τ_b [s]
        """
    @brake_lag.setter
    def brake_lag(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def brake_torque(self) -> float:
        """
        T_b [N·m]
        """
    @brake_torque.setter
    def brake_torque(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def coulomb_torque(self) -> float:
        """
        T_c [N·m]
        """
    @coulomb_torque.setter
    def coulomb_torque(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def creep_deceleration(self) -> float:
        """
        a_c, rate of the creep reference's drop [rad/s²]
        """
    @creep_deceleration.setter
    def creep_deceleration(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def creep_settle_time(self) -> float:
        """
        T_settle, creep kept before the command [s]
        """
    @creep_settle_time.setter
    def creep_settle_time(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def creep_speed(self) -> float:
        """
        ω_c, creep approach: the speed reference drops to it before the command [rad/s]; 0 = none
        """
    @creep_speed.setter
    def creep_speed(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def dead_time(self) -> float:
        """
        τ_d [s]
        """
    @dead_time.setter
    def dead_time(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def fire_time_filter(self) -> float:
        """
        T_f, time constant of the averaged command instant [s]; 0 = off
        """
    @fire_time_filter.setter
    def fire_time_filter(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def inertia(self) -> float:
        """
        J [kg·m²]
        """
    @inertia.setter
    def inertia(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def load_torque(self) -> float:
        """
        T_L [N·m]
        """
    @load_torque.setter
    def load_torque(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def rest_compliance(self) -> float:
        """
        C, spring-back at rest per braking torque [rad/(N·m)]; 0 = none
        """
    @rest_compliance.setter
    def rest_compliance(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def rest_speed(self) -> float:
        """
        [rad/s]
        """
    @rest_speed.setter
    def rest_speed(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def sample_period(self) -> float:
        """
        Ts [s]
        """
    @sample_period.setter
    def sample_period(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def target(self) -> float:
        """
        θ_ref [rad]
        """
    @target.setter
    def target(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def viscous_coefficient(self) -> float:
        """
        B [N·m·s/rad]
        """
    @viscous_coefficient.setter
    def viscous_coefficient(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class PredictiveStop:
    """
    predictive stop, eq. 12–16
    """
    def __init__(self, params: PredictiveStopParams) -> None:
        ...
    def configure(self, params: PredictiveStopParams) -> None:
        ...
    def reach(self, speed: typing.SupportsFloat | typing.SupportsIndex, acceleration: typing.SupportsFloat | typing.SupportsIndex) -> float:
        """
        signed travel from command to rest [rad]
        """
    def reset(self) -> None:
        ...
    def set_target(self, target: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    def step(self, estimate: Estimate) -> Command:
        ...
    def step_many(self, time: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], angle: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], speed: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], acceleration: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> tuple[numpy.typing.NDArray[numpy.int32], numpy.typing.NDArray[numpy.float64]]:
        """
        step over arrays of samples → (CommandKind codes, fire times [s])
        """
    @property
    def creep_settled(self) -> bool:
        """
        the brake command came from the settled creep
        """
    @property
    def fault_reason(self) -> Status:
        ...
    @property
    def phase(self) -> StopPhase:
        ...
class ReactiveStopParams:
    def __init__(self) -> None:
        ...
    @property
    def rest_speed(self) -> float:
        """
        [rad/s]
        """
    @rest_speed.setter
    def rest_speed(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def target(self) -> float:
        """
        θ_ref [rad]
        """
    @target.setter
    def target(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class ReactiveStop:
    """
    reactive stop (paper Fig. 1)
    """
    def __init__(self, params: ReactiveStopParams) -> None:
        ...
    def configure(self, params: ReactiveStopParams) -> None:
        ...
    def reset(self) -> None:
        ...
    def step(self, estimate: Estimate) -> Command:
        ...
    def step_many(self, time: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], angle: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], speed: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], acceleration: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> tuple[numpy.typing.NDArray[numpy.int32], numpy.typing.NDArray[numpy.float64]]:
        """
        step over arrays of samples → (CommandKind codes, fire times [s])
        """
    @property
    def fault_reason(self) -> Status:
        ...
    @property
    def phase(self) -> StopPhase:
        ...
class RampStopParams:
    """
    ramp-to-target stop (paper Fig. 2–3)
    """
    def __init__(self) -> None:
        ...
    @property
    def deceleration(self) -> float:
        """
        a_r [rad/s²]
        """
    @deceleration.setter
    def deceleration(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def final_band(self) -> float:
        """
        linear final approach [rad]
        """
    @final_band.setter
    def final_band(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def hold_band(self) -> float:
        """
        [rad]
        """
    @hold_band.setter
    def hold_band(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def inertia(self) -> float:
        """
        J for the feed-forward [kg·m²]
        """
    @inertia.setter
    def inertia(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def rest_speed(self) -> float:
        """
        [rad/s]
        """
    @rest_speed.setter
    def rest_speed(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def sample_period(self) -> float:
        """
        Ts [s]
        """
    @sample_period.setter
    def sample_period(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def target(self) -> float:
        """
        θ_ref [rad]
        """
    @target.setter
    def target(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class RampStop:
    """
    ramp-to-target stop, re-planned every sample
    """
    def __init__(self, params: RampStopParams) -> None:
        ...
    def configure(self, params: RampStopParams) -> None:
        ...
    def reset(self) -> None:
        ...
    def step(self, estimate: Estimate) -> Command:
        ...
    def step_many(self, time: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], angle: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], speed: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], acceleration: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> tuple[numpy.typing.NDArray[numpy.int32], numpy.typing.NDArray[numpy.float64]]:
        """
        step over arrays of samples → (CommandKind codes, fire times [s])
        """
    @property
    def fault_reason(self) -> Status:
        ...
    @property
    def phase(self) -> StopPhase:
        ...
    @property
    def ramp_start_speed(self) -> float:
        ...
class BlendLandingParams:
    """
    closed-loop landing of predictive mode blend
    """
    def __init__(self) -> None:
        ...
    @property
    def angle_std(self) -> float:
        """
        σ of the angle estimate the landing reads [rad]
        """
    @angle_std.setter
    def angle_std(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def brake_lag(self) -> float:
        """
        τ_b of the model [s]
        """
    @brake_lag.setter
    def brake_lag(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def brake_torque(self) -> float:
        """
        T_b of the model [N·m]
        """
    @brake_torque.setter
    def brake_torque(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def coulomb_torque(self) -> float:
        """
        T_c of the model [N·m]
        """
    @coulomb_torque.setter
    def coulomb_torque(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def disturbance_std(self) -> float:
        """
        σ of d̂ after its low-pass [rad/s²]
        """
    @disturbance_std.setter
    def disturbance_std(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def engage_z(self) -> float:
        """
        miss / its σ that refutes the stop's band and engages the trim [1]
        """
    @engage_z.setter
    def engage_z(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def filter_time(self) -> float:
        """
        low-pass time constant of the disturbance d̂ in the trim; 0 = none [s]
        """
    @filter_time.setter
    def filter_time(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def final_band(self) -> float:
        """
        remaining distance below which the required deceleration is held [rad]
        """
    @final_band.setter
    def final_band(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def inertia(self) -> float:
        """
        J of the model [kg·m²]
        """
    @inertia.setter
    def inertia(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def rest_speed(self) -> float:
        """
        the landing ends at or below it [rad/s]
        """
    @rest_speed.setter
    def rest_speed(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def sample_period(self) -> float:
        """
        Ts of the landing's samples [s]
        """
    @sample_period.setter
    def sample_period(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def speed_std(self) -> float:
        """
        σ of the speed estimate [rad/s]
        """
    @speed_std.setter
    def speed_std(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def taper_speed(self) -> float:
        """
        the trim fades out below this speed towards the target [rad/s]
        """
    @taper_speed.setter
    def taper_speed(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def target(self) -> float:
        """
        θ_ref [rad]
        """
    @target.setter
    def target(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def torque_limit(self) -> float:
        """
        |T_m| the motor may apply [N·m]
        """
    @torque_limit.setter
    def torque_limit(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class BlendLanding:
    """
    the motor's trim of a brake stop onto the target
    """
    def __init__(self, params: BlendLandingParams) -> None:
        ...
    def brake_torque_at(self, time: typing.SupportsFloat | typing.SupportsIndex) -> float:
        """
        the model's lagged brake torque against the motion while landing [N·m]
        """
    def configure(self, params: BlendLandingParams) -> None:
        ...
    def reset(self) -> None:
        ...
    def set_target(self, target: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    def start(self, actuation_time: typing.SupportsFloat | typing.SupportsIndex, direction: typing.SupportsFloat | typing.SupportsIndex, brake_landing_std: typing.SupportsFloat | typing.SupportsIndex = ...) -> None:
        """
        the brake acts from actuation_time [s]; the move goes in direction (±1); brake_landing_std: the σ of the brake alone's landing error the stop predicted [rad] (inf: unknown, the trim engages at once)
        """
    def step(self, estimate: Estimate, disturbance: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> Command:
        """
        TORQUE_REFERENCE while landing, HOLD at rest, BRAKE until the trim engages and when idle or faulted; disturbance: the acceleration along +θ the model does not explain [rad/s²]
        """
    @property
    def at_rest(self) -> bool:
        ...
    @property
    def engaged(self) -> bool:
        """
        the trim has engaged in this landing
        """
    @property
    def fault_reason(self) -> Status:
        ...
    @property
    def faulted(self) -> bool:
        ...
    @property
    def landing(self) -> bool:
        ...
    @property
    def required_deceleration(self) -> float:
        """
        a_req of the last sample [rad/s²]
        """
    @property
    def torque(self) -> float:
        """
        T_m of the last sample [N·m]
        """
class PidParams:
    def __init__(self) -> None:
        ...
    @property
    def deadband(self) -> float:
        """
        δ, position error the P and I terms ignore [rad]
        """
    @deadband.setter
    def deadband(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def derivative_filter_time(self) -> float:
        """
        [s]
        """
    @derivative_filter_time.setter
    def derivative_filter_time(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def kd(self) -> float:
        """
        [1]
        """
    @kd.setter
    def kd(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def ki(self) -> float:
        """
        [1/s²]
        """
    @ki.setter
    def ki(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def kp(self) -> float:
        """
        [1/s]
        """
    @kp.setter
    def kp(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def output_limit(self) -> float:
        """
        [rad/s]
        """
    @output_limit.setter
    def output_limit(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def sample_period(self) -> float:
        """
        [s]
        """
    @sample_period.setter
    def sample_period(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def target(self) -> float:
        """
        θ_ref [rad]
        """
    @target.setter
    def target(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class Pid:
    """
    position PID → speed reference
    """
    def __init__(self, params: PidParams) -> None:
        ...
    def configure(self, params: PidParams) -> None:
        ...
    def reset(self) -> None:
        ...
    def set_target(self, target: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    def step(self, estimate: Estimate) -> Command:
        ...
    def step_many(self, time: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], angle: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], speed: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], acceleration: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> tuple[numpy.typing.NDArray[numpy.int32], numpy.typing.NDArray[numpy.float64]]:
        """
        step over arrays of samples → (CommandKind codes, fire times [s])
        """
    @property
    def integral(self) -> float:
        ...
class TrackingObserverParams:
    """
    type-II tracking observer (kp = 2·bw, ki = bw²) with acceleration feed-forward
    """
    def __init__(self) -> None:
        ...
    @property
    def acceleration_filter_time(self) -> float:
        """
        [s]; needs (tf + Ts)·bw >= 2
        """
    @acceleration_filter_time.setter
    def acceleration_filter_time(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def bandwidth(self) -> float:
        """
        bw [rad/s]
        """
    @bandwidth.setter
    def bandwidth(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def latency(self) -> float:
        """
        measurement age [s]
        """
    @latency.setter
    def latency(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_consecutive_outliers(self) -> int:
        ...
    @max_consecutive_outliers.setter
    def max_consecutive_outliers(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def outlier_gate(self) -> float:
        """
        [rad], 0 = off
        """
    @outlier_gate.setter
    def outlier_gate(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def sample_period(self) -> float:
        """
        Ts [s]
        """
    @sample_period.setter
    def sample_period(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class TrackingObserver:
    def __init__(self, params: TrackingObserverParams) -> None:
        ...
    def estimate(self) -> Estimate:
        ...
    def reset(self, speed: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> None:
        ...
    def update(self, time: typing.SupportsFloat | typing.SupportsIndex, measured_angle: typing.SupportsFloat | typing.SupportsIndex) -> Status:
        ...
    def update_many(self, time: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], measured_angle: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> tuple[numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.float64]]:
        """
        update over arrays → (angle, speed, acceleration) estimates
        """
    @property
    def consecutive_outliers(self) -> int:
        ...
    @property
    def faulted(self) -> bool:
        ...
class KalmanObserverParams:
    """
    Kalman filter on (θ, ω, α), white-jerk model
    """
    def __init__(self) -> None:
        ...
    @property
    def initial_acceleration_std(self) -> float:
        """
        [rad/s²]
        """
    @initial_acceleration_std.setter
    def initial_acceleration_std(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def initial_speed_std(self) -> float:
        """
        [rad/s]
        """
    @initial_speed_std.setter
    def initial_speed_std(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def latency(self) -> float:
        """
        measurement age [s]
        """
    @latency.setter
    def latency(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_consecutive_outliers(self) -> int:
        ...
    @max_consecutive_outliers.setter
    def max_consecutive_outliers(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def measurement_noise(self) -> float:
        """
        r, angle variance [rad²]
        """
    @measurement_noise.setter
    def measurement_noise(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def outlier_gate(self) -> float:
        """
        normalized innovation [σ], 0 = off
        """
    @outlier_gate.setter
    def outlier_gate(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def process_noise(self) -> float:
        """
        q, jerk spectral density [rad²/s⁵]
        """
    @process_noise.setter
    def process_noise(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class KalmanObserver:
    def __init__(self, params: KalmanObserverParams) -> None:
        ...
    def estimate(self) -> Estimate:
        ...
    def reset(self, speed: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> None:
        ...
    def update(self, time: typing.SupportsFloat | typing.SupportsIndex, measured_angle: typing.SupportsFloat | typing.SupportsIndex) -> Status:
        ...
    def update_many(self, time: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], measured_angle: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> tuple[numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.float64]]:
        """
        update over arrays → (angle, speed, acceleration) estimates
        """
    @property
    def consecutive_outliers(self) -> int:
        ...
    @property
    def covariance(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        3×3 covariance of (θ, ω, α)
        """
    @property
    def faulted(self) -> bool:
        ...
class MagnetCalibration:
    """
    sensor model the decoder inverts (eq. 11 + ellipse)
    """
    def __init__(self) -> None:
        ...
    @property
    def amplitude(self) -> float:
        """
        x amplitude (B0), units of bx
        """
    @amplitude.setter
    def amplitude(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def angle_offset(self) -> float:
        """
        [rad]
        """
    @angle_offset.setter
    def angle_offset(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def gain_ratio(self) -> float:
        """
        y amplitude / x amplitude
        """
    @gain_ratio.setter
    def gain_ratio(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def harmonic_cos(self) -> typing.Annotated[list[float], "FixedSize(8)"]:
        """
        a_k, k = 1..8 [rad]
        """
    @harmonic_cos.setter
    def harmonic_cos(self, arg0: typing.Annotated[collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], "FixedSize(8)"]) -> None:
        ...
    @property
    def harmonic_sin(self) -> typing.Annotated[list[float], "FixedSize(8)"]:
        """
        b_k, k = 1..8 [rad]
        """
    @harmonic_sin.setter
    def harmonic_sin(self, arg0: typing.Annotated[collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], "FixedSize(8)"]) -> None:
        ...
    @property
    def offset_x(self) -> float:
        """
        units of bx
        """
    @offset_x.setter
    def offset_x(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def offset_y(self) -> float:
        """
        units of by
        """
    @offset_y.setter
    def offset_y(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def phase(self) -> float:
        """
        non-orthogonality [rad]
        """
    @phase.setter
    def phase(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class DecoderFlag:
    """
    health bits of a reading
    
    Members:
    
      FIELD_LOW
    
      FIELD_HIGH
    
      NON_FINITE
    
      OUT_OF_RANGE
    
      NOT_CONFIGURED
    """
    FIELD_HIGH: typing.ClassVar[DecoderFlag]
    FIELD_LOW: typing.ClassVar[DecoderFlag]
    NON_FINITE: typing.ClassVar[DecoderFlag]
    NOT_CONFIGURED: typing.ClassVar[DecoderFlag]
    OUT_OF_RANGE: typing.ClassVar[DecoderFlag]
    __members__: typing.ClassVar[dict[str, DecoderFlag]]
    @typing.overload
    def __eq__(self, other: DecoderFlag) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    @typing.overload
    def __ge__(self, other: DecoderFlag) -> bool:
        ...
    @typing.overload
    def __ge__(self, other: typing.Any) -> None:
        ...
    def __getstate__(self) -> int:
        ...
    @typing.overload
    def __gt__(self, other: DecoderFlag) -> bool:
        ...
    @typing.overload
    def __gt__(self, other: typing.Any) -> None:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __le__(self, other: DecoderFlag) -> bool:
        ...
    @typing.overload
    def __le__(self, other: typing.Any) -> None:
        ...
    @typing.overload
    def __lt__(self, other: DecoderFlag) -> bool:
        ...
    @typing.overload
    def __lt__(self, other: typing.Any) -> None:
        ...
    @typing.overload
    def __ne__(self, other: DecoderFlag) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class DecoderMode:
    """
    Members:
    
      TWO_CHANNEL
    
      SINGLE_CHANNEL
    """
    SINGLE_CHANNEL: typing.ClassVar[DecoderMode]
    TWO_CHANNEL: typing.ClassVar[DecoderMode]
    __members__: typing.ClassVar[dict[str, DecoderMode]]
    @typing.overload
    def __eq__(self, other: DecoderMode) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: DecoderMode) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class MagnetDecoderParams:
    calibration: MagnetCalibration
    mode: DecoderMode
    def __init__(self) -> None:
        ...
    @property
    def field_high(self) -> float:
        """
        fraction of amplitude
        """
    @field_high.setter
    def field_high(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def field_low(self) -> float:
        """
        fraction of amplitude
        """
    @field_low.setter
    def field_low(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def single_channel_phase(self) -> float:
        """
        φ of eq. 11 [rad]
        """
    @single_channel_phase.setter
    def single_channel_phase(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def single_channel_range(self) -> float:
        """
        usable |θ + φ| [rad]
        """
    @single_channel_range.setter
    def single_channel_range(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class MagnetReading:
    def has(self, flag: DecoderFlag) -> bool:
        ...
    @property
    def angle(self) -> float:
        """
        θ unwrapped [rad]
        """
    @property
    def field(self) -> float:
        """
        corrected |B|
        """
    @property
    def flags(self) -> int:
        """
        DecoderFlag bits
        """
    @property
    def ok(self) -> bool:
        ...
class MagnetDecoder:
    """
    field → unwrapped angle with health flags (eq. 11)
    """
    def __init__(self, params: MagnetDecoderParams) -> None:
        ...
    def decode(self, bx: typing.SupportsFloat | typing.SupportsIndex, by: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> MagnetReading:
        ...
    def decode_many(self, bx: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], by: typing.Annotated[numpy.typing.ArrayLike, numpy.float64] | None = None) -> tuple[numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.uint32]]:
        """
        decode arrays → (unwrapped angle [rad], DecoderFlag bits)
        """
    def reset(self) -> None:
        ...
    @property
    def turns(self) -> int:
        ...
class CalibrationFit:
    @property
    def calibration(self) -> MagnetCalibration:
        ...
    @property
    def residual_peak(self) -> float:
        """
        [rad]
        """
    @property
    def residual_rms(self) -> float:
        """
        [rad]
        """
    @property
    def status(self) -> Status:
        ...
class DriveModelParams:
    """
    the controller's belief of the drive's speed loop and motor (SI units)
    """
    def __init__(self) -> None:
        ...
    @property
    def back_emf(self) -> float:
        """
        K_e [V·s/rad]
        """
    @back_emf.setter
    def back_emf(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def coulomb_torque(self) -> float:
        """
        T_c [N·m]
        """
    @coulomb_torque.setter
    def coulomb_torque(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def cruise_speed(self) -> float:
        """
        signed cruise speed [rad/s]
        """
    @cruise_speed.setter
    def cruise_speed(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def inductance(self) -> float:
        """
        L [H]
        """
    @inductance.setter
    def inductance(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def inertia(self) -> float:
        """
        J [kg·m²]
        """
    @inertia.setter
    def inertia(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def load_torque(self) -> float:
        """
        T_L along +θ [N·m]
        """
    @load_torque.setter
    def load_torque(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def resistance(self) -> float:
        """
        R [Ω]
        """
    @resistance.setter
    def resistance(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def sample_period(self) -> float:
        """
        Ts [s]
        """
    @sample_period.setter
    def sample_period(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def speed_ki(self) -> float:
        """
        PI integral gain [V/rad]
        """
    @speed_ki.setter
    def speed_ki(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def speed_kp(self) -> float:
        """
        PI proportional gain [V·s/rad]
        """
    @speed_kp.setter
    def speed_kp(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def start_acceleration(self) -> float:
        """
        ramp limit [rad/s²]
        """
    @start_acceleration.setter
    def start_acceleration(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def supply_voltage(self) -> float:
        """
        ±V_s [V]
        """
    @supply_voltage.setter
    def supply_voltage(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def torque_constant(self) -> float:
        """
        K_t [N·m/A]
        """
    @torque_constant.setter
    def torque_constant(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def viscous_coefficient(self) -> float:
        """
        B [N·m·s/rad]
        """
    @viscous_coefficient.setter
    def viscous_coefficient(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class CurrentObserverParams:
    """
    observer on (θ, ω, d) driven by the measured motor current (SI units)
    """
    def __init__(self) -> None:
        ...
    @property
    def back_emf(self) -> float:
        """
        K_e of the voltage model [V·s/rad]
        """
    @back_emf.setter
    def back_emf(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def bandwidth(self) -> float:
        """
        angle/speed error poles at e^(−bw·Ts) (and d's, unless disturbance_bandwidth) [rad/s]
        """
    @bandwidth.setter
    def bandwidth(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def coulomb_torque(self) -> float:
        """
        T_c [N·m]
        """
    @coulomb_torque.setter
    def coulomb_torque(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def cruise_bandwidth(self) -> float:
        """
        bandwidth the pole narrows to while the shaft keeps moving [rad/s]; 0 = off
        """
    @cruise_bandwidth.setter
    def cruise_bandwidth(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def current_correction_bandwidth(self) -> float:
        """
        the measured current corrects the voltage model's through a filter at this [rad/s]; 0 = the measured current alone
        """
    @current_correction_bandwidth.setter
    def current_correction_bandwidth(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def disturbance_bandwidth(self) -> float:
        """
        the disturbance state's own error pole at e^(−bw_d·Ts) [rad/s]; 0 = bandwidth
        """
    @disturbance_bandwidth.setter
    def disturbance_bandwidth(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def disturbance_gate(self) -> float:
        """
        σ of the innovations' mean beyond which the d pole widens towards bandwidth; 0 = off
        """
    @disturbance_gate.setter
    def disturbance_gate(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def disturbance_hold_speed(self) -> float:
        """
        |ω̂| below which, once the shaft has broken away, d̂ is held [rad/s]; 0 = never
        """
    @disturbance_hold_speed.setter
    def disturbance_hold_speed(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def disturbance_hold_time(self) -> float:
        """
        time from the breakaway during which d̂ is held as well [s]; 0 = by speed alone
        """
    @disturbance_hold_time.setter
    def disturbance_hold_time(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def electrical_time_constant(self) -> float:
        """
        τ_e = L/R [s]; 0 = quasi-static current
        """
    @electrical_time_constant.setter
    def electrical_time_constant(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def inertia(self) -> float:
        """
        J [kg·m²]
        """
    @inertia.setter
    def inertia(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def latency(self) -> float:
        """
        measurement age [s]
        """
    @latency.setter
    def latency(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def load_torque(self) -> float:
        """
        T_L along +θ [N·m]
        """
    @load_torque.setter
    def load_torque(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_consecutive_outliers(self) -> int:
        ...
    @max_consecutive_outliers.setter
    def max_consecutive_outliers(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def narrowing_time(self) -> float:
        """
        time constant of that narrowing, from the start of the motion [s]
        """
    @narrowing_time.setter
    def narrowing_time(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def outlier_gate(self) -> float:
        """
        |innovation| gate [rad], 0 = off
        """
    @outlier_gate.setter
    def outlier_gate(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def resistance(self) -> float:
        """
        R of the voltage model [Ω]
        """
    @resistance.setter
    def resistance(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def sample_period(self) -> float:
        """
        Ts [s]
        """
    @sample_period.setter
    def sample_period(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def static_torque(self) -> float:
        """
        T_s, breakaway torque of the Stribeck curve [N·m]; 0 = Coulomb only
        """
    @static_torque.setter
    def static_torque(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def stick_speed(self) -> float:
        """
        |ω̂| below which it may stick [rad/s]
        """
    @stick_speed.setter
    def stick_speed(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def stribeck_speed(self) -> float:
        """
        ω_s of the Stribeck curve [rad/s]
        """
    @stribeck_speed.setter
    def stribeck_speed(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def torque_constant(self) -> float:
        """
        K_t [N·m/A]
        """
    @torque_constant.setter
    def torque_constant(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def viscous_coefficient(self) -> float:
        """
        B [N·m·s/rad]
        """
    @viscous_coefficient.setter
    def viscous_coefficient(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class CurrentObserver:
    def __init__(self, params: CurrentObserverParams) -> None:
        ...
    def estimate(self) -> Estimate:
        ...
    def reset(self) -> None:
        ...
    def update(self, time: typing.SupportsFloat | typing.SupportsIndex, measured_angle: typing.SupportsFloat | typing.SupportsIndex, measured_current: typing.SupportsFloat | typing.SupportsIndex, applied_voltage: typing.SupportsFloat | typing.SupportsIndex = ...) -> Status:
        """
        one sample; applied_voltage: the drive's voltage since the last sample [V], NaN = none
        """
    @property
    def current(self) -> float:
        """
        î, the current the observer used [A]
        """
    @property
    def current_bias(self) -> float:
        """
        b̂, the measured current's excess over the voltage model [A]
        """
    @property
    def disturbance(self) -> float:
        """
        d̂ [rad/s²]
        """
    @property
    def faulted(self) -> bool:
        ...
class DriveSignals:
    """
    what the drive knows at a sample, before its update (SI units)
    """
    @typing.overload
    def __init__(self) -> None:
        ...
    @typing.overload
    def __init__(self, speed_reference: typing.SupportsFloat | typing.SupportsIndex, integral: typing.SupportsFloat | typing.SupportsIndex = 0.0, current: typing.SupportsFloat | typing.SupportsIndex = 0.0, disturbance: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> None:
        ...
    @property
    def current(self) -> float:
        """
        measured motor current at this sample [A]
        """
    @current.setter
    def current(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def disturbance(self) -> float:
        """
        unexplained acceleration, e.g. the current observer's d̂ [rad/s²]
        """
    @disturbance.setter
    def disturbance(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def integral(self) -> float:
        """
        PI integrator of the speed loop [V]
        """
    @integral.setter
    def integral(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def speed_reference(self) -> float:
        """
        ramped speed reference of the drive's last update [rad/s]
        """
    @speed_reference.setter
    def speed_reference(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class DriveAwareStopParams:
    """
    drive-aware stop: the braking belief and the drive's loop through the dead time
    """
    def __init__(self) -> None:
        ...
    @property
    def average_delay(self) -> float:
        """
        T_a: the command instant's average starts T_a after the first prediction [s]
        """
    @average_delay.setter
    def average_delay(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def drive(self) -> DriveModelParams:
        """
        DriveModelParams: motor, supply, PI gains, cruise speed, ramp (mechanics and Ts from stop)
        """
    @drive.setter
    def drive(self, arg0: DriveModelParams) -> None:
        ...
    @property
    def horizon(self) -> float:
        """
        look-ahead beyond the next sample for the averaged command instant [s]
        """
    @horizon.setter
    def horizon(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def stop(self) -> PredictiveStopParams:
        """
        PredictiveStopParams: target, J, T_b, T_c, B, T_L, τ_d, τ_b, Ts, rest speed, fire_time_filter (use_acceleration unused)
        """
    @stop.setter
    def stop(self, arg0: PredictiveStopParams) -> None:
        ...
class DriveAwareStop:
    """
    predictive stop that predicts the drive's own loop through the dead time (eq. 12–16)
    """
    def __init__(self, params: DriveAwareStopParams) -> None:
        ...
    def configure(self, params: DriveAwareStopParams) -> None:
        ...
    def reset(self) -> None:
        ...
    def set_target(self, target: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    def step(self, estimate: Estimate, drive: DriveSignals) -> Command:
        ...
    @property
    def creep_settled(self) -> bool:
        """
        the brake command came from the settled creep
        """
    @property
    def fault_reason(self) -> Status:
        ...
    @property
    def onset_kick(self) -> float:
        """
        the onset's kick of the current's decay [rad]; NaN before
        """
    @property
    def onset_speed(self) -> float:
        """
        predicted speed at the stop's onset, fire time + τ_d [rad/s]; NaN before
        """
    @property
    def params(self) -> DriveAwareStopParams:
        ...
    @property
    def phase(self) -> StopPhase:
        ...
class BrakingScatter:
    """
    the brake's stop-to-stop spread (1σ) for one direction
    """
    def __init__(self, dead_time_std: typing.SupportsFloat | typing.SupportsIndex = 0.0, deceleration_rel_std: typing.SupportsFloat | typing.SupportsIndex = 0.0, stops: typing.SupportsInt | typing.SupportsIndex = 0) -> None:
        ...
    @property
    def dead_time_std(self) -> float:
        """
        of the delay τ_d + (a_b/a)·τ_b [s]
        """
    @dead_time_std.setter
    def dead_time_std(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def deceleration_rel_std(self) -> float:
        """
        of a, relative [1]
        """
    @deceleration_rel_std.setter
    def deceleration_rel_std(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def stops(self) -> int:
        """
        stops that entered the estimate
        """
    @stops.setter
    def stops(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
class BrakingModel:
    """
    braking deceleration, dead time and brake lag (SI units)
    """
    def __init__(self, deceleration: typing.SupportsFloat | typing.SupportsIndex = 44.0, dead_time: typing.SupportsFloat | typing.SupportsIndex = 0.02, brake_lag: typing.SupportsFloat | typing.SupportsIndex = 0.005) -> None:
        ...
    def __repr__(self) -> str:
        ...
    @property
    def brake_lag(self) -> float:
        """
        τ_b [s]
        """
    @brake_lag.setter
    def brake_lag(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def dead_time(self) -> float:
        """
        τ_d [s]
        """
    @dead_time.setter
    def dead_time(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def deceleration(self) -> float:
        """
        a = (T_b + T_c ± T_L)/J [rad/s²]
        """
    @deceleration.setter
    def deceleration(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class BrakingLearnerParams:
    """
    settings of the braking learner (SI units)
    """
    prior: BrakingModel
    def __init__(self) -> None:
        ...
    @property
    def angle_noise_std(self) -> float:
        """
        [rad]
        """
    @angle_noise_std.setter
    def angle_noise_std(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def angle_prior_std(self) -> float:
        """
        [rad]
        """
    @angle_prior_std.setter
    def angle_prior_std(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def brake_share(self) -> float:
        """
        a_b/a [1]
        """
    @brake_share.setter
    def brake_share(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def drift_std(self) -> BrakingModel:
        """
        random-walk σ added before each stop
        """
    @drift_std.setter
    def drift_std(self, arg0: BrakingModel) -> None:
        ...
    @property
    def iterations(self) -> int:
        ...
    @iterations.setter
    def iterations(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def lower(self) -> BrakingModel:
        """
        plausibility band min
        """
    @lower.setter
    def lower(self, arg0: BrakingModel) -> None:
        ...
    @property
    def min_samples(self) -> int:
        ...
    @min_samples.setter
    def min_samples(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def prior_std(self) -> BrakingModel:
        """
        σ of the prior; the uncertainty ceiling
        """
    @prior_std.setter
    def prior_std(self, arg0: BrakingModel) -> None:
        ...
    @property
    def rest_angle_std(self) -> float:
        """
        [rad] (0: rest angle unused)
        """
    @rest_angle_std.setter
    def rest_angle_std(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def robust_threshold(self) -> float:
        """
        Huber threshold [σ]
        """
    @robust_threshold.setter
    def robust_threshold(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def scatter_memory(self) -> float:
        """
        memory of the learned spread [stops]
        """
    @scatter_memory.setter
    def scatter_memory(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def scatter_prior(self) -> ...:
        """
        the brake's stop-to-stop spread believed before the first stop (stops: its weight)
        """
    @scatter_prior.setter
    def scatter_prior(self, arg0: ...) -> None:
        ...
    @property
    def settle_prior_std(self) -> float:
        """
        σ of the spring-back once at rest; 0 = none fitted [rad]
        """
    @settle_prior_std.setter
    def settle_prior_std(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def speed_prior_std(self) -> float:
        """
        [rad/s]
        """
    @speed_prior_std.setter
    def speed_prior_std(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def trend_drift_std(self) -> float:
        """
        random walk of the trend per stop [rad/s² per stop]
        """
    @trend_drift_std.setter
    def trend_drift_std(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def trend_prior_std(self) -> float:
        """
        σ of the trend of a before the first stop (0: no trend) [rad/s² per stop]
        """
    @trend_prior_std.setter
    def trend_prior_std(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def upper(self) -> BrakingModel:
        """
        plausibility band max
        """
    @upper.setter
    def upper(self, arg0: BrakingModel) -> None:
        ...
    @property
    def viscous_rate(self) -> float:
        """
        b = B/J of a + b·ω, modeled by the fit [1/s]
        """
    @viscous_rate.setter
    def viscous_rate(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class BrakingFit:
    """
    what the last stop told the learner
    """
    @property
    def alone_std(self) -> BrakingModel:
        """
        σ from this stop alone
        """
    @property
    def command_angle(self) -> float:
        """
        [rad]
        """
    @property
    def command_speed(self) -> float:
        """
        [rad/s]
        """
    @property
    def deceleration_z(self) -> float:
        """
        the stop's deceleration against the belief [σ]
        """
    @property
    def delay_z(self) -> float:
        """
        the stop's delay against the belief [σ]
        """
    @property
    def dropped(self) -> int:
        ...
    @property
    def faults(self) -> int:
        ...
    @property
    def fitted(self) -> BrakingModel:
        ...
    @property
    def iterations(self) -> int:
        ...
    @property
    def noise_ratio(self) -> float:
        """
        √(χ²/dof) [1]
        """
    @property
    def predicted_rest(self) -> float:
        """
        [rad]
        """
    @property
    def residual_correlation(self) -> float:
        """
        lag-1 autocorrelation ρ of the angle residuals, in [0, 0.9] [1]
        """
    @property
    def residual_rms(self) -> float:
        """
        [rad]
        """
    @property
    def samples(self) -> int:
        ...
    @property
    def settle(self) -> float:
        """
        spring-back fitted once at rest, against the motion [rad]
        """
    @property
    def status(self) -> Status:
        ...
    @property
    def stop_weight(self) -> float:
        """
        Huber weight of the stop in the belief [1]
        """
class BrakingLearner:
    """
    learns deceleration, dead time and brake lag from whole stops (4096 samples)
    """
    def __init__(self, params: BrakingLearnerParams) -> None:
        ...
    def add_sample(self, time: typing.SupportsFloat | typing.SupportsIndex, angle: typing.SupportsFloat | typing.SupportsIndex, flags: typing.SupportsInt | typing.SupportsIndex = 0) -> Status:
        ...
    def add_samples(self, time: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], angle: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> int:
        """
        add_sample over arrays → samples accepted
        """
    def apply(self, params: PredictiveStopParams, direction: typing.SupportsFloat | typing.SupportsIndex) -> PredictiveStopParams:
        ...
    def begin_stop(self, command_time: typing.SupportsFloat | typing.SupportsIndex, angle: typing.SupportsFloat | typing.SupportsIndex, speed: typing.SupportsFloat | typing.SupportsIndex, acceleration: typing.SupportsFloat | typing.SupportsIndex = 0.0, kick: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> Status:
        ...
    @typing.overload
    def carried_model(self) -> BrakingModel:
        """
        the prior plus the learned change where it stands out of its σ (kModelGate)
        """
    @typing.overload
    def carried_model(self, direction: typing.SupportsInt | typing.SupportsIndex) -> BrakingModel:
        ...
    def covariance(self, direction: typing.SupportsInt | typing.SupportsIndex = 0) -> numpy.typing.NDArray[numpy.float64]:
        """
        covariance of (a [rad/s²], τ_d [s], τ_b [s]); direction 0: the last stop's
        """
    def finish_stop(self, rest_angle: typing.SupportsFloat | typing.SupportsIndex) -> Status:
        ...
    def last_fit(self) -> BrakingFit:
        ...
    @typing.overload
    def model(self) -> BrakingModel:
        """
        the last stop's direction
        """
    @typing.overload
    def model(self, direction: typing.SupportsInt | typing.SupportsIndex) -> BrakingModel:
        ...
    def observe_dead_time(self, dead_time: typing.SupportsFloat | typing.SupportsIndex, std: typing.SupportsFloat | typing.SupportsIndex) -> Status:
        """
        a direct measurement of this stop's dead time and its σ [s]
        """
    @typing.overload
    def predicted_model(self) -> BrakingModel:
        """
        the belief for the next stop: carried_model() with the carried trend of a
        """
    @typing.overload
    def predicted_model(self, direction: typing.SupportsInt | typing.SupportsIndex) -> BrakingModel:
        ...
    def prior(self, direction: typing.SupportsInt | typing.SupportsIndex) -> BrakingModel:
        ...
    def reset(self) -> None:
        ...
    def revise_drive_motion(self, acceleration: typing.SupportsFloat | typing.SupportsIndex, kick: typing.SupportsFloat | typing.SupportsIndex) -> Status:
        """
        replace begin_stop's acceleration through the dead time and onset kick [rad/s², rad/s]
        """
    def scatter(self, direction: typing.SupportsInt | typing.SupportsIndex) -> BrakingScatter:
        """
        the brake's learned stop-to-stop spread along direction (+1 / −1)
        """
    def set_brake_share(self, share: typing.SupportsFloat | typing.SupportsIndex) -> Status:
        ...
    def set_command_prior_std(self, angle_std: typing.SupportsFloat | typing.SupportsIndex, speed_std: typing.SupportsFloat | typing.SupportsIndex) -> Status:
        """
        σ of the angle and speed given at the command [rad], [rad/s]
        """
    def set_frozen(self, frozen: bool) -> None:
        ...
    def set_measurement_noise(self, angle_noise_std: typing.SupportsFloat | typing.SupportsIndex, rest_angle_std: typing.SupportsFloat | typing.SupportsIndex) -> Status:
        ...
    def set_prior(self, direction: typing.SupportsInt | typing.SupportsIndex, prior: BrakingModel) -> Status:
        """
        the prior of one direction (its belief restarts from it)
        """
    def set_viscous_rate(self, rate: typing.SupportsFloat | typing.SupportsIndex) -> Status:
        """
        b = B/J the stop's model adds to a as b·ω [1/s]
        """
    @typing.overload
    def std_dev(self) -> BrakingModel:
        ...
    @typing.overload
    def std_dev(self, direction: typing.SupportsInt | typing.SupportsIndex) -> BrakingModel:
        ...
    def stops_in(self, direction: typing.SupportsInt | typing.SupportsIndex) -> int:
        """
        stops that updated the belief of one direction
        """
    @property
    def frozen(self) -> bool:
        ...
    @property
    def stops(self) -> int:
        ...
    @property
    def trend(self) -> float:
        """
        learned trend of a [rad/s² per stop]
        """
    @property
    def trend_std(self) -> float:
        """
        [rad/s² per stop]
        """
class TerminalCorrectionParams:
    def __init__(self) -> None:
        ...
    @property
    def gain(self) -> float:
        """
        [1]
        """
    @gain.setter
    def gain(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_offset(self) -> float:
        """
        [rad]
        """
    @max_offset.setter
    def max_offset(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class TerminalCorrection:
    """
    per-stop aim offset learned from the final error
    """
    def __init__(self, params: TerminalCorrectionParams) -> None:
        ...
    def aimed_target(self, target: typing.SupportsFloat | typing.SupportsIndex) -> float:
        ...
    def reset(self) -> None:
        ...
    def set_frozen(self, frozen: bool) -> None:
        ...
    def update(self, rest_angle: typing.SupportsFloat | typing.SupportsIndex, target: typing.SupportsFloat | typing.SupportsIndex) -> Status:
        ...
    @property
    def last_error(self) -> float:
        """
        [rad]
        """
    @property
    def offset(self) -> float:
        """
        [rad]
        """
    @property
    def stops(self) -> int:
        ...
class DriveIdentifierParams:
    """
    in-move identification of J and T_resist
    """
    def __init__(self) -> None:
        ...
    @property
    def acceleration_noise_std(self) -> float:
        """
        σ of the noise on α̂ [rad/s²] (0: α̂ exact)
        """
    @acceleration_noise_std.setter
    def acceleration_noise_std(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def current_filter_time(self) -> float:
        """
        [s]
        """
    @current_filter_time.setter
    def current_filter_time(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def current_noise_std(self) -> float:
        """
        [A]
        """
    @current_noise_std.setter
    def current_noise_std(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def current_spike_gate(self) -> float:
        """
        [A]
        """
    @current_spike_gate.setter
    def current_spike_gate(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def forgetting(self) -> float:
        """
        λ per sample
        """
    @forgetting.setter
    def forgetting(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def inertia_max(self) -> float:
        """
        [kg·m²]
        """
    @inertia_max.setter
    def inertia_max(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def inertia_min(self) -> float:
        """
        [kg·m²]
        """
    @inertia_min.setter
    def inertia_min(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def inertia_prior(self) -> float:
        """
        [kg·m²]
        """
    @inertia_prior.setter
    def inertia_prior(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def inertia_prior_std(self) -> float:
        """
        [kg·m²]
        """
    @inertia_prior_std.setter
    def inertia_prior_std(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def min_speed(self) -> float:
        """
        [rad/s]
        """
    @min_speed.setter
    def min_speed(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def outlier_gate(self) -> float:
        """
        [σ]
        """
    @outlier_gate.setter
    def outlier_gate(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def resisting_max(self) -> float:
        """
        [N·m]
        """
    @resisting_max.setter
    def resisting_max(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def resisting_min(self) -> float:
        """
        [N·m]
        """
    @resisting_min.setter
    def resisting_min(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def resisting_prior(self) -> float:
        """
        [N·m]
        """
    @resisting_prior.setter
    def resisting_prior(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def resisting_prior_std(self) -> float:
        """
        [N·m]
        """
    @resisting_prior_std.setter
    def resisting_prior_std(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def sample_period(self) -> float:
        """
        [s]
        """
    @sample_period.setter
    def sample_period(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def torque_constant(self) -> float:
        """
        K_t [N·m/A]
        """
    @torque_constant.setter
    def torque_constant(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class DriveIdentifier:
    """
    RLS on K_t·i − T_resist = J·α (eq. 1)
    """
    def __init__(self, params: DriveIdentifierParams) -> None:
        ...
    def apply(self, params: PredictiveStopParams, direction: typing.SupportsFloat | typing.SupportsIndex) -> PredictiveStopParams:
        ...
    def carried_estimate(self) -> tuple[float, float]:
        """
        (J [kg·m²], T_resist [N·m]) that apply() uses: the priors plus the identified change where it stands out of its covariance
        """
    def reset(self) -> None:
        ...
    def set_frozen(self, frozen: bool) -> None:
        ...
    def update(self, estimate: Estimate, current: typing.SupportsFloat | typing.SupportsIndex, flags: typing.SupportsInt | typing.SupportsIndex = 0) -> Status:
        ...
    def update_many(self, time: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], speed: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], acceleration: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], current: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> int:
        """
        update over arrays of samples → samples accepted
        """
    @property
    def inertia(self) -> float:
        """
        Ĵ [kg·m²]
        """
    @property
    def inertia_std(self) -> float:
        """
        [kg·m²]
        """
    @property
    def last_speed(self) -> float:
        """
        [rad/s]
        """
    @property
    def resisting_torque(self) -> float:
        """
        T̂_resist [N·m]
        """
    @property
    def resisting_torque_std(self) -> float:
        """
        [N·m]
        """
    @property
    def updates(self) -> int:
        ...
class BridgeCutoffParams:
    """
    settings of the bridge cut-off detector (SI units)
    """
    def __init__(self) -> None:
        ...
    @property
    def confirm_samples(self) -> int:
        """
        samples near zero that confirm it
        """
    @confirm_samples.setter
    def confirm_samples(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def current_noise_std(self) -> float:
        """
        σ of one current sample (noise, quantization) [A]
        """
    @current_noise_std.setter
    def current_noise_std(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def current_offset(self) -> float:
        """
        bound of the current's offset [A]
        """
    @current_offset.setter
    def current_offset(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def decay_sigmas(self) -> float:
        """
        a sample after the cut dates it by its decay only above offset + this many σ
        """
    @decay_sigmas.setter
    def decay_sigmas(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def electrical_time_constant(self) -> float:
        """
        τ_e = L/R [s]
        """
    @electrical_time_constant.setter
    def electrical_time_constant(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def on_samples(self) -> int:
        """
        samples on in a row before the cut
        """
    @on_samples.setter
    def on_samples(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def on_sigmas(self) -> float:
        """
        the driven current exceeds offset + this many σ
        """
    @on_sigmas.setter
    def on_sigmas(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def sample_period(self) -> float:
        """
        Ts [s]
        """
    @sample_period.setter
    def sample_period(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class BridgeCutoff:
    """
    the instant the drive's bridge switched off, from its measured current
    """
    def __init__(self, params: BridgeCutoffParams) -> None:
        ...
    def arm(self, command_time: typing.SupportsFloat | typing.SupportsIndex) -> None:
        """
        look for the cut after this instant [s]
        """
    def update(self, time: typing.SupportsFloat | typing.SupportsIndex, current: typing.SupportsFloat | typing.SupportsIndex) -> None:
        """
        one current sample [s, A]
        """
    @property
    def cutoff_std(self) -> float:
        """
        σ of the cut-off instant [s]
        """
    @property
    def cutoff_time(self) -> float:
        """
        [s]; NaN until detected
        """
    @property
    def dead_time(self) -> float:
        """
        cutoff_time − the armed command instant [s]; NaN until detected
        """
    @property
    def detected(self) -> bool:
        ...
class LoadKind:
    """
    how the load torque T_L depends on time and angle
    
    Members:
    
      CONSTANT
    
      STEP_AT_TIME
    
      STEP_AT_ANGLE
    
      SPRING
    """
    CONSTANT: typing.ClassVar[LoadKind]
    SPRING: typing.ClassVar[LoadKind]
    STEP_AT_ANGLE: typing.ClassVar[LoadKind]
    STEP_AT_TIME: typing.ClassVar[LoadKind]
    __members__: typing.ClassVar[dict[str, LoadKind]]
    @typing.overload
    def __eq__(self, other: LoadKind) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: LoadKind) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class LoadParams:
    """
    load torque T_L; T_L > 0 opposes motion along +θ
    """
    kind: LoadKind
    def __init__(self) -> None:
        ...
    @property
    def spring_nm_per_rad(self) -> float:
        """
        k of a SPRING load [N·m/rad]
        """
    @spring_nm_per_rad.setter
    def spring_nm_per_rad(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def spring_rest_angle_rad(self) -> float:
        """
        θ0 of a SPRING load [rad]
        """
    @spring_rest_angle_rad.setter
    def spring_rest_angle_rad(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def step_angle_rad(self) -> float:
        """
        angle of a STEP_AT_ANGLE step [rad]
        """
    @step_angle_rad.setter
    def step_angle_rad(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def step_time_s(self) -> float:
        """
        instant of a STEP_AT_TIME step [s]
        """
    @step_time_s.setter
    def step_time_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def step_torque_nm(self) -> float:
        """
        T_L after the step [N·m]
        """
    @step_torque_nm.setter
    def step_torque_nm(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def torque_nm(self) -> float:
        """
        T_L before a step / spring offset [N·m]
        """
    @torque_nm.setter
    def torque_nm(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class PlantParams:
    """
    true plant (default: the `paper` plant), SI units
    """
    def __init__(self) -> None:
        ...
    @property
    def back_emf_v_s_per_rad(self) -> float:
        """
        K_e [V·s/rad]
        """
    @back_emf_v_s_per_rad.setter
    def back_emf_v_s_per_rad(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def brake_delivered_fraction(self) -> float:
        """
        k_b, share of the commanded level the true brake delivers [1]; 1 healthy (fault injection: < 1)
        """
    @brake_delivered_fraction.setter
    def brake_delivered_fraction(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def brake_lag_s(self) -> float:
        """
        brake lag τ_b [s]
        """
    @brake_lag_s.setter
    def brake_lag_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def brake_presliding_rad(self) -> float:
        """
        brake contact deflection before sliding z_b [rad]
        """
    @brake_presliding_rad.setter
    def brake_presliding_rad(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def brake_torque_nm(self) -> float:
        """
        full brake torque T_b [N·m]
        """
    @brake_torque_nm.setter
    def brake_torque_nm(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def bristle_damping_nm_s_per_rad(self) -> float:
        """
        LuGre σ1 [N·m·s/rad]
        """
    @bristle_damping_nm_s_per_rad.setter
    def bristle_damping_nm_s_per_rad(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def bristle_stiffness_nm_per_rad(self) -> float:
        """
        LuGre σ0 [N·m/rad]
        """
    @bristle_stiffness_nm_per_rad.setter
    def bristle_stiffness_nm_per_rad(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def coulomb_torque_nm(self) -> float:
        """
        LuGre T_c [N·m]
        """
    @coulomb_torque_nm.setter
    def coulomb_torque_nm(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def inductance_h(self) -> float:
        """
        L [H]
        """
    @inductance_h.setter
    def inductance_h(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def inertia_kgm2(self) -> float:
        """
        J [kg·m²]
        """
    @inertia_kgm2.setter
    def inertia_kgm2(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def load(self) -> LoadParams:
        """
        load torque model
        """
    @load.setter
    def load(self, arg0: LoadParams) -> None:
        ...
    @property
    def resistance_ohm(self) -> float:
        """
        R [Ω]
        """
    @resistance_ohm.setter
    def resistance_ohm(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def static_torque_nm(self) -> float:
        """
        LuGre T_s >= T_c [N·m]; 0 switches LuGre off
        """
    @static_torque_nm.setter
    def static_torque_nm(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def stribeck_speed_rad_s(self) -> float:
        """
        LuGre ω_s [rad/s]
        """
    @stribeck_speed_rad_s.setter
    def stribeck_speed_rad_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def torque_constant_nm_per_a(self) -> float:
        """
        K_t [N·m/A]
        """
    @torque_constant_nm_per_a.setter
    def torque_constant_nm_per_a(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def viscous_nm_s_per_rad(self) -> float:
        """
        B [N·m·s/rad]
        """
    @viscous_nm_s_per_rad.setter
    def viscous_nm_s_per_rad(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class PlantState:
    """
    plant state (SI units)
    """
    def __init__(self) -> None:
        ...
    @property
    def angle_rad(self) -> float:
        """
        θ [rad]
        """
    @angle_rad.setter
    def angle_rad(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def brake_bristle(self) -> float:
        """
        brake contact u_b in [−1, 1]
        """
    @brake_bristle.setter
    def brake_bristle(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def brake_level_nm(self) -> float:
        """
        lagged brake level T_b [N·m]
        """
    @brake_level_nm.setter
    def brake_level_nm(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def brake_work_j(self) -> float:
        """
        ∫T_brake ω dt [J]
        """
    @brake_work_j.setter
    def brake_work_j(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def bristle_rad(self) -> float:
        """
        LuGre z [rad]
        """
    @bristle_rad.setter
    def bristle_rad(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def current_a(self) -> float:
        """
        i [A]
        """
    @current_a.setter
    def current_a(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def friction_work_j(self) -> float:
        """
        ∫T_f ω dt [J]
        """
    @friction_work_j.setter
    def friction_work_j(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def speed_rad_s(self) -> float:
        """
        ω [rad/s]
        """
    @speed_rad_s.setter
    def speed_rad_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class SensorModel:
    """
    which sensor model produces the measured angle
    
    Members:
    
      IDEAL : delayed true angle + noise, quantized per rev
    
      HARMONIC : field channels of the harmonic magnet model, decoded by the MagnetDecoder
    
      TABLE : field channels interpolated from a field table, decoded by the MagnetDecoder
    """
    HARMONIC: typing.ClassVar[SensorModel]
    IDEAL: typing.ClassVar[SensorModel]
    TABLE: typing.ClassVar[SensorModel]
    __members__: typing.ClassVar[dict[str, SensorModel]]
    @typing.overload
    def __eq__(self, other: SensorModel) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: SensorModel) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class CalibrationSource:
    """
    where the magnet decoder's calibration comes from
    
    Members:
    
      NONE : nominal: zero offsets, unit gain ratio, amplitude B0, no harmonics
    
      FIT : calibrate() on a slow bench turn of the same sensor model, at setup
    
      GIVEN : MagnetSensorParams.calibration as given
    """
    FIT: typing.ClassVar[CalibrationSource]
    GIVEN: typing.ClassVar[CalibrationSource]
    NONE: typing.ClassVar[CalibrationSource]
    __members__: typing.ClassVar[dict[str, CalibrationSource]]
    @typing.overload
    def __eq__(self, other: CalibrationSource) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: CalibrationSource) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class MagnetSensorParams:
    """
    magnet path (eq. 11): field model, front end, magnet loss, decoder calibration; used when SensorParams.model is not IDEAL
    """
    def __init__(self) -> None:
        ...
    @property
    def adc_bits(self) -> int:
        """
        ADC resolution per channel [bit]; 0 = no ADC
        """
    @adc_bits.setter
    def adc_bits(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def adc_full_scale_t(self) -> float:
        """
        ADC range ±full scale [T]
        """
    @adc_full_scale_t.setter
    def adc_full_scale_t(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def amplitude_t(self) -> float:
        """
        harmonic model: B0 [T]
        """
    @amplitude_t.setter
    def amplitude_t(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def calibration(self) -> MagnetCalibration:
        """
        MagnetCalibration used when calibration_source = GIVEN
        """
    @calibration.setter
    def calibration(self, arg0: MagnetCalibration) -> None:
        ...
    @property
    def calibration_samples(self) -> int:
        """
        readings of the calibration turn (calibration_source = FIT)
        """
    @calibration_samples.setter
    def calibration_samples(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def calibration_source(self) -> CalibrationSource:
        """
        CalibrationSource
        """
    @calibration_source.setter
    def calibration_source(self, arg0: CalibrationSource) -> None:
        ...
    @property
    def channels(self) -> int:
        """
        2: (bx, by) pair decoded by atan2; 1: bx = B0·sin(θ + φ) decoded by asin
        """
    @channels.setter
    def channels(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def field_high_rel(self) -> float:
        """
        |B| above this × amplitude flags FIELD_HIGH [1]
        """
    @field_high_rel.setter
    def field_high_rel(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def field_loss_time_s(self) -> float:
        """
        the magnet's field is 0 from this instant on [s]; negative = never
        """
    @field_loss_time_s.setter
    def field_loss_time_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def field_low_rel(self) -> float:
        """
        |B| below this × amplitude flags FIELD_LOW [1]
        """
    @field_low_rel.setter
    def field_low_rel(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def field_noise_rms_t(self) -> float:
        """
        white noise per field channel [T]
        """
    @field_noise_rms_t.setter
    def field_noise_rms_t(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def gain_mismatch_rel(self) -> float:
        """
        by amplitude / bx amplitude − 1 [1]
        """
    @gain_mismatch_rel.setter
    def gain_mismatch_rel(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def harmonic2_rel(self) -> float:
        """
        2nd harmonic of each channel's waveform [fraction of B0]
        """
    @harmonic2_rel.setter
    def harmonic2_rel(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def harmonic3_rel(self) -> float:
        """
        3rd harmonic [fraction of B0]
        """
    @harmonic3_rel.setter
    def harmonic3_rel(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def harmonic4_rel(self) -> float:
        """
        4th harmonic [fraction of B0]
        """
    @harmonic4_rel.setter
    def harmonic4_rel(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def offset_x_rel(self) -> float:
        """
        bx offset [fraction of B0]
        """
    @offset_x_rel.setter
    def offset_x_rel(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def offset_y_rel(self) -> float:
        """
        by offset [fraction of B0]
        """
    @offset_y_rel.setter
    def offset_y_rel(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def phase_error_rad(self) -> float:
        """
        non-orthogonality: by leads bx by 90° + this [rad]
        """
    @phase_error_rad.setter
    def phase_error_rad(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def single_channel_phase_rad(self) -> float:
        """
        φ of eq. 11 with one channel [rad]
        """
    @single_channel_phase_rad.setter
    def single_channel_phase_rad(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def single_channel_range_rad(self) -> float:
        """
        one channel: usable |θ + φ| [rad], <= π/2
        """
    @single_channel_range_rad.setter
    def single_channel_range_rad(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def skew_s(self) -> float:
        """
        by converted this long after bx [s] (two channels); 0 = simultaneous
        """
    @skew_s.setter
    def skew_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def table_angle_rad(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        table model: shaft angles [rad], >= 4, strictly increasing, spanning less than one turn (copied in and out)
        """
    @table_angle_rad.setter
    def table_angle_rad(self, arg1: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> None:
        ...
    @property
    def table_bx_t(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        table model: bx at each angle [T]
        """
    @table_bx_t.setter
    def table_bx_t(self, arg1: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> None:
        ...
    @property
    def table_by_t(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        table model: by at each angle [T]
        """
    @table_by_t.setter
    def table_by_t(self, arg1: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> None:
        ...
class DriveParams:
    """
    drive at the control rate: PI speed loop, start ramp, delays
    """
    def __init__(self) -> None:
        ...
    @property
    def cruise_speed_rad_s(self) -> float:
        """
        signed cruise speed of DRIVE commands [rad/s]
        """
    @cruise_speed_rad_s.setter
    def cruise_speed_rad_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def dead_time_s(self) -> float:
        """
        τ_d: stop command → bridge off + brake on [s]
        """
    @dead_time_s.setter
    def dead_time_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def speed_ki_v_per_rad(self) -> float:
        """
        PI ki [V/rad]
        """
    @speed_ki_v_per_rad.setter
    def speed_ki_v_per_rad(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def speed_kp_v_s_per_rad(self) -> float:
        """
        PI kp [V·s/rad]
        """
    @speed_kp_v_s_per_rad.setter
    def speed_kp_v_s_per_rad(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def start_acceleration_rad_s2(self) -> float:
        """
        start ramp limit [rad/s²]
        """
    @start_acceleration_rad_s2.setter
    def start_acceleration_rad_s2(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def stop_arm_speed_rad_s(self) -> float:
        """
        predictive/reactive armed once ω̂ towards the target exceeds this [rad/s]
        """
    @stop_arm_speed_rad_s.setter
    def stop_arm_speed_rad_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def supply_voltage_v(self) -> float:
        """
        saturation ±V_supply [V]
        """
    @supply_voltage_v.setter
    def supply_voltage_v(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class SensorParams:
    """
    sensor: latency, noise, spikes, quantization; or the magnet path
    """
    def __init__(self) -> None:
        ...
    @property
    def colored_noise_rms_rad(self) -> float:
        """
        Gauss–Markov noise rms [rad]
        """
    @colored_noise_rms_rad.setter
    def colored_noise_rms_rad(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def colored_noise_time_s(self) -> float:
        """
        Gauss–Markov correlation time [s]
        """
    @colored_noise_time_s.setter
    def colored_noise_time_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def latency_s(self) -> float:
        """
        measurement age [s]
        """
    @latency_s.setter
    def latency_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def magnet(self) -> MagnetSensorParams:
        """
        MagnetSensorParams of the magnet path
        """
    @magnet.setter
    def magnet(self, arg0: MagnetSensorParams) -> None:
        ...
    @property
    def model(self) -> SensorModel:
        """
        SensorModel: IDEAL uses the fields above; HARMONIC/TABLE the magnet path (latency, colored noise and spikes apply to both)
        """
    @model.setter
    def model(self, arg0: SensorModel) -> None:
        ...
    @property
    def resolution_bits(self) -> int:
        """
        counts per revolution = 2^bits; 0 = no quantization
        """
    @resolution_bits.setter
    def resolution_bits(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def spike_amplitude_rad(self) -> float:
        """
        ± spike size [rad]
        """
    @spike_amplitude_rad.setter
    def spike_amplitude_rad(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def spike_probability(self) -> float:
        """
        per sample, in [0, 1]
        """
    @spike_probability.setter
    def spike_probability(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def white_noise_rms_rad(self) -> float:
        """
        white noise rms [rad]
        """
    @white_noise_rms_rad.setter
    def white_noise_rms_rad(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class SimulationParams:
    """
    run length, sampling, CVODE tolerances, seed
    """
    def __init__(self) -> None:
        ...
    @property
    def atol(self) -> float:
        """
        CVODE absolute tolerance [SI units of each state]
        """
    @atol.setter
    def atol(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def duration_s(self) -> float:
        """
        longest run [s]
        """
    @duration_s.setter
    def duration_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_steps(self) -> int:
        """
        CVODE internal steps allowed per sample
        """
    @max_steps.setter
    def max_steps(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def rest_speed_rad_s(self) -> float:
        """
        |ω| at or below which the shaft is at rest [rad/s]
        """
    @rest_speed_rad_s.setter
    def rest_speed_rad_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def rtol(self) -> float:
        """
        CVODE relative tolerance [1]
        """
    @rtol.setter
    def rtol(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def sample_period_s(self) -> float:
        """
        Ts of sensor, observer, controller and drive [s]
        """
    @sample_period_s.setter
    def sample_period_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def seed(self) -> int:
        """
        sensor noise seed
        """
    @seed.setter
    def seed(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def settle_time_s(self) -> float:
        """
        end the run once at rest this long [s]
        """
    @settle_time_s.setter
    def settle_time_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def voltage_response(self) -> bool:
        """
        the motor's exact response to each voltage step carried analytically instead of a CVODE restart at every sample
        """
    @voltage_response.setter
    def voltage_response(self, arg0: bool) -> None:
        ...
class ControllerKind:
    """
    Members:
    
      PREDICTIVE
    
      REACTIVE
    
      PID
    
      CALLBACK
    
      RAMP
    """
    CALLBACK: typing.ClassVar[ControllerKind]
    PID: typing.ClassVar[ControllerKind]
    PREDICTIVE: typing.ClassVar[ControllerKind]
    RAMP: typing.ClassVar[ControllerKind]
    REACTIVE: typing.ClassVar[ControllerKind]
    __members__: typing.ClassVar[dict[str, ControllerKind]]
    @typing.overload
    def __eq__(self, other: ControllerKind) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: ControllerKind) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class ObserverKind:
    """
    which observer feeds the controller
    
    Members:
    
      TRACKING
    
      KALMAN
    
      CURRENT
    """
    CURRENT: typing.ClassVar[ObserverKind]
    KALMAN: typing.ClassVar[ObserverKind]
    TRACKING: typing.ClassVar[ObserverKind]
    __members__: typing.ClassVar[dict[str, ObserverKind]]
    @typing.overload
    def __eq__(self, other: ObserverKind) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: ObserverKind) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class PredictorKind:
    """
    how the predictive stop predicts the motion
    
    Members:
    
      CONSTANT_SPEED
    
      DRIVE_MODEL
    """
    CONSTANT_SPEED: typing.ClassVar[PredictorKind]
    DRIVE_MODEL: typing.ClassVar[PredictorKind]
    __members__: typing.ClassVar[dict[str, PredictorKind]]
    @typing.overload
    def __eq__(self, other: PredictorKind) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: PredictorKind) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class CurrentSensorParams:
    """
    the drive's motor-current measurement
    """
    def __init__(self) -> None:
        ...
    @property
    def calibration_s(self) -> float:
        """
        the drive's offset calibration at rest before the first move, refined while the bridge is off; 0 = uncalibrated [s]
        """
    @calibration_s.setter
    def calibration_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def adc_bits(self) -> int:
        """
        ADC resolution; 0 = no ADC [bit]
        """
    @adc_bits.setter
    def adc_bits(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def full_scale_a(self) -> float:
        """
        ADC range ±full scale [A]
        """
    @full_scale_a.setter
    def full_scale_a(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def offset_a(self) -> float:
        """
        constant offset [A]
        """
    @offset_a.setter
    def offset_a(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def white_noise_rms_a(self) -> float:
        """
        white noise rms [A]
        """
    @white_noise_rms_a.setter
    def white_noise_rms_a(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class BrakeSupervisionParams:
    """
    deceleration monitoring of the brake stop (IEC 61800-5-2 SS1) and motor braking on a BRAKE_FAULT
    """
    def __init__(self) -> None:
        ...
    @property
    def bandwidth_rad_s(self) -> float:
        """
        bandwidth of the safety channel's speed estimate [rad/s]
        """
    @bandwidth_rad_s.setter
    def bandwidth_rad_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def fraction(self) -> float:
        """
        required share of the expected deceleration [1]
        """
    @fraction.setter
    def fraction(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def history_s(self) -> float:
        """
        how far before the actuation the monitor's fit of the angle reaches [s]
        """
    @history_s.setter
    def history_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def monitor(self) -> bool:
        """
        monitoring on or off
        """
    @monitor.setter
    def monitor(self, arg0: bool) -> None:
        ...
    @property
    def motor_braking_nm(self) -> float:
        """
        motor braking torque while the brake is suspected and on a BRAKE_FAULT [N·m]; 0 = off
        """
    @motor_braking_nm.setter
    def motor_braking_nm(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def outlier_gate_rad(self) -> float:
        """
        safety observer outlier gate [rad]; 0 = off
        """
    @outlier_gate_rad.setter
    def outlier_gate_rad(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def rest_speed_rad_s(self) -> float:
        """
        |ω̂| at or below which the stop is complete [rad/s]
        """
    @rest_speed_rad_s.setter
    def rest_speed_rad_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def window_s(self) -> float:
        """
        the first judgement is at the last sample at or before actuation + lag + window [s]
        """
    @window_s.setter
    def window_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class MoveSequenceParams:
    """
    a run as N consecutive moves, each from rest where the previous ended; the plant's state carries over
    """
    def __init__(self) -> None:
        ...
    @property
    def brake_fade_per_move(self) -> float:
        """
        true brake torque × (1 − fade)^m in move m (0-based) [1]
        """
    @brake_fade_per_move.setter
    def brake_fade_per_move(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def cruise_speeds_rad_s(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        |cruise speed| per move (empty: the drive's) [rad/s]
        """
    @cruise_speeds_rad_s.setter
    def cruise_speeds_rad_s(self, arg1: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> None:
        ...
    @property
    def load_change_nm_per_move(self) -> float:
        """
        true constant load + m·change in move m [N·m]
        """
    @load_change_nm_per_move.setter
    def load_change_nm_per_move(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def moves(self) -> int:
        """
        number of moves when targets_rad is empty [1]
        """
    @moves.setter
    def moves(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def step_rad(self) -> float:
        """
        signed step between targets; 0: target_rad (target_m = target_rad + m·step) [rad]
        """
    @step_rad.setter
    def step_rad(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def targets_rad(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        absolute targets, one per move [rad]
        """
    @targets_rad.setter
    def targets_rad(self, arg1: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> None:
        ...
class ActuationScatterParams:
    """
    per-stop scatter of the true actuation: each stop's dead time, brake lag and torque drawn from normals truncated at ±3σ (own streams keyed by the seed), a direction asymmetry and the lining's heat; all zero by default (no scatter)
    """
    def __init__(self) -> None:
        ...
    @property
    def brake_asymmetry(self) -> float:
        """
        a: T_b·(1 ± a/2) stopping a motion along ±θ, |a| <= 1 [1]
        """
    @brake_asymmetry.setter
    def brake_asymmetry(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def brake_lag_std_s(self) -> float:
        """
        σ of the per-stop brake lag, <= plant.brake_lag_s [s]
        """
    @brake_lag_std_s.setter
    def brake_lag_std_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def brake_torque_std(self) -> float:
        """
        σ of the per-stop brake torque relative to T_b, <= 1 [1]
        """
    @brake_torque_std.setter
    def brake_torque_std(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def dead_time_std_s(self) -> float:
        """
        σ of the per-stop dead time, <= drive.dead_time_s [s]
        """
    @dead_time_std_s.setter
    def dead_time_std_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def thermal_capacity_j_per_k(self) -> float:
        """
        heat capacity of the lining; 0 = no heating [J/K]
        """
    @thermal_capacity_j_per_k.setter
    def thermal_capacity_j_per_k(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def thermal_time_s(self) -> float:
        """
        cooling time constant of the lining [s]
        """
    @thermal_time_s.setter
    def thermal_time_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def torque_per_kelvin(self) -> float:
        """
        relative torque loss per kelvin of the lining's rise, in [0, 1] [1/K]
        """
    @torque_per_kelvin.setter
    def torque_per_kelvin(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class AdaptationKind:
    """
    learning across stops
    
    Members:
    
      OFF
    
      BRAKING
    
      TERMINAL
    """
    BRAKING: typing.ClassVar[AdaptationKind]
    OFF: typing.ClassVar[AdaptationKind]
    TERMINAL: typing.ClassVar[AdaptationKind]
    __members__: typing.ClassVar[dict[str, AdaptationKind]]
    @typing.overload
    def __eq__(self, other: AdaptationKind) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: AdaptationKind) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class AdaptationParams:
    """
    learning across stops between moves (controller = PREDICTIVE); the learner's prior is set from the predictive belief by the engine
    """
    def __init__(self) -> None:
        ...
    @property
    def bridge_cutoff(self) -> bool:
        """
        date each stop's actuation by the bridge's cut-off in the measured current and give it to the learner as a measurement of the dead time
        """
    @bridge_cutoff.setter
    def bridge_cutoff(self, arg0: bool) -> None:
        ...
    @property
    def frozen(self) -> bool:
        """
        fit and report, never change the belief
        """
    @frozen.setter
    def frozen(self, arg0: bool) -> None:
        ...
    @property
    def identifier(self) -> DriveIdentifierParams:
        """
        DriveIdentifierParams: band and σ of J (scaled to the controller's J), band of T_resist; priors, K_t, Ts, noise and filter set by the engine
        """
    @identifier.setter
    def identifier(self, arg0: DriveIdentifierParams) -> None:
        ...
    @property
    def identifier_memory_s(self) -> float:
        """
        memory of the identification: λ = exp(−Ts/memory) [s]
        """
    @identifier_memory_s.setter
    def identifier_memory_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def identifier_observer_bandwidth_rad_s(self) -> float:
        """
        bandwidth of the identification's tracking observer, at most 0.5/Ts [rad/s]
        """
    @identifier_observer_bandwidth_rad_s.setter
    def identifier_observer_bandwidth_rad_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def identify_drive(self) -> bool:
        """
        kind = BRAKING: also identify J and T_resist while driving and give the next moves the identified inertia and load
        """
    @identify_drive.setter
    def identify_drive(self, arg0: bool) -> None:
        ...
    @property
    def kind(self) -> AdaptationKind:
        """
        AdaptationKind
        """
    @kind.setter
    def kind(self, arg0: AdaptationKind) -> None:
        ...
    @property
    def learner(self) -> BrakingLearnerParams:
        """
        BrakingLearnerParams (band, prior σ, drift σ)
        """
    @learner.setter
    def learner(self, arg0: BrakingLearnerParams) -> None:
        ...
    @property
    def terminal(self) -> TerminalCorrectionParams:
        """
        TerminalCorrectionParams
        """
    @terminal.setter
    def terminal(self, arg0: TerminalCorrectionParams) -> None:
        ...
class BlendParams:
    """
    predictive mode blend: the brake fires as in brake mode, the motor trims the landing from the actuation on (controller = PREDICTIVE)
    """
    enabled: bool
    def __init__(self) -> None:
        ...
    @property
    def landing(self) -> BlendLandingParams:
        """
        BlendLandingParams: torque_limit, final_band, taper_speed, rest_speed; the model and target are the move's belief
        """
    @landing.setter
    def landing(self, arg0: BlendLandingParams) -> None:
        ...
    @property
    def observer_bandwidth_rad_s(self) -> float:
        """
        bandwidth of the landing's current-input observer (the model's brake an input), at most 0.5/Ts [rad/s]
        """
    @observer_bandwidth_rad_s.setter
    def observer_bandwidth_rad_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class ControllerBelief:
    """
    what the controller believes about the plant; the engine derives the models of `predictive`, `current_observer`, `drive_model` and `ramp` from it
    """
    def __init__(self) -> None:
        ...
    @property
    def back_emf_v_s_per_rad(self) -> float:
        """
        K_e [V·s/rad]
        """
    @back_emf_v_s_per_rad.setter
    def back_emf_v_s_per_rad(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def brake_lag_s(self) -> float:
        """
        τ_b, first-order torque rise [s]
        """
    @brake_lag_s.setter
    def brake_lag_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def brake_lag_std_s(self) -> float:
        """
        believed stop-to-stop σ of τ_b, <= brake_lag_s [s]
        """
    @brake_lag_std_s.setter
    def brake_lag_std_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def brake_torque_nm(self) -> float:
        """
        T_b at full torque [N·m]
        """
    @brake_torque_nm.setter
    def brake_torque_nm(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def brake_torque_std(self) -> float:
        """
        believed stop-to-stop σ of T_b relative to it, <= 1 [1]
        """
    @brake_torque_std.setter
    def brake_torque_std(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def coulomb_torque_nm(self) -> float:
        """
        T_c [N·m]
        """
    @coulomb_torque_nm.setter
    def coulomb_torque_nm(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def dead_time_s(self) -> float:
        """
        τ_d, command → brake [s]
        """
    @dead_time_s.setter
    def dead_time_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def dead_time_std_s(self) -> float:
        """
        believed stop-to-stop σ of τ_d (the landing band), <= dead_time_s [s]
        """
    @dead_time_std_s.setter
    def dead_time_std_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def inductance_h(self) -> float:
        """
        L [H]
        """
    @inductance_h.setter
    def inductance_h(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def inertia_kgm2(self) -> float:
        """
        J [kg·m²]
        """
    @inertia_kgm2.setter
    def inertia_kgm2(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def load_torque_nm(self) -> float:
        """
        T_L, constant load; > 0 opposes motion along +θ [N·m]
        """
    @load_torque_nm.setter
    def load_torque_nm(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def resistance_ohm(self) -> float:
        """
        R [Ω]
        """
    @resistance_ohm.setter
    def resistance_ohm(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def rest_compliance_rad_per_nm(self) -> float:
        """
        spring-back at rest per braking torque [rad/(N·m)]
        """
    @rest_compliance_rad_per_nm.setter
    def rest_compliance_rad_per_nm(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def static_torque_nm(self) -> float:
        """
        T_s, breakaway torque (current observer; <= T_c: Coulomb only) [N·m]
        """
    @static_torque_nm.setter
    def static_torque_nm(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def stribeck_speed_rad_s(self) -> float:
        """
        ω_s [rad/s]
        """
    @stribeck_speed_rad_s.setter
    def stribeck_speed_rad_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def torque_constant_nm_per_a(self) -> float:
        """
        K_t [N·m/A]
        """
    @torque_constant_nm_per_a.setter
    def torque_constant_nm_per_a(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def viscous_nm_s_per_rad(self) -> float:
        """
        B [N·m·s/rad]
        """
    @viscous_nm_s_per_rad.setter
    def viscous_nm_s_per_rad(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class ExperimentConfig:
    """
    closed-loop experiment; the default is the reference scenario `paper`. The experiment copies target_rad and simulation.sample_period_s into the controller and observer parameters.
    """
    drive: DriveParams
    sensor: SensorParams
    simulation: SimulationParams
    def __init__(self) -> None:
        ...
    @property
    def actuation_scatter(self) -> ActuationScatterParams:
        """
        ActuationScatterParams (none by default)
        """
    @actuation_scatter.setter
    def actuation_scatter(self, arg0: ActuationScatterParams) -> None:
        ...
    @property
    def adaptation(self) -> AdaptationParams:
        """
        AdaptationParams (off by default)
        """
    @adaptation.setter
    def adaptation(self, arg0: AdaptationParams) -> None:
        ...
    @property
    def belief(self) -> ControllerBelief:
        """
        ControllerBelief: the controller's model of the plant (the model fields of predictive, current_observer, drive_model and ramp are derived from it)
        """
    @belief.setter
    def belief(self, arg0: ControllerBelief) -> None:
        ...
    @property
    def blend(self) -> BlendParams:
        """
        BlendParams (off by default: brake mode)
        """
    @blend.setter
    def blend(self, arg0: BlendParams) -> None:
        ...
    @property
    def brake_monitor(self) -> BrakeSupervisionParams:
        """
        BrakeSupervisionParams
        """
    @brake_monitor.setter
    def brake_monitor(self, arg0: BrakeSupervisionParams) -> None:
        ...
    @property
    def controller(self) -> ControllerKind:
        """
        which controller runs
        """
    @controller.setter
    def controller(self, arg0: ControllerKind) -> None:
        ...
    @property
    def current_observer(self) -> CurrentObserverParams:
        """
        CurrentObserverParams (observer_kind = CURRENT)
        """
    @current_observer.setter
    def current_observer(self, arg0: CurrentObserverParams) -> None:
        ...
    @property
    def current_sensor(self) -> CurrentSensorParams:
        """
        CurrentSensorParams
        """
    @current_sensor.setter
    def current_sensor(self, arg0: CurrentSensorParams) -> None:
        ...
    @property
    def drive_model(self) -> DriveModelParams:
        """
        DriveModelParams: the drive-aware stop's motor model (R, L, K_t, K_e from `belief`; cruise speed, ramp, PI gains and supply from `drive`, the mechanics from `predictive`)
        """
    @drive_model.setter
    def drive_model(self, arg0: DriveModelParams) -> None:
        ...
    @property
    def fire_time_average_delay_s(self) -> float:
        """
        drive-aware stop: the command instant's average starts this long after the move's first prediction [s]
        """
    @fire_time_average_delay_s.setter
    def fire_time_average_delay_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def kalman(self) -> KalmanObserverParams:
        """
        KalmanObserverParams (observer_kind = KALMAN)
        """
    @kalman.setter
    def kalman(self, arg0: KalmanObserverParams) -> None:
        ...
    @property
    def landing(self) -> LandingParams:
        """
        LandingParams (no tolerance by default)
        """
    @landing.setter
    def landing(self, arg0: LandingParams) -> None:
        ...
    @property
    def observer(self) -> TrackingObserverParams:
        """
        TrackingObserverParams (observer_kind = TRACKING)
        """
    @observer.setter
    def observer(self, arg0: TrackingObserverParams) -> None:
        ...
    @property
    def observer_kind(self) -> ObserverKind:
        """
        ObserverKind: TRACKING uses `observer`, KALMAN uses `kalman`, CURRENT uses `current_observer`
        """
    @observer_kind.setter
    def observer_kind(self, arg0: ObserverKind) -> None:
        ...
    @property
    def pid(self) -> PidParams:
        """
        PidParams
        """
    @pid.setter
    def pid(self, arg0: PidParams) -> None:
        ...
    @property
    def plant(self) -> PlantParams:
        """
        true plant
        """
    @plant.setter
    def plant(self, arg0: PlantParams) -> None:
        ...
    @property
    def prediction_horizon_s(self) -> float:
        """
        drive-aware stop: look-ahead of the averaged command instant [s]
        """
    @prediction_horizon_s.setter
    def prediction_horizon_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def predictive(self) -> PredictiveStopParams:
        """
        PredictiveStopParams (its model fields come from `belief`)
        """
    @predictive.setter
    def predictive(self, arg0: PredictiveStopParams) -> None:
        ...
    @property
    def predictor(self) -> PredictorKind:
        """
        PredictorKind: CONSTANT_SPEED (eq. 15–16) or DRIVE_MODEL (drive-aware)
        """
    @predictor.setter
    def predictor(self, arg0: PredictorKind) -> None:
        ...
    @property
    def ramp(self) -> RampStopParams:
        """
        RampStopParams (controller = RAMP)
        """
    @ramp.setter
    def ramp(self, arg0: RampStopParams) -> None:
        ...
    @property
    def reactive(self) -> ReactiveStopParams:
        """
        ReactiveStopParams
        """
    @reactive.setter
    def reactive(self, arg0: ReactiveStopParams) -> None:
        ...
    @property
    def sequence(self) -> MoveSequenceParams:
        """
        MoveSequenceParams (one move by default)
        """
    @sequence.setter
    def sequence(self, arg0: MoveSequenceParams) -> None:
        ...
    @property
    def target_rad(self) -> float:
        """
        θ_ref of the move from rest at 0 [rad]
        """
    @target_rad.setter
    def target_rad(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class Experiment:
    """
    closed loop (docs/design.md §3), entirely in C++; run() releases the GIL, so use one Experiment per thread
    """
    def __init__(self, config: ExperimentConfig = ...) -> None:
        """
        validate the config (ParameterError names the field)
        """
    def reset_adaptation(self) -> None:
        """
        back to the prior belief
        """
    def run(self, callback: typing.Any = None) -> dict:
        """
        Run the experiment. callback(Estimate) -> Command replaces the built-in controller (config.controller must be CALLBACK). Returns a dict of per-sample arrays (t_s, theta_rad, omega_rad_s, current_a, brake_torque_nm, voltage_v, theta_meas_rad, theta_est_rad, omega_est_rad_s, current_meas_a, fire_time_s, speed_reference_rad_s, phase, command_kind, decoder_flags) and scalars (brake_fire_time_s, actuation_time_s, stop_time_s, overshoot_rad, final_error_rad, predicted_error_std_rad, ramp_start_time_s, friction_work_j, brake_work_j, settled, cvode_*, fault_time_s, fault_decoder_flags, fault_status, brake_suspect_time_s, brake_fault_time_s, brake_measured_deceleration_rad_s2, brake_required_deceleration_rad_s2, motor_braking_time_s; those of the last move of a sequence) and moves: a list of per-move dicts (move, first_sample, samples, start_time_s, target_rad, command_time_s, stop_time_s from the move's start, creep_speed_rad_s, creep_settled, overshoot_rad, final_error_rad, predicted_error_std_rad, landing, brake_landing_std_rad, trim_landing_std_rad, landing_fits, at_rest, fault_*, brake_suspect_time_s, brake_fault_time_s, belief, estimate, estimate_std, estimate_trend, adaptation_status, aim_offset_rad, cruise_speed_rad_s, plant_brake_torque_nm, plant_load_torque_nm).
        """
    def set_adaptation_frozen(self, frozen: bool) -> None:
        """
        freeze (fit and report, never change the belief) or release the adaptation
        """
    @property
    def calibration(self) -> CalibrationFit:
        """
        CalibrationFit of the magnet decoder in use (residuals 0 unless calibration_source = FIT)
        """
    @property
    def config(self) -> ExperimentConfig:
        """
        the configuration as used (target and Ts copied in)
        """
    @property
    def learner(self) -> BrakingLearner:
        """
        the braking learner's state (carries over between runs)
        """
    @property
    def terminal_correction(self) -> TerminalCorrection:
        """
        the terminal correction's state
        """
def acceleration_noise_gain(params: TrackingObserverParams) -> float:
    """
    σ of α̂ per unit σ of white angle noise [rad/s² per rad]
    """
def brake_share_of(params: PredictiveStopParams, direction: typing.SupportsFloat | typing.SupportsIndex) -> float:
    """
    a_b/a = T_b/(T_b + T_c ± T_L) [1]
    """
def brake_transient_stop_time(speed: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], a_brake: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], a_total: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], lag: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Any:
    """
    rest instant of the lagged brake transient [s]
    """
def brake_transient_travel(speed: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], a_brake: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], a_total: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], lag: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], u: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Any:
    """
    travel u [s] after the lagged brake starts to act [rad]
    """
def brake_transient_viscous_loss(speed: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], a_brake: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], a_total: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], lag: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], viscous_rate: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], u: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], stop_time: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Any:
    """
    travel a viscous b·ω takes off the lagged brake transient by u [s] (first order) [rad]
    """
def blend_landing_settings(config: ExperimentConfig) -> tuple[BlendLandingParams, CurrentObserverParams]:
    """
    (BlendLandingParams, CurrentObserverParams): the blend landing and its own observer as the engine configures them for the first move of `config` (the prior belief, aimed at the target; the landing's σ of θ̂, ω̂ and d̂ from its observer under the sensors' noise)
    """
def braking_distance_constant(speed: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], deceleration: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Any:
    """
    ω²/(2|ε|) [rad] (eq. 5, 12)
    """
def braking_distance_coulomb_viscous(speed: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], a: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], b: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Any:
    """
    exact distance to rest for ω̇ = −(a + bω) [rad]
    """
def braking_model_of(params: PredictiveStopParams, direction: typing.SupportsFloat | typing.SupportsIndex) -> BrakingModel:
    """
    the braking model a PredictiveStopParams describes for motion along `direction`
    """
def bridge_cutoff_params(config: ExperimentConfig) -> BridgeCutoffParams:
    """
    the bridge cut-off detector's settings the engine's learner uses for `config` (L/R of the belief, the current sensor's noise and offset, Ts)
    """
def calibrate(bx: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], by: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], angle: typing.Annotated[numpy.typing.ArrayLike, numpy.float64] | None = None, time: typing.Annotated[numpy.typing.ArrayLike, numpy.float64] | None = None) -> CalibrationFit:
    """
    ellipse + harmonic fit of a slow turn → CalibrationFit (check .status)
    """
def prepared(config: ExperimentConfig) -> ExperimentConfig:
    """
    the configuration as the engine runs it: the controller's belief in every model (predictive, current_observer, drive_model, ramp), the target and Ts in the controllers and observers, the drive's settings in the drive-aware stop's loop model
    """
def replay(config: ExperimentConfig, time_s: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], angle_rad: typing.Annotated[numpy.typing.ArrayLike, numpy.float64] | None = None, bx: typing.Annotated[numpy.typing.ArrayLike, numpy.float64] | None = None, by: typing.Annotated[numpy.typing.ArrayLike, numpy.float64] | None = None, current_a: typing.Annotated[numpy.typing.ArrayLike, numpy.float64] | None = None, speed_reference_rad_s: typing.Annotated[numpy.typing.ArrayLike, numpy.float64] | None = None, decoder: MagnetDecoderParams | None = None) -> dict:
    """
    Replay a recorded log through the core's pipeline (decoder when bx, by and `decoder` are given, else angle_rad; the configured observer; the predictive stop of config), sample by sample in C++. Returns a dict of per-sample arrays (theta_est_rad, omega_est_rad_s, alpha_est_rad_s2, event_time_s, fire_time_s, rest_angle_rad, angle_rad, command_kind, phase, decoder_flags) and the latched stop (command_time_s, command_rest_angle_rad, command_sample, fault_time_s, fault_status).
    """
def simulate_plant(plant: PlantParams, times_s: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], voltage_v: typing.SupportsFloat | typing.SupportsIndex = 0.0, brake_command_nm: typing.SupportsFloat | typing.SupportsIndex = 0.0, drive_enabled: bool = True, initial: PlantState = ..., rtol: typing.SupportsFloat | typing.SupportsIndex = 1e-07, atol: typing.SupportsFloat | typing.SupportsIndex = 1e-09, max_steps: typing.SupportsInt | typing.SupportsIndex = 5000) -> dict:
    """
    Open-loop plant from `initial` at t = 0 under fixed inputs (terminal voltage [V] or a disabled drive, brake command [N·m], the plant's load), sampled at times_s [s] (non-decreasing). Returns a dict: t_s, states (n × 8, columns PLANT_STATE_NAMES), one array per state name, and the cvode_* statistics.
    """
def solve_event_time(angle: typing.SupportsFloat | typing.SupportsIndex, speed: typing.SupportsFloat | typing.SupportsIndex, acceleration: typing.SupportsFloat | typing.SupportsIndex, target: typing.SupportsFloat | typing.SupportsIndex) -> tuple[float, Status]:
    """
    smallest τ >= 0 with θ + ωτ + ½ετ² = θ_ref (eq. 8–10) → (tau [s], Status)
    """
def solve_event_time_many(angle: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], speed: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], acceleration: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], target: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> tuple[numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.int32]]:
    """
    vectorized solve_event_time → (tau array [s], status codes as int)
    """
def status_field(status: Status) -> str:
    ...
def status_message(status: Status) -> str:
    ...
def status_name(status: Status) -> str:
    ...
def stop_time_coulomb_viscous(speed: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], a: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], b: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Any:
    """
    time to rest for ω̇ = −(a + bω) [s]
    """
def travel_during_delay(speed: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], acceleration: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], delay: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Any:
    """
    ω τ + ½ α τ² [rad]
    """
def validate_calibration(calibration: MagnetCalibration) -> Status:
    ...
def with_braking_model(params: PredictiveStopParams, model: BrakingModel, direction: typing.SupportsFloat | typing.SupportsIndex) -> PredictiveStopParams:
    """
    params with T_b, τ_d, τ_b set from a braking model
    """
MAX_HARMONIC: int = 8
PLANT_STATE_NAMES: tuple = ('theta_rad', 'omega_rad_s', 'current_a', 'bristle_rad', 'brake_level_nm', 'brake_bristle', 'friction_work_j', 'brake_work_j')
STATUS_COUNT: int = 76
__version__: str = '0.1.0'
class LandingKind:
    """
    the landing a move's stop made
    
    Members:
    
      NONE : no stop of the predictive kind
    
      BRAKE : the brake alone
    
      BLEND : brake + the motor's trim
    
      CREEP : the brake from a creep approach
    """
    BLEND: typing.ClassVar[LandingKind]
    BRAKE: typing.ClassVar[LandingKind]
    CREEP: typing.ClassVar[LandingKind]
    NONE: typing.ClassVar[LandingKind]
    __members__: typing.ClassVar[dict[str, LandingKind]]
    @typing.overload
    def __eq__(self, other: LandingKind) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: LandingKind) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class LandingParams:
    """
    the tolerance a move must land within and, in mode auto, the landing chosen per move to fit it (the predicted 99 % band, kToleranceBandZ·σ)
    """
    def __init__(self) -> None:
        ...
    @property
    def automatic(self) -> bool:
        """
        mode auto: per move the brake alone when its band fits, else the trim
        """
    @automatic.setter
    def automatic(self, arg0: bool) -> None:
        ...
    @property
    def can_trim(self) -> bool:
        """
        the drive's bridge may stay on while the brake acts (mode blend, auto)
        """
    @can_trim.setter
    def can_trim(self, arg0: bool) -> None:
        ...
    @property
    def tolerance_rad(self) -> float:
        """
        ± on the final angle [rad]; 0 = none
        """
    @tolerance_rad.setter
    def tolerance_rad(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
TOLERANCE_BAND_Z: float = 2.5758293035489004
