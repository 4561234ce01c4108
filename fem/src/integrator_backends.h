#pragma once
// Factories of the built-in integrators (private to the library; the registry names them).

#include <memory>
#include <string_view>

#include "softcut/fem/integrator.h"

namespace softcut::fem::detail {

std::unique_ptr<Integrator> make_linearized_backward_euler(const IntegratorOptions& options);
std::unique_ptr<Integrator> make_newton_backward_euler(const IntegratorOptions& options);
std::unique_ptr<Integrator> make_quasi_static(const IntegratorOptions& options);
std::unique_ptr<Integrator> make_symplectic_euler(const IntegratorOptions& options);
std::unique_ptr<Integrator> make_central_difference(const IntegratorOptions& options);
std::unique_ptr<Integrator> make_sundials_arkode(const IntegratorOptions& options);

// Throws std::invalid_argument naming `integrator` unless dt is finite and > 0.
void check_time_step(std::string_view integrator, double dt);

}  // namespace softcut::fem::detail
