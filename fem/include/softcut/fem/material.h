#pragma once
// Isotropic linear-elastic material in SI units and its Lame parameters.

namespace softcut::fem {

// Young's modulus E [Pa], Poisson ratio nu [-], density rho [kg/m^3].
struct Material {
  double youngs_modulus = 1.0e4;
  double poisson_ratio = 0.45;
  double density = 1000.0;
};

// Lame parameters [Pa]: mu = E / (2 (1 + nu)), lambda = E nu / ((1 + nu)(1 - 2 nu)).
struct LameParameters {
  double mu = 0.0;
  double lambda = 0.0;
};

// Throws std::invalid_argument naming the offending value unless E > 0, -1 < nu < 0.5 and rho > 0
// (all finite). These are the bounds for which the elastic energy is positive definite.
void validate(const Material& material);

// Validates, then converts.
LameParameters lame_parameters(const Material& material);

}  // namespace softcut::fem
