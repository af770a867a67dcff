// The exception softgpu throws when the API is used wrongly (in every build type, never
// only an assert): a draw without a pipeline, a bad attachment size, an unknown format, ...
#pragma once

#include <stdexcept>

namespace softgpu {

class ApiError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

}  // namespace softgpu
