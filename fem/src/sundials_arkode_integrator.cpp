// sundials-arkode: SUNDIALS ARKODE's ARKStep with its default implicit (DIRK) method, adaptive in
// time, whose Newton systems are solved by softcut's own linear solvers through a custom
// SUNDIALS linear solver.
//
// First-order form, lumped mass M, y = [x; v]:
//   x' = v,   v' = M^-1 (f(x) + f_ext - D v),   D = alpha M + beta K(x),
// constrained dofs: x_c' = d target / dt, v_c' = 0 (v_c stays 0 inside the ODE).
// ARKODE's Newton step solves (I - gamma J) [dx; dv] = [bx; bv], J = [[0, I], [-M^-1 K, -M^-1 D]].
// Eliminating dx = bx + gamma dv gives the SPD system (the Schur complement; notes 5.3):
//   (M + gamma D + gamma^2 K) dv = M bv - gamma K bx,
// which the softcut LinearSolver solves. The SUNDIALS solver is MATRIX_EMBEDDED (it builds its
// own matrix), attached with A = NULL. The assembly writes W = (gamma beta + gamma^2) K straight
// into the system matrix, stored as its lower triangle when the solver accepts it
// (SolverSystemMatrix), and a copy of W is kept for gamma K bx = gamma / (gamma beta + gamma^2) W bx.
//
// Modified Newton: the matrix is assembled and the solver set up (factorised, or its
// preconditioner built) only when needed, with ARKODE's own rule for matrix-based solvers (which
// it does not apply to a matrix-embedded one: its lsetup returns at once): at the first solve,
// when gamma has changed by more than 20 % since the setup, every 20 steps, and after a Newton
// convergence failure (needs_setup). Each solve uses that matrix:
//   (M + gamma_s D_s + gamma_s^2 K_s) dv = M bv - gamma K_s bx,   dx = bx + gamma dv,
// with K_s the stiffness of the setup (kept as W_s = (gamma_s beta + gamma_s^2) K_s). A step then
// costs a few factorisations instead of one per Newton iteration; Newton converges linearly
// instead of quadratically, and a failure sets up afresh.

#include <arkode/arkode_arkstep.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>

#include <cmath>
#include <cstdint>
#include <exception>
#include <stdexcept>
#include <string>

#include "integrator_backends.h"
#include "linear_solver_backends.h"
#include "topology_change_forwarder.h"
#include "softcut/fem/stability_probes.h"
#include "system_matrix.h"

namespace softcut::fem::detail {
namespace {

class ArkodeIntegrator final : public Integrator {
 public:
  explicit ArkodeIntegrator(const IntegratorOptions& options)
      : options_(options), solver_(make_linear_solver(options.linear_solver, options.linear_solver_options)) {
    if (!(options.ode_relative_tolerance > 0.0) || !(options.ode_absolute_tolerance > 0.0))
      throw std::invalid_argument("sundials-arkode: ode tolerances must be > 0");
    if (SUNContext_Create(nullptr, &context_) != 0) throw std::runtime_error("sundials-arkode: SUNContext_Create failed");
  }
  ~ArkodeIntegrator() override {
    release();
    SUNContext_Free(&context_);
  }
  ArkodeIntegrator(const ArkodeIntegrator&) = delete;
  ArkodeIntegrator& operator=(const ArkodeIntegrator&) = delete;

  std::string_view name() const override { return "sundials-arkode"; }
  // The ODE state has the old size: the next step starts ARKODE afresh.
  void notify_topology_change(bool pattern_changed) override {
    topology_changes_.note(pattern_changed);  // reaches the solver with its rows at the next setup
    release();
    system_matrix_.reset();
    setup_stiffness_ = SparseMatrix();
    damping_stiffness_ = SparseMatrix();
    damping_pattern_id_ = 0;
    warm_start_.resize(0);
    last_positions_.resize(0);
    last_velocities_.resize(0);
  }
  const LinearSolver* linear_solver() const override { return solver_.get(); }
  // In full whatever the solver was given (SolverSystemMatrix::full).
  const SparseMatrix* last_system_matrix() const override {
    return solver_->counters().numeric_factorizations > 0 ? system_matrix_.full() : nullptr;
  }

