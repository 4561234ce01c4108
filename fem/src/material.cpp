#include "softcut/fem/material.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace softcut::fem {

void validate(const Material& material) {
  const auto fail = [](const std::string& what, double value) {
    std::ostringstream message;
    message << "Material: " << what << " (got " << value << ")";
    throw std::invalid_argument(message.str());
  };
  if (!std::isfinite(material.youngs_modulus) || material.youngs_modulus <= 0.0)
    fail("youngs_modulus must be finite and > 0 Pa", material.youngs_modulus);
  if (!std::isfinite(material.poisson_ratio) || material.poisson_ratio <= -1.0 ||
      material.poisson_ratio >= 0.5)
    fail("poisson_ratio must lie in (-1, 0.5)", material.poisson_ratio);
  if (!std::isfinite(material.density) || material.density <= 0.0)
    fail("density must be finite and > 0 kg/m^3", material.density);
}

LameParameters lame_parameters(const Material& material) {
  validate(material);
  const double e = material.youngs_modulus;
  const double nu = material.poisson_ratio;
  return LameParameters{.mu = e / (2.0 * (1.0 + nu)),
                        .lambda = e * nu / ((1.0 + nu) * (1.0 - 2.0 * nu))};
}

}  // namespace softcut::fem
