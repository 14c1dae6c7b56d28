#pragma once
//! \file integrator.hpp
//! The plant on SUNDIALS CVODE: BDF with Newton iteration, a dense direct linear solver and the
//! analytic Jacobian of plant.hpp. Inputs are piecewise constant; every change of input is a
//! discontinuity of f, so advance_to() stops exactly there (CVodeSetStopTime) and restarts the
//! method (CVodeReInit) before integrating on — except the drive's voltage steps while it drives
//! (one per sample): with IntegratorOptions::voltage_response, CVODE integrates x̃ = x − g and the
//! motor's exact response g to the steps (voltage_response.hpp) is added back, so a new voltage
//! only rebases g and the method goes on with its order and step (≈ 3 steps per 1 ms sample on
//! `paper` instead of ≈ 18 after a restart each). Any other change folds g into the state and
//! restarts as before. A StepAtTime load step is a scheduled stop, a
//! StepAtAngle load step is found by CVODE's root-finding on θ − θ_step. Output times inside a
//! stretch of constant inputs need no stop: CVODE steps past them and interpolates its dense
//! output (Landing::Interpolated). All SUNDIALS memory is allocated by the constructor; reset(),
//! the setters and advance_to() never allocate.

#include <array>
#include <cstdint>
#include <string>

#include "predstop/sim/paper.hpp"
#include "predstop/sim/plant.hpp"
#include "predstop/sim/sundials.hpp"
#include "predstop/sim/voltage_response.hpp"

namespace predstop::sim {

struct IntegratorOptions {
  double rtol{paper::rtol};            //!< CVODE relative tolerance [1]
  double atol{paper::atol};            //!< CVODE absolute tolerance, every state in SI units
  long max_steps{paper::max_steps};    //!< internal steps allowed per stop-to-stop segment (mxstep)
  //! Carry the motor's exact response to each voltage step analytically (voltage_response.hpp)
  //! instead of restarting CVODE at each one; false: restart at every voltage step.
  bool voltage_response{true};
};

//! Throws ConfigError naming the first bad field as "<prefix>.<field>: …".
void validate(const IntegratorOptions& options, const std::string& prefix = "integrator");

//! How advance_to() reaches its time.
enum class Landing : std::uint8_t {
  Exact,         //!< CVODE stops at t (CVodeSetStopTime): use when the inputs change at t
  Interpolated,  //!< CVODE may step past t; the state at t comes from its dense output
};

//! CVODE counters summed over every restart.
struct IntegratorStats {
  long steps{0};                //!< internal steps
  long rhs_evals{0};            //!< right-hand side evaluations
  long jac_evals{0};            //!< analytic Jacobian evaluations
  long linear_setups{0};        //!< LU factorizations
  long error_test_failures{0};  //!< rejected steps (local error test)
  long convergence_failures{0}; //!< nonlinear (Newton) convergence failures
  long restarts{0};             //!< CVodeReInit calls at discontinuities
  long roots{0};                //!< root-finding events (angle-triggered load steps)
};

class PlantIntegrator {
 public:
  //! Validates params (prefix "plant") and options (prefix "integrator") and allocates everything.
  PlantIntegrator(const PlantParams& params, const IntegratorOptions& options);
  PlantIntegrator(const PlantIntegrator&) = delete;
  PlantIntegrator& operator=(const PlantIntegrator&) = delete;
  ~PlantIntegrator() = default;

  //! Restart at time t0 from `initial` with `inputs` (default: drive enabled at 0 V, no brake
  //! command) and zeroed statistics. The load step counts as happened if it is due at t0 (its
  //! flag in `inputs` is ignored).
  void reset(const PlantState& initial, double t0 = 0.0,
             const PlantInputs& inputs = PlantInputs{}) noexcept;

  //! Terminal voltage V [V] from now on (enables the drive).
  void set_voltage(double voltage_v) noexcept;
  //! Disable the drive from now on: the bridge follows the back-EMF (V = K_e ω).
  void disable_drive() noexcept;
  //! Commanded brake level T_cmd [N·m] from now on; T_b follows with the lag τ_b.
  void set_brake_command(double torque_nm) noexcept;
  //! New plant parameters from now on, the state kept (e.g. brake fade or a load change between
  //! two moves). Validates (ConfigError, prefix "plant"); the load kind must stay the same.
  void set_params(const PlantParams& params);

  //! Integrate to t >= time(); load steps in between are always landed on exactly. Throws
  //! SimulationError (flag name, number and CVODE's message) on a CVODE failure, e.g.
  //! CV_TOO_MUCH_WORK once max_steps are spent without reaching t.
  void advance_to(double t, Landing landing = Landing::Exact);

  double time() const noexcept { return t_; }
  //! State at time(), indexed by StateIndex.
  const double* y() const noexcept { return state_.data(); }
  double y(StateIndex i) const noexcept { return y()[i]; }
  PlantState state() const noexcept;
  const PlantInputs& inputs() const noexcept { return inputs_; }
  const PlantParams& params() const noexcept { return params_; }
  IntegratorStats stats() const noexcept;

 private:
  static int rhs(double t, N_Vector y, N_Vector ydot, void* self) noexcept;
  static int error_weights(N_Vector y, N_Vector weights, void* self) noexcept;
  static int jacobian(double t, N_Vector y, N_Vector fy, SUNMatrix jac, void* self, N_Vector,
                      N_Vector, N_Vector) noexcept;
  static int root(double t, N_Vector y, double* g, void* self) noexcept;
  static void error_handler(int code, const char* module, const char* function, char* message,
                            void* self) noexcept;

  void restart() noexcept;
  // The state at t_ (CVODE's plus the voltage response) into state_.
  void update_state() noexcept;
  // CVODE's state becomes the plant's state at t_ and the voltage response restarts there.
  void fold() noexcept;
  // x = x̃ + g(t): CVODE's state `y` at t plus the voltage response g of (θ, ω, i); its ġ into
  // `rate` when given. Only while response_on_.
  void plant_state(double t, const double* y, StateVector& out,
                   std::array<double, 3>* rate = nullptr) const noexcept;
  void collect_counters(IntegratorStats& into) const noexcept;
  [[noreturn]] void fail(int flag, const char* call) const;

  PlantParams params_;
  IntegratorOptions options_;
  PlantInputs inputs_{};
  double t_{0.0};
  bool restart_pending_{true};
  // The voltage response (voltage_response.hpp): in use over this stretch, and a new voltage to
  // take up at t_ without a restart.
  VoltageResponse response_{};
  bool response_on_{false};
  bool rebase_pending_{false};
  StateVector state_{};  // the plant's state at t_
  IntegratorStats finished_{};  // counters of the segments before the last restart
  std::array<char, 512> last_error_{};
  // Creation order; destroyed in reverse (CVODE memory first, context last).
  sundials::Context context_;
  sundials::Vector y_;
  sundials::Matrix matrix_;
  sundials::LinearSolver solver_;
  sundials::CvodeMemory cvode_;
};

}  // namespace predstop::sim