  StepReport step(const FemSystem& system, FemState& state, double dt) override {
    check_time_step(name(), dt);
    if (system.mass().model() != MassModel::lumped)
      throw std::invalid_argument("sundials-arkode: needs the lumped mass model");
    const auto n = static_cast<sunindextype>(state.positions.size());
    const bool continuing = memory_ != nullptr && system_ == &system && state_vector_size_ == 2 * n &&
                            last_time_ == state.time && last_positions_ == state.positions &&
                            last_velocities_ == state.velocities;
    system_ = &system;
    // Iterative solvers thread their products like the system's assembly (LinearSolverOptions).
    solver_->set_default_num_threads(system.assembler().num_threads());
    if (!continuing) start(state);

    StepReport report;
    step_report_ = &report;
    long newton_before = 0;
    ARKStepGetNumNonlinSolvIters(memory_, &newton_before);
    const double target_time = state.time + dt;
    ARKStepSetStopTime(memory_, target_time);
    double reached = state.time;
    pending_error_ = nullptr;
    arkode_message_.clear();
    const int flag = ARKStepEvolve(memory_, target_time, y_, &reached, ARK_NORMAL);
    step_report_ = nullptr;
    if (pending_error_) {
      release();
      std::rethrow_exception(pending_error_);
    }
    if (flag < 0) {
      release();
      throw SimulationDiverged("sundials-arkode: ARKStepEvolve failed with flag " + std::to_string(flag) +
                               " at t = " + std::to_string(reached) +
                               ": " + arkode_message_);
    }
    long newton_after = 0;
    ARKStepGetNumNonlinSolvIters(memory_, &newton_after);
    report.newton_iterations = static_cast<int>(newton_after - newton_before);

    FemState next = state;
    const double* y = N_VGetArrayPointer_Serial(y_);
    next.positions = Eigen::Map<const Eigen::VectorXd>(y, n);
    next.velocities = Eigen::Map<const Eigen::VectorXd>(y + n, n);
    // Constrained nodes: exactly on their targets, velocity the difference quotient of the step.
    const auto& constraints = system.constraints();
    for (NodeId node : constraints.constrained_nodes()) {
      const Vec3 from = constraints.target_position(system.mesh(), node, state.time);
      const Vec3 to = constraints.target_position(system.mesh(), node, target_time);
      next.positions.segment<3>(3 * static_cast<Eigen::Index>(node)) = to;
      next.velocities.segment<3>(3 * static_cast<Eigen::Index>(node)) = (to - from) / dt;
    }
    next.time = target_time;
    check_finite(next, "sundials-arkode step at t = " + std::to_string(state.time));
    state = std::move(next);
    last_positions_ = state.positions;
    last_velocities_ = state.velocities;
    last_time_ = state.time;
    return report;
  }

 private:
  void release() {
    if (memory_ != nullptr) ARKStepFree(&memory_);
    if (linear_solver_ != nullptr) {
      SUNLinSolFreeEmpty(linear_solver_);
      linear_solver_ = nullptr;
    }
    if (y_ != nullptr) {
      N_VDestroy(y_);
      y_ = nullptr;
    }
    memory_ = nullptr;
    state_vector_size_ = 0;
  }

  void start(const FemState& state) {
    release();
    setup_stiffness_ = SparseMatrix();  // ARKODE's counters start again: so does the setup rule
    const auto n = static_cast<sunindextype>(state.positions.size());
    state_vector_size_ = 2 * n;
    y_ = N_VNew_Serial(2 * n, context_);
    double* y = N_VGetArrayPointer_Serial(y_);
    Eigen::Map<Eigen::VectorXd>(y, n) = state.positions;
    Eigen::Map<Eigen::VectorXd> velocities(y + n, n);
    velocities = state.velocities;
    for (int dof : system_->constraints().constrained_dofs()) velocities(dof) = 0.0;

    memory_ = ARKStepCreate(nullptr, &ArkodeIntegrator::implicit_rhs, state.time, y_, context_);
    if (memory_ == nullptr) throw std::runtime_error("sundials-arkode: ARKStepCreate failed");
    ARKStepSetUserData(memory_, this);
    // ARKODE's messages go into the exception step() throws, not to stderr.
    ARKStepSetErrHandlerFn(memory_, &ArkodeIntegrator::keep_error_message, this);
    ARKStepSStolerances(memory_, options_.ode_relative_tolerance, options_.ode_absolute_tolerance);
    ARKStepSetMaxNumSteps(memory_, 100000);

    linear_solver_ = SUNLinSolNewEmpty(context_);
    linear_solver_->content = this;
    linear_solver_->ops->gettype = [](SUNLinearSolver) { return SUNLINEARSOLVER_MATRIX_EMBEDDED; };
    linear_solver_->ops->getid = [](SUNLinearSolver) { return SUNLINEARSOLVER_CUSTOM; };
    // ARKODE never calls the setup of a matrix-embedded solver (arkLsSetup returns at once): the
    // solve decides when to set up (needs_setup).
    linear_solver_->ops->setup = [](SUNLinearSolver, SUNMatrix) { return SUNLS_SUCCESS; };
    linear_solver_->ops->solve = &ArkodeIntegrator::linear_solve;
    linear_solver_->ops->lastflag = [](SUNLinearSolver solver) {
      return static_cast<sunindextype>(static_cast<ArkodeIntegrator*>(solver->content)->last_linear_flag_);
    };
    linear_solver_->ops->free = nullptr;  // released by release()
    if (ARKStepSetLinearSolver(memory_, linear_solver_, nullptr) != 0)
      throw std::runtime_error("sundials-arkode: ARKStepSetLinearSolver failed");
    last_time_ = state.time;
  }

