#pragma once
//! \file types.hpp
//! Plain data shared by every core component: status codes, the state estimate a controller
//! consumes and the command it emits. Units are SI throughout (rad, rad/s, rad/s², s, N·m, kg·m²).

#include <cmath>
#include <cstdint>

#include "predstop/detail/status_table.hpp"
#include "predstop/time.hpp"

// The core detects NaN and Inf inputs (a lost sensor, a broken estimate) and latches a fault
// that brakes. -ffast-math and -ffinite-math-only let the compiler assume there are none and
// delete those checks (a NaN measurement then no longer brakes): refuse to build under them.
// -fno-math-errno alone is fine (and recommended: std::sqrt becomes one instruction).
#if defined(__FAST_MATH__) || (defined(__FINITE_MATH_ONLY__) && __FINITE_MATH_ONLY__)
#error "predstop: built with -ffast-math or -ffinite-math-only, which remove the NaN/Inf checks of the safety contract; use -fno-math-errno instead"
#endif

namespace predstop {

//! Result of a configure() or step() call. Parameter errors name the offending field
//! (status_field()). The enumerators, their order and their texts are the rows of
//! PREDSTOP_STATUS_LIST (detail/status_table.hpp); a new status is one row appended there.
enum class Status : std::uint8_t {
#define PREDSTOP_STATUS_ENUMERATOR(e, name, field, message) e,
  PREDSTOP_STATUS_LIST(PREDSTOP_STATUS_ENUMERATOR)
#undef PREDSTOP_STATUS_ENUMERATOR
};

//! Number of Status values: every Status converts to an int in [0, kStatusCount).
#define PREDSTOP_STATUS_ONE(e, name, field, message) +1
inline constexpr int kStatusCount = 0 PREDSTOP_STATUS_LIST(PREDSTOP_STATUS_ONE);
#undef PREDSTOP_STATUS_ONE
static_assert(kStatusCount <= 256, "Status is stored in a std::uint8_t");

//! Human-readable message for a status (static storage, safe in the hot path).
constexpr const char* status_message(Status s) noexcept {
  switch (s) {
#define PREDSTOP_STATUS_MESSAGE(e, name, field, message) \
  case Status::e: return message;
    PREDSTOP_STATUS_LIST(PREDSTOP_STATUS_MESSAGE)
#undef PREDSTOP_STATUS_MESSAGE
  }
  return "unknown status";
}

//! snake_case name of a status, e.g. "non_finite_measurement" (static storage).
constexpr const char* status_name(Status s) noexcept {
  switch (s) {
#define PREDSTOP_STATUS_NAME(e, name, field, message) \
  case Status::e: return #name;
    PREDSTOP_STATUS_LIST(PREDSTOP_STATUS_NAME)
#undef PREDSTOP_STATUS_NAME
  }
  return "unknown";
}

//! The parameter field a configure-time error refers to ("" for non-parameter statuses; the
//! first field when the message names several, e.g. "coulomb_torque").
constexpr const char* status_field(Status s) noexcept {
  switch (s) {
#define PREDSTOP_STATUS_FIELD(e, name, field, message) \
  case Status::e: return field;
    PREDSTOP_STATUS_LIST(PREDSTOP_STATUS_FIELD)
#undef PREDSTOP_STATUS_FIELD
  }
  return "";
}

//! The rule a parameter status states, without its field(s): status_message() after its ": "
//! (e.g. "must be finite and > 0 [kg*m^2]" for InvalidInertia); the whole message for a status
//! that is not about a parameter (status_field() is "").
constexpr const char* status_reason(Status s) noexcept {
  const char* message = status_message(s);
  if (*status_field(s) == '\0') return message;
  for (const char* c = message; *c != '\0'; ++c)
    if (c[0] == ':' && c[1] == ' ') return c + 2;
  return message;
}

//! Shaft state estimate at one sample, as delivered by the decoder + observer.
template <class Scalar>
struct Estimate {
  Time<Scalar> time{};     //!< sample instant t [s] (time.hpp: whole seconds + fraction in float)
  Scalar angle{0};         //!< θ, unwrapped [rad]
  Scalar speed{0};         //!< ω [rad/s]
  Scalar acceleration{0};  //!< ε (α) [rad/s²]; 0 if unknown
};

//! What a stopping controller asks of the drive.
enum class CommandKind : std::uint8_t {
  Drive = 0,       //!< keep driving at the cruise reference (no stop yet)
  Brake,           //!< issue the stop/brake command at Command::fire_time (or keep it applied)
  SpeedReference,  //!< drive the speed loop with Command::speed_reference (PID, ramp mode)
  TorqueReference, //!< drive the motor torque with Command::torque_reference (MPC)
  Hold,            //!< at rest: keep the brake applied
};

//! Phase of a stopping controller's state machine.
enum class StopPhase : std::uint8_t {
  Driving = 0,    //!< approaching the target, no command issued yet
  StopScheduled,  //!< brake command emitted with a fire time before the next sample
  Braking,        //!< brake command in effect, shaft still moving
  Stopped,        //!< shaft at rest after braking
  Fault,          //!< latched: non-finite input or misuse; the brake is commanded
};

//! Name of a phase (static storage).
constexpr const char* phase_name(StopPhase p) noexcept {
  switch (p) {
    case StopPhase::Driving: return "driving";
    case StopPhase::StopScheduled: return "stop_scheduled";
    case StopPhase::Braking: return "braking";
    case StopPhase::Stopped: return "stopped";
    case StopPhase::Fault: return "fault";
  }
  return "unknown";
}

//! A controller's output for one sample. (status sits beside kind: 28 bytes in float, which
//! GCC clears with a few stores where 32 took a memset call on every step.)
template <class Scalar>
struct Command {
  CommandKind kind{CommandKind::Drive};
  Status status{Status::Ok};
  Time<Scalar> fire_time{};       //!< absolute instant to issue the brake command [s] (Brake)
  Scalar speed_reference{0};      //!< speed reference [rad/s] (SpeedReference)
  Scalar torque_reference{0};     //!< torque reference (TorqueReference) or feed-forward
                                  //!< added to the speed loop (SpeedReference) [N·m]
  Scalar predicted_stop_angle{0}; //!< where the shaft is predicted to come to rest [rad]
  Scalar predicted_overshoot{0};  //!< predicted travel past the target, >= 0 [rad]
};

//! True when x is neither NaN nor ±Inf.
template <class Scalar>
constexpr bool is_finite(Scalar x) noexcept {
  return std::isfinite(x);
}

//! Sign of x as -1, 0 or +1.
template <class Scalar>
constexpr Scalar sign(Scalar x) noexcept {
  return static_cast<Scalar>((Scalar(0) < x) - (x < Scalar(0)));
}

}  // namespace predstop
