// mlsurf: the one exception type the library throws for bad data.
#pragma once
#include <stdexcept>
#include <string>

namespace mlsurf {

/// \brief Thrown for bad input data or impossible options: an unreadable or
/// malformed file, NaN coordinates, missing normals, too few points.
/// The message says what went wrong, where (file and line for parsers) and
/// what to do about it. Programmer mistakes are assertions, not Errors.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

/// \brief Thrown when a progress callback asked to stop.
class Cancelled : public Error {
 public:
  Cancelled() : Error("cancelled by the progress callback") {}
};

}  // namespace mlsurf