  static void keep_error_message(int, const char* module, const char* function, char* message, void* user_data) {
    static_cast<ArkodeIntegrator*>(user_data)->arkode_message_ =
        std::string(module) + "::" + function + ": " + message;
  }

  // v' = M^-1 (f + f_ext - D v) on free dofs; x' = v, and x_c' = d target / dt.
  static int implicit_rhs(double t, N_Vector y_vector, N_Vector ydot_vector, void* user_data) {
    auto* self = static_cast<ArkodeIntegrator*>(user_data);
    try {
      // A non-finite trial state is a recoverable failure: ARKODE retries with a smaller step.
      return self->evaluate_rhs(t, y_vector, ydot_vector) ? 0 : 1;
    } catch (...) {
      self->pending_error_ = std::current_exception();
      return -1;  // unrecoverable: ARKStepEvolve returns and step() rethrows
    }
  }

  bool evaluate_rhs(double t, N_Vector y_vector, N_Vector ydot_vector) {
    const FemSystem& system = *system_;
    const auto n = static_cast<Eigen::Index>(system.num_dofs());
    const Eigen::Map<const Eigen::VectorXd> x(N_VGetArrayPointer_Serial(y_vector), n);
    const Eigen::Map<const Eigen::VectorXd> v(N_VGetArrayPointer_Serial(y_vector) + n, n);
    Eigen::Map<Eigen::VectorXd> x_rate(N_VGetArrayPointer_Serial(ydot_vector), n);
    Eigen::Map<Eigen::VectorXd> v_rate(N_VGetArrayPointer_Serial(ydot_vector) + n, n);
    if (!x.allFinite() || !v.allFinite()) return false;
    const Eigen::VectorXd positions = x;
    Eigen::VectorXd force = system.external_forces() - system.damping().mass_coefficient * system.mass().apply(v);
    if (system.damping().stiffness_coefficient > 0.0) {
      // beta K v from the element matrices (assemble_weighted_tangent); the matrix beta K is not
      // read, so it is stored as its lower triangle, the smaller.
      const StiffnessPattern& pattern = system.assembler().pattern();
      if (damping_pattern_id_ != pattern.pattern_id()) {
        damping_stiffness_ = pattern.make_matrix(SymmetricStorage::lower_triangle);
        damping_pattern_id_ = pattern.pattern_id();
      }
      system.assembler().assemble_weighted_tangent(positions, v, StiffnessMode::warped,
                                                   system.damping().stiffness_coefficient, forces_,
                                                   SymmetricStorage::lower_triangle, damping_stiffness_,
                                                   damping_force_);
      force -= damping_force_;
    } else {
      system.assembler().assemble_forces(positions, forces_);
    }
    force += forces_.forces;
    x_rate = v;
    v_rate = system.free_inverse_lumped_mass().cwiseProduct(force);
    if (step_report_ != nullptr) step_report_->inverted_tets = forces_.inverted_tets;
    const auto& constraints = system.constraints();
    constexpr double kDifference = 1e-7;  // relative step of the central difference of the targets
    const double delta = kDifference * std::max(1.0, std::abs(t));
    for (NodeId node : constraints.constrained_nodes()) {
      const Vec3 rate = (constraints.target_position(system.mesh(), node, t + delta) -
                         constraints.target_position(system.mesh(), node, t - delta)) / (2.0 * delta);
      x_rate.segment<3>(3 * static_cast<Eigen::Index>(node)) = rate;
      v_rate.segment<3>(3 * static_cast<Eigen::Index>(node)).setZero();
    }
    return v_rate.allFinite();
  }

