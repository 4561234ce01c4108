#include "softcut/fem/linear_solver.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>

#include "linear_solver_backends.h"

namespace softcut::fem {
namespace {

struct Registry {
  std::mutex mutex;
  std::map<std::string, LinearSolverFactory, std::less<>> factories{
      {"cholmod", detail::make_cholmod_solver},
      {"eigen-ldlt", detail::make_eigen_ldlt_solver},
      {"pcg-jacobi", detail::make_pcg_jacobi_solver},
      {"pcg-ic", detail::make_pcg_incomplete_cholesky_solver},
      {"pcg-factor", detail::make_pcg_constant_factor_solver},
  };
};

Registry& registry() {
  static Registry instance;
  return instance;
}

}  // namespace

std::unique_ptr<LinearSolver> make_linear_solver(std::string_view name,
                                                 const LinearSolverOptions& options) {
  LinearSolverFactory factory;
  {
    Registry& r = registry();
    const std::lock_guard lock(r.mutex);
    const auto found = r.factories.find(name);
    if (found != r.factories.end()) factory = found->second;
  }
  if (!factory) {
    std::string known;
    for (const std::string& n : linear_solver_names()) known += (known.empty() ? "" : ", ") + n;
    throw std::invalid_argument("make_linear_solver: unknown solver '" + std::string(name) +
                                "' (known: " + known + ")");
  }
  if (!(options.relative_tolerance > 0.0) || options.max_iterations < 0)
    throw std::invalid_argument("make_linear_solver: relative_tolerance must be > 0 and "
                                "max_iterations >= 0");
  return factory(options);
}

void register_linear_solver(const std::string& name, LinearSolverFactory factory) {
  if (!factory) throw std::invalid_argument("register_linear_solver: empty factory for " + name);
  Registry& r = registry();
  const std::lock_guard lock(r.mutex);
  r.factories[name] = std::move(factory);
}

std::vector<std::string> linear_solver_names() {
  Registry& r = registry();
  const std::lock_guard lock(r.mutex);
  std::vector<std::string> names;
  for (const auto& entry : r.factories) names.push_back(entry.first);
  return names;
}

namespace detail {

double checked_relative_residual(const char* solver, const SparseMatrix& matrix,
                                 const Eigen::VectorXd& rhs, const Eigen::VectorXd& solution) {
  if (!solution.allFinite())
    throw LinearSolverError(std::string(solver) + ": the solution is not finite");
  const double rhs_norm = rhs.norm();
  const double residual = (rhs - matrix * solution).norm();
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
