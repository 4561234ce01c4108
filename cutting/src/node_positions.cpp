#include "softcut/cutting/node_positions.h"

#include <stdexcept>
#include <string>

namespace softcut::cutting {

std::vector<fem::Vec3> node_positions(const Eigen::VectorXd& node_major) {
  if (node_major.size() % 3 != 0)
    throw std::invalid_argument("node_positions: " + std::to_string(node_major.size()) +
                                " values is not 3 per node");
  std::vector<fem::Vec3> points(static_cast<std::size_t>(node_major.size() / 3));
  for (std::size_t i = 0; i < points.size(); ++i)
    points[i] = node_major.segment<3>(3 * static_cast<Eigen::Index>(i));
  return points;
}

}  // namespace softcut::cutting