  static int linear_solve(SUNLinearSolver solver, SUNMatrix, N_Vector solution, N_Vector rhs, double) {
    auto* self = static_cast<ArkodeIntegrator*>(solver->content);
    try {
      self->solve_newton_system(solution, rhs);
      self->last_linear_flag_ = SUNLS_SUCCESS;
    } catch (...) {
      self->pending_error_ = std::current_exception();
      self->last_linear_flag_ = SUNLS_PACKAGE_FAIL_UNREC;
    }
    return self->last_linear_flag_;
  }

  // ARKODE's time, gamma and current Newton iterate.
  struct NewtonData {
    double t = 0.0;
    double gamma = 0.0;
    N_Vector iterate = nullptr;
  };
  NewtonData newton_data() const {
    NewtonData data;
    N_Vector predicted = nullptr, stage_rhs = nullptr, stage_data = nullptr;
    void* user_data = nullptr;
    if (ARKStepGetNonlinearSystemData(memory_, &data.t, &predicted, &data.iterate, &stage_rhs, &data.gamma,
                                      &stage_data, &user_data) != 0)
      throw std::runtime_error("sundials-arkode: ARKStepGetNonlinearSystemData failed");
    return data;
  }

  // ARKODE's rule for a matrix-based solver (arkode_ls.c, ARKLS_MSBJ = 20 steps, dgmax 0.2).
  bool needs_setup(double gamma) const {
    if (setup_stiffness_.rows() == 0) return true;
    long steps = 0, convergence_failures = 0;
    ARKStepGetNumSteps(memory_, &steps);
    ARKStepGetNumNonlinSolvConvFails(memory_, &convergence_failures);
    return std::abs(gamma / setup_gamma_ - 1.0) > kMaxGammaChange || steps >= setup_step_ + kMaxStepsBetweenSetups ||
           convergence_failures > setup_convergence_failures_;
  }
  static constexpr double kMaxGammaChange = 0.2;
  static constexpr long kMaxStepsBetweenSetups = 20;

  // A = M + gamma D + gamma^2 K = (1 + gamma alpha) M + W, W = (gamma beta + gamma^2) K, at the
  // current iterate, set up in the solver; W kept for the solves' gamma K bx.
  void set_up_newton_matrix() {
    const FemSystem& system = *system_;
    const auto& pattern = system.assembler().pattern();
    const NewtonData data = newton_data();
    const auto n = static_cast<Eigen::Index>(system.num_dofs());
    const Eigen::VectorXd positions = Eigen::Map<const Eigen::VectorXd>(N_VGetArrayPointer_Serial(data.iterate), n);
    system_matrix_.prepare(pattern, *solver_);
    const SymmetricStorage storage = system_matrix_.storage();
    SparseMatrix& matrix = system_matrix_.matrix();
    const double alpha = system.damping().mass_coefficient;
    const double beta = system.damping().stiffness_coefficient;
    const double stiffness_weight = data.gamma * beta + data.gamma * data.gamma;
    if (!(stiffness_weight > 0.0))  // ARKODE's gamma (h times a DIRK diagonal coefficient) is > 0
      throw std::runtime_error("sundials-arkode: gamma beta + gamma^2 = " + std::to_string(stiffness_weight) +
                               " is not positive (gamma = " + std::to_string(data.gamma) + ")");
    if (zero_velocity_.size() != n) zero_velocity_.setZero(n);  // W 0: the product is not needed here
    system.assembler().assemble_weighted_tangent(positions, zero_velocity_, system.stiffness_mode(), stiffness_weight,
                                                 forces_, storage, matrix, weighted_stiffness_times_rhs_x_);
    setup_stiffness_ = matrix;  // W_s, before the mass and the constraints
    setup_stiffness_weight_ = stiffness_weight;
    setup_gamma_ = data.gamma;
    ARKStepGetNumSteps(memory_, &setup_step_);
    ARKStepGetNumNonlinSolvConvFails(memory_, &setup_convergence_failures_);
    add_mass(system, 1.0 + data.gamma * alpha, matrix, storage);
    Eigen::VectorXd unused_rhs = Eigen::VectorXd::Zero(n);
    const std::vector<int> constrained = system.constraints().constrained_dofs();
    impose_dirichlet(pattern, constrained, Eigen::VectorXd::Zero(n), matrix, unused_rhs, storage);
    pin_isolated_dofs(pattern, matrix, unused_rhs, storage);
    topology_changes_.forward(system, constrained, *solver_);
    system_matrix_.set_up(*solver_);
  }

