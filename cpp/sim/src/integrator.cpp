// CVODE wrapper of the plant; see integrator.hpp.
#include "predstop/sim/integrator.hpp"

#include <cvode/cvode_ls.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <stdexcept>
#include <string>

#include "check.hpp"

namespace predstop::sim {

namespace {
// Relative gap between two instants below which CVODE refuses to integrate (CV_TOO_CLOSE is
// 2 ulp); a thousand ulp of time leaves every state unchanged to working precision.
constexpr double kNegligibleGap = 1e3 * std::numeric_limits<double>::epsilon();
// Stop time meaning "none" (SUNDIALS 6.4 cannot clear a stop time, only move it).
constexpr double kNoStop = std::numeric_limits<double>::max();
// Length of the warm-up solve at construction [s].
constexpr double kWarmUpTime = 1e-9;
}  // namespace

void validate(const IntegratorOptions& o, const std::string& prefix) {
  check::positive(o.rtol, prefix, "rtol", "1");
  if (o.rtol >= 1.0) check::fail(prefix, "rtol", "must be < 1 [1]");
  check::positive(o.atol, prefix, "atol", "SI units of each state");
  if (o.max_steps < 1) check::fail(prefix, "max_steps", "must be >= 1 [steps]");
}

PlantIntegrator::PlantIntegrator(const PlantParams& params, const IntegratorOptions& options)
    : params_(params), options_(options) {
  validate(params_, "plant");
  validate(options_, "integrator");
  response_.configure(params_);
  context_ = sundials::make_context();
  y_ = sundials::make_state_vector(context_.get());
  N_VConst(0.0, y_.get());
  matrix_ = sundials::make_state_matrix(context_.get());
  solver_ = sundials::make_dense_lu_solver(context_.get());
  cvode_ = sundials::make_cvode_bdf(context_.get());
  void* mem = cvode_.get();
  // The handler first, so that failures of the calls below carry CVODE's message.
  int flag = CVodeSetErrHandlerFn(mem, &PlantIntegrator::error_handler, this);
  if (flag != CV_SUCCESS) fail(flag, "CVodeSetErrHandlerFn");
  if ((flag = CVodeInit(mem, &PlantIntegrator::rhs, 0.0, y_.get())) != CV_SUCCESS)
    fail(flag, "CVodeInit");
  if ((flag = CVodeSetUserData(mem, this)) != CV_SUCCESS) fail(flag, "CVodeSetUserData");
  // Scalar tolerances, as CVodeSStolerances, in one pass over y instead of CVODE's four.
  if ((flag = CVodeWFtolerances(mem, &PlantIntegrator::error_weights)) != CV_SUCCESS)
    fail(flag, "CVodeWFtolerances");
  if ((flag = CVodeSetLinearSolver(mem, solver_.get(), matrix_.get())) != CVLS_SUCCESS)
    fail(flag, "CVodeSetLinearSolver");
  if ((flag = CVodeSetJacFn(mem, &PlantIntegrator::jacobian)) != CVLS_SUCCESS)
    fail(flag, "CVodeSetJacFn");
  if ((flag = CVodeSetMaxNumSteps(mem, options_.max_steps)) != CV_SUCCESS)
    fail(flag, "CVodeSetMaxNumSteps");
  if (params_.load.kind == LoadKind::StepAtAngle) {
    if ((flag = CVodeRootInit(mem, 1, &PlantIntegrator::root)) != CV_SUCCESS)
      fail(flag, "CVodeRootInit");
    // After the step the root function is a nonzero constant; that is intended.
    if ((flag = CVodeSetNoInactiveRootWarn(mem)) != CV_SUCCESS)
      fail(flag, "CVodeSetNoInactiveRootWarn");
  }
  // CVODE's linear-solver interface allocates its saved Jacobian at the first solve; a short
  // solve here keeps that at setup (its outcome does not matter: reset() starts afresh).
  reset(PlantState{}, 0.0);
  double reached = 0.0;
  CVodeSetStopTime(mem, kWarmUpTime);
  CVode(mem, kWarmUpTime, y_.get(), &reached, CV_NORMAL);
  reset(PlantState{}, 0.0);
}

void PlantIntegrator::reset(const PlantState& initial, double t0,
                            const PlantInputs& inputs) noexcept {
  const StateVector y0 = to_vector(initial);
  double* y = NV_DATA_S(y_.get());
  for (std::size_t k = 0; k < kStateSize; ++k) y[k] = y0[k];
  t_ = t0;
  inputs_ = inputs;
  inputs_.load_stepped = false;
  const LoadParams& load = params_.load;
  if (load.kind == LoadKind::StepAtTime) inputs_.load_stepped = load.step_time_s <= t0;
  if (load.kind == LoadKind::StepAtAngle)
    inputs_.load_stepped = initial.angle_rad == load.step_angle_rad;
  last_error_[0] = '\0';
  response_on_ = false;  // y_ holds the plant's state: nothing to fold
  fold();
  // CVodeReInit cannot fail here: the memory was initialized in the constructor.
  CVodeReInit(cvode_.get(), t_, y_.get());
  finished_ = IntegratorStats{};
  restart_pending_ = false;
}

void PlantIntegrator::set_voltage(double voltage_v) noexcept {
  if (inputs_.drive_enabled && inputs_.voltage_v == voltage_v) return;
  const bool driving = inputs_.drive_enabled;
  inputs_.drive_enabled = true;
  inputs_.voltage_v = voltage_v;
  // A step while driving is the voltage response's; from a disabled bridge it is a restart.
  if (response_on_ && driving) {
    rebase_pending_ = true;
  } else {
    restart_pending_ = true;
  }
}

void PlantIntegrator::disable_drive() noexcept {
  if (!inputs_.drive_enabled) return;
  inputs_.drive_enabled = false;
  restart_pending_ = true;
}

void PlantIntegrator::set_brake_command(double torque_nm) noexcept {
  if (inputs_.brake_command_nm == torque_nm) return;
  inputs_.brake_command_nm = torque_nm;
  restart_pending_ = true;
}

void PlantIntegrator::set_params(const PlantParams& params) {
  validate(params, "plant");
  if (params.load.kind != params_.load.kind)
    check::fail("plant", "load.kind", "cannot change after construction");
  fold();  // the response so far is the old parameters'
  params_ = params;
  response_.configure(params_);
  restart_pending_ = true;
}

void PlantIntegrator::advance_to(double t, Landing landing) {
  if (!(t >= t_)) {
    throw std::invalid_argument("PlantIntegrator::advance_to: t = " + std::to_string(t) +
                                " s lies before the current time " + std::to_string(t_) + " s");
  }
  void* mem = cvode_.get();
  const LoadParams& load = params_.load;
  while (t_ < t) {
    const bool time_step_pending = load.kind == LoadKind::StepAtTime && !inputs_.load_stepped;
    const bool time_step_due = time_step_pending && load.step_time_s <= t;
    double target = t;
    if (time_step_due) target = load.step_time_s;  // > t_: reset() applies a step due at t0
    if (target - t_ <= kNegligibleGap * std::max(std::abs(t_), std::abs(target))) {
      // Closer than CVODE can resolve (CV_TOO_CLOSE): the state cannot change measurably.
      t_ = target;
      restart_pending_ = true;  // CVODE's own time stays behind: restart it at t_
    } else {
      double internal = t_;
      if (!restart_pending_ && rebase_pending_) {
        // The new voltage acts from t_: CVODE must not have stepped past t_ on the old one.
        CVodeGetCurrentTime(mem, &internal);
        if (internal == t_) {
          response_.rebase(t_, inputs_.voltage_v);
          rebase_pending_ = false;
        } else {
          restart_pending_ = true;
        }
      }
      if (restart_pending_) restart();
      CVodeGetCurrentTime(mem, &internal);
      const bool roots_active = load.kind == LoadKind::StepAtAngle && !inputs_.load_stepped;
      if (internal >= target && !roots_active) {
        // CVODE has stepped to or past target already: its dense output there is all that
        // CVode() would return, without CVode()'s own overhead.
        const int flag = CVodeGetDky(mem, target, 0, y_.get());
        if (flag != CV_SUCCESS) fail(flag, "CVodeGetDky");
      } else {
        if (internal < target) {
          // Never step across a discontinuity: stop exactly at a load step or where the caller
          // changes the inputs; otherwise only the next known discontinuity bounds the steps.
          double stop = target;
          if (!time_step_due && landing == Landing::Interpolated)
            stop = time_step_pending ? load.step_time_s : kNoStop;
          const int flag = CVodeSetStopTime(mem, stop);
          if (flag != CV_SUCCESS) fail(flag, "CVodeSetStopTime");
        }
        double reached = t_;
        const int flag = CVode(mem, target, y_.get(), &reached, CV_NORMAL);
        if (flag < 0) fail(flag, "CVode");
        if (flag == CV_ROOT_RETURN) {  // θ crossed step_angle_rad: the load steps here
          t_ = reached;
          update_state();
          inputs_.load_stepped = true;
          restart_pending_ = true;
          ++finished_.roots;
          continue;
        }
      }
      t_ = target;  // landed exactly, or interpolated there
    }
    update_state();
    if (time_step_due) {
      inputs_.load_stepped = true;
      restart_pending_ = true;
    }
  }
}

void PlantIntegrator::update_state() noexcept {
  const double* y = NV_DATA_S(y_.get());
  if (!response_on_) {
    for (std::size_t k = 0; k < kStateSize; ++k) state_[k] = y[k];
    return;
  }
  plant_state(t_, y, state_);
}

void PlantIntegrator::plant_state(double t, const double* y, StateVector& out,
                                  std::array<double, 3>* rate) const noexcept {
  std::array<double, 3> g{}, g_rate{};
  response_.at(t, g, g_rate);
  for (std::size_t k = 0; k < kStateSize; ++k) out[k] = y[k];
  out[kAngle] += g[0];
  out[kSpeed] += g[1];
  out[kCurrent] += g[2];
  if (rate != nullptr) *rate = g_rate;
}

void PlantIntegrator::fold() noexcept {
  update_state();
  double* y = NV_DATA_S(y_.get());
  for (std::size_t k = 0; k < kStateSize; ++k) y[k] = state_[k];
  response_.reset(t_, inputs_.voltage_v);
  response_on_ = options_.voltage_response && inputs_.drive_enabled && response_.available();
  rebase_pending_ = false;
}

PlantState PlantIntegrator::state() const noexcept {
  return to_state(state_);
}

void PlantIntegrator::restart() noexcept {
  collect_counters(finished_);
  ++finished_.restarts;
  fold();
  // CVodeReInit cannot fail here: the memory was initialized in the constructor.
  CVodeReInit(cvode_.get(), t_, y_.get());
  restart_pending_ = false;
}

void PlantIntegrator::collect_counters(IntegratorStats& into) const noexcept {
  void* mem = cvode_.get();
  long v = 0;
  if (CVodeGetNumSteps(mem, &v) == CV_SUCCESS) into.steps += v;
  if (CVodeGetNumRhsEvals(mem, &v) == CV_SUCCESS) into.rhs_evals += v;
  if (CVodeGetNumJacEvals(mem, &v) == CVLS_SUCCESS) into.jac_evals += v;
  if (CVodeGetNumLinSolvSetups(mem, &v) == CV_SUCCESS) into.linear_setups += v;
  if (CVodeGetNumErrTestFails(mem, &v) == CV_SUCCESS) into.error_test_failures += v;
  if (CVodeGetNumNonlinSolvConvFails(mem, &v) == CV_SUCCESS) into.convergence_failures += v;
}

IntegratorStats PlantIntegrator::stats() const noexcept {
  IntegratorStats s = finished_;
  collect_counters(s);
  return s;
}

void PlantIntegrator::fail(int flag, const char* call) const {
  char* name = CVodeGetReturnFlagName(flag);
  std::string message = std::string(call) + " failed (integrating from t = ";
  char when[32];
  std::snprintf(when, sizeof when, "%.9g s)", t_);
  message += when;
  message += ": ";
  message += name != nullptr ? name : "unknown flag";
  message += " (" + std::to_string(flag) + ")";
  std::free(name);
  if (last_error_[0] != '\0') message += std::string(": ") + last_error_.data();
  throw SimulationError(flag, message);
}

int PlantIntegrator::rhs(double t, N_Vector y, N_Vector ydot, void* self) noexcept {
  const auto* me = static_cast<const PlantIntegrator*>(self);
  double* out = NV_DATA_S(ydot);
  if (me->response_on_) {
    // f at the plant's state x̃ + g(t), less ġ (voltage_response.hpp)
    StateVector plant{};
    std::array<double, 3> rate{};
    me->plant_state(t, NV_DATA_S(y), plant, &rate);
    plant_rhs(me->params_, me->inputs_, plant.data(), out);
    out[kAngle] -= rate[0];
    out[kSpeed] -= rate[1];
    out[kCurrent] -= rate[2];
  } else {
    plant_rhs(me->params_, me->inputs_, NV_DATA_S(y), out);
  }
  for (std::size_t k = 0; k < kStateSize; ++k) {
    if (!std::isfinite(out[k])) return 1;  // recoverable: CVODE retries with a smaller step
  }
  return 0;
}

int PlantIntegrator::error_weights(N_Vector y, N_Vector weights, void* self) noexcept {
  const auto* me = static_cast<const PlantIntegrator*>(self);
  const double* in = NV_DATA_S(y);
  double* out = NV_DATA_S(weights);
  StateVector plant{};
  if (me->response_on_) {
    // Relative to the plant's state, not to x̃ (CVODE asks at its current time t_n).
    double t = me->t_;
    CVodeGetCurrentTime(me->cvode_.get(), &t);
    me->plant_state(t, in, plant);
    in = plant.data();
  }
  // w = 1/(rtol |y| + atol), the operations of CVODE's own scalar-tolerance weights; atol > 0
  // keeps every weight finite and positive.
  for (std::size_t k = 0; k < kStateSize; ++k)
    out[k] = 1.0 / (me->options_.rtol * std::abs(in[k]) + me->options_.atol);
  return 0;
}

int PlantIntegrator::jacobian(double t, N_Vector y, N_Vector, SUNMatrix jac, void* self, N_Vector,
                              N_Vector, N_Vector) noexcept {
  const auto* me = static_cast<const PlantIntegrator*>(self);
  if (me->response_on_) {
    // x = x̃ + g(t) with g independent of x̃: ∂f/∂x̃ is ∂f/∂x at the plant's state.
    StateVector plant{};
    me->plant_state(t, NV_DATA_S(y), plant);
    plant_jacobian(me->params_, me->inputs_, plant.data(), SUNDenseMatrix_Data(jac));
    return 0;
  }
  // SUNDIALS dense matrices are column-major and contiguous, the layout plant_jacobian writes.
  plant_jacobian(me->params_, me->inputs_, NV_DATA_S(y), SUNDenseMatrix_Data(jac));
  return 0;
}

int PlantIntegrator::root(double t, N_Vector y, double* g, void* self) noexcept {
  const auto* me = static_cast<const PlantIntegrator*>(self);
  double angle = NV_DATA_S(y)[kAngle];
  if (me->response_on_) {
    std::array<double, 3> response{}, rate{};
    me->response_.at(t, response, rate);
    angle += response[0];
  }
  g[0] = me->inputs_.load_stepped ? 1.0 : angle - me->params_.load.step_angle_rad;
  return 0;
}

void PlantIntegrator::error_handler(int code, const char* module, const char* function,
                                    char* message, void* self) noexcept {
  if (code >= 0) return;  // warnings are not failures
  auto* me = static_cast<PlantIntegrator*>(self);
  std::snprintf(me->last_error_.data(), me->last_error_.size(), "[%s] %s: %s",
                module != nullptr ? module : "CVODE", function != nullptr ? function : "?",
                message != nullptr ? message : "");
}

}  // namespace predstop::sim
