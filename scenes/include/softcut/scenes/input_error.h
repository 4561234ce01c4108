#pragma once
// InputError: the one exception for bad input files and scenes. The CLI maps it to exit code 2.

#include <stdexcept>
#include <string>

namespace softcut::scenes {

// what() is "<source>:<location>: <problem>", or "<source>: <problem>" when the location is empty.
// `source` names the file (or scene), `location` the place in it ("line 17", "byte 1032", a JSON
// path), `problem` what is wrong there.
class InputError : public std::runtime_error {
 public:
  InputError(std::string source, std::string location, std::string problem);

  const std::string& source() const { return source_; }
  const std::string& location() const { return location_; }
  const std::string& problem() const { return problem_; }

 private:
  std::string source_;
  std::string location_;
  std::string problem_;
};

}  // namespace softcut::scenes
