#include "softcut/fem/integrator.h"

#include <map>
#include <mutex>

#include "integrator_backends.h"

namespace softcut::fem {
namespace {

struct Registry {
  std::mutex mutex;
  std::map<std::string, IntegratorFactory, std::less<>> factories{
      {"backward-euler", detail::make_linearized_backward_euler},
      {"backward-euler-newton", detail::make_newton_backward_euler},
      {"quasi-static", detail::make_quasi_static},
      {"symplectic-euler", detail::make_symplectic_euler},
      {"central-difference", detail::make_central_difference},
      {"sundials-arkode", detail::make_sundials_arkode},
  };
};

Registry& registry() {
  static Registry instance;
  return instance;
}

}  // namespace

std::unique_ptr<Integrator> make_integrator(std::string_view name, const IntegratorOptions& options) {
  IntegratorFactory factory;
  {
    Registry& r = registry();
    const std::lock_guard lock(r.mutex);
    const auto found = r.factories.find(name);
    if (found != r.factories.end()) factory = found->second;
  }
  if (!factory) {
    std::string known;
    for (const std::string& n : integrator_names()) known += (known.empty() ? "" : ", ") + n;
    throw std::invalid_argument("make_integrator: unknown integrator '" + std::string(name) +
                                "' (known: " + known + ")");
  }
  if (!(options.newton_tolerance > 0.0) || options.max_newton_iterations < 1)
    throw std::invalid_argument("make_integrator: newton_tolerance must be > 0 and "
                                "max_newton_iterations >= 1");
  return factory(options);
}

void register_integrator(const std::string& name, IntegratorFactory factory) {
  if (!factory) throw std::invalid_argument("register_integrator: empty factory for " + name);
  Registry& r = registry();
  const std::lock_guard lock(r.mutex);
  r.factories[name] = std::move(factory);
}

std::vector<std::string> integrator_names() {
  Registry& r = registry();
  const std::lock_guard lock(r.mutex);
  std::vector<std::string> names;
  for (const auto& entry : r.factories) names.push_back(entry.first);
  return names;
}

namespace detail {

void check_time_step(std::string_view integrator, double dt) {
  if (!(dt > 0.0) || !std::isfinite(dt))
    throw std::invalid_argument(std::string(integrator) + ": time step must be finite and > 0 (got " +
                                std::to_string(dt) + ")");
}

}  // namespace detail
}  // namespace softcut::fem