  void solve_newton_system(N_Vector solution_vector, N_Vector rhs_vector) {
    const FemSystem& system = *system_;
    const auto& pattern = system.assembler().pattern();
    const NewtonData data = newton_data();
    const auto n = static_cast<Eigen::Index>(system.num_dofs());
    const Eigen::Map<const Eigen::VectorXd> rhs_x(N_VGetArrayPointer_Serial(rhs_vector), n);
    const Eigen::Map<const Eigen::VectorXd> rhs_v(N_VGetArrayPointer_Serial(rhs_vector) + n, n);
    Eigen::Map<Eigen::VectorXd> delta_x(N_VGetArrayPointer_Serial(solution_vector), n);
    Eigen::Map<Eigen::VectorXd> delta_v(N_VGetArrayPointer_Serial(solution_vector) + n, n);
    if (needs_setup(data.gamma)) set_up_newton_matrix();
    const SymmetricStorage storage = system_matrix_.storage();
    // b = M bv - gamma K_s bx = M bv - gamma / w_s W_s bx.
    Eigen::VectorXd b = system.mass().apply(rhs_v) -
                        (data.gamma / setup_stiffness_weight_) * symmetric_product(setup_stiffness_, storage, Eigen::VectorXd(rhs_x));
    // The constraints on b as at the setup (the matrix has them already: imposing again leaves it).
    SparseMatrix& matrix = system_matrix_.matrix();
    const std::vector<int> constrained = system.constraints().constrained_dofs();
    impose_dirichlet(pattern, constrained, Eigen::VectorXd::Zero(n), matrix, b, storage);
    pin_isolated_dofs(pattern, matrix, b, storage);
    if (warm_start_.size() != n) warm_start_.setZero(n);
    const LinearSolveReport solve = solver_->solve(b, warm_start_);
    if (step_report_ != nullptr) {
      step_report_->linear_iterations += solve.iterations;
      step_report_->linear_residual = std::max(step_report_->linear_residual, solve.relative_residual);
      step_report_->converged = step_report_->converged && solve.converged;
    }
    delta_v = warm_start_;
    delta_x = rhs_x + data.gamma * delta_v;
    // Constrained rows of I - gamma J are the identity.
    for (int dof : constrained) {
      delta_x(dof) = rhs_x(dof);
      delta_v(dof) = rhs_v(dof);
    }
  }

  IntegratorOptions options_;
  std::unique_ptr<LinearSolver> solver_;
  TopologyChangeForwarder topology_changes_;
  SUNContext context_ = nullptr;
  void* memory_ = nullptr;
  SUNLinearSolver linear_solver_ = nullptr;
  N_Vector y_ = nullptr;
  sunindextype state_vector_size_ = 0;
  const FemSystem* system_ = nullptr;
  StepReport* step_report_ = nullptr;
  std::exception_ptr pending_error_;
  std::string arkode_message_;
  int last_linear_flag_ = SUNLS_SUCCESS;
  SolverSystemMatrix system_matrix_;                // A
  Eigen::VectorXd weighted_stiffness_times_rhs_x_;  // W 0 (the assembly's product, unused)
  Eigen::VectorXd zero_velocity_;                   // zeros
  SparseMatrix setup_stiffness_;                    // W_s of the last setup
  double setup_stiffness_weight_ = 1.0;             // its gamma_s beta + gamma_s^2
  double setup_gamma_ = 1.0;                        // gamma_s
  long setup_step_ = 0;                             // ARKODE's step count at the setup
  long setup_convergence_failures_ = 0;             // and its Newton convergence failures
  SparseMatrix damping_stiffness_;                  // beta K(x) of the rhs, lower triangle
  std::uint64_t damping_pattern_id_ = 0;            // pattern damping_stiffness_ was made for
  Eigen::VectorXd damping_force_;                   // beta K(x) v
  ElasticForces forces_;
  Eigen::VectorXd warm_start_;
  Eigen::VectorXd last_positions_, last_velocities_;
  double last_time_ = 0.0;
};

}  // namespace

std::unique_ptr<Integrator> make_sundials_arkode(const IntegratorOptions& options) {
  return std::make_unique<ArkodeIntegrator>(options);
}

}  // namespace softcut::fem::detail
