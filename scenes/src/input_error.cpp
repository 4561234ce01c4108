#include "softcut/scenes/input_error.h"

#include <utility>

namespace softcut::scenes {
namespace {

std::string format_message(const std::string& source, const std::string& location,
                           const std::string& problem) {
  if (location.empty()) return source + ": " + problem;
  return source + ":" + location + ": " + problem;
}

}  // namespace

InputError::InputError(std::string source, std::string location, std::string problem)
    : std::runtime_error(format_message(source, location, problem)),
      source_(std::move(source)),
      location_(std::move(location)),
      problem_(std::move(problem)) {}

}  // namespace softcut::scenes
