#include "softcut/fem/linear_solver.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <stdexcept>
#include <string>

#include "linear_solver_backends.h"
#include "named_factory_registry.h"

namespace softcut::fem {
namespace {

detail::NamedFactoryRegistry<LinearSolverFactory>& registry() {
  static detail::NamedFactoryRegistry<LinearSolverFactory> instance("solver", {
      {"cholmod", detail::make_cholmod_solver},
      {"eigen-ldlt", detail::make_eigen_ldlt_solver},
      {"pcg-jacobi", detail::make_pcg_jacobi_solver},
      {"pcg-ic", detail::make_pcg_incomplete_cholesky_solver},
      {"pcg-factor", detail::make_pcg_constant_factor_solver},
  });
  return instance;
}

}  // namespace

void LinearSystemChange::merge(const LinearSystemChange& later) {
  pattern_changed = pattern_changed || later.pattern_changed;
  all_rows_changed = all_rows_changed || later.all_rows_changed;
  std::vector<int> rows;
  std::set_union(changed_rows.begin(), changed_rows.end(), later.changed_rows.begin(), later.changed_rows.end(),
                 std::back_inserter(rows));
  changed_rows = std::move(rows);
  num_rows = later.num_rows;
}

void LinearSolver::setup_lower_triangle(const SparseMatrix& lower) {
  (void)lower;
  throw std::logic_error(std::string(name()) +
                         ": setup_lower_triangle() on a solver that accepts full storage only "
                         "(ask accepts(SymmetricStorage::lower_triangle) first)");
}

std::unique_ptr<LinearSolver> make_linear_solver(std::string_view name,
                                                 const LinearSolverOptions& options) {
  const LinearSolverFactory factory = registry().find(name, "make_linear_solver");
  if (!(options.relative_tolerance > 0.0) || options.max_iterations < 0)
    throw std::invalid_argument("make_linear_solver: relative_tolerance must be > 0 and "
                                "max_iterations >= 0");
  if (!(options.preconditioner_refresh_growth >= 0.0) || !std::isfinite(options.preconditioner_refresh_growth))
    throw std::invalid_argument("make_linear_solver: preconditioner_refresh_growth must be finite and >= 0 (got " +
                                std::to_string(options.preconditioner_refresh_growth) + ")");
  if (options.num_threads < 0 || options.parallel_min_rows < 0)
    throw std::invalid_argument("make_linear_solver: num_threads and parallel_min_rows must be >= 0 (got " +
                                std::to_string(options.num_threads) + ", " +
                                std::to_string(options.parallel_min_rows) + ")");
  return factory(options);
}

void register_linear_solver(const std::string& name, LinearSolverFactory factory) {
  registry().add(name, std::move(factory), "register_linear_solver");
}

std::vector<std::string> linear_solver_names() { return registry().names(); }

namespace detail {

Eigen::VectorXd symmetric_product(const SparseMatrix& a, SymmetricStorage storage, const Eigen::VectorXd& u) {
  if (storage == SymmetricStorage::full) return a * u;
  return a.selfadjointView<Eigen::Lower>() * u;
}

double checked_relative_residual(const char* solver, const SparseMatrix& matrix, SymmetricStorage storage,
                                 const Eigen::VectorXd& rhs, const Eigen::VectorXd& solution) {
  if (!solution.allFinite())
    throw LinearSolverError(std::string(solver) + ": the solution is not finite");
  const double rhs_norm = rhs.norm();
  const double residual = (rhs - symmetric_product(matrix, storage, solution)).norm();
  return rhs_norm > 0.0 ? residual / rhs_norm : residual;
}

bool PatternMemory::changed(const SparseMatrix& matrix) {
  const auto outer_size = static_cast<std::size_t>(matrix.outerSize()) + 1;
  const auto inner_size = static_cast<std::size_t>(matrix.nonZeros());
  const bool same = outer_.size() == outer_size && inner_.size() == inner_size &&
                    std::equal(outer_.begin(), outer_.end(), matrix.outerIndexPtr()) &&
                    std::equal(inner_.begin(), inner_.end(), matrix.innerIndexPtr());
  if (same) return false;
  outer_.assign(matrix.outerIndexPtr(), matrix.outerIndexPtr() + outer_size);
  inner_.assign(matrix.innerIndexPtr(), matrix.innerIndexPtr() + inner_size);
  return true;
}

}  // namespace detail
}  // namespace softcut::fem
