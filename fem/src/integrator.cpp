#include "softcut/fem/integrator.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "integrator_backends.h"
#include "named_factory_registry.h"

namespace softcut::fem {
namespace {

detail::NamedFactoryRegistry<IntegratorFactory>& registry() {
  static detail::NamedFactoryRegistry<IntegratorFactory> instance("integrator", {
      {"backward-euler", detail::make_linearized_backward_euler},
      {"backward-euler-newton", detail::make_newton_backward_euler},
      {"quasi-static", detail::make_quasi_static},
      {"symplectic-euler", detail::make_symplectic_euler},
      {"central-difference", detail::make_central_difference},
      {"sundials-arkode", detail::make_sundials_arkode},
  });
  return instance;
}

}  // namespace

std::unique_ptr<Integrator> make_integrator(std::string_view name, const IntegratorOptions& options) {
  const IntegratorFactory factory = registry().find(name, "make_integrator");
  if (!(options.newton_tolerance > 0.0) || options.max_newton_iterations < 1)
    throw std::invalid_argument("make_integrator: newton_tolerance must be > 0 and "
                                "max_newton_iterations >= 1");
  return factory(options);
}

void register_integrator(const std::string& name, IntegratorFactory factory) {
  registry().add(name, std::move(factory), "register_integrator");
}

std::vector<std::string> integrator_names() { return registry().names(); }

namespace detail {

void check_time_step(std::string_view integrator, double dt) {
  if (!(dt > 0.0) || !std::isfinite(dt))
    throw std::invalid_argument(std::string(integrator) + ": time step must be finite and > 0 (got " +
                                std::to_string(dt) + ")");
}

}  // namespace detail
}  // namespace softcut::fem
