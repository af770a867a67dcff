// The exception the scene loaders (OBJ, MTL) throw for a file they cannot load.
#pragma once

#include <stdexcept>

namespace softgpu {

/// A file that could not be loaded; what() names the file (and the line) and what is wrong.
class LoadError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace softgpu
