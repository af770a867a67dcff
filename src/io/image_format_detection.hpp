// Which image format a file's bytes hold, from their first bytes (magic numbers), so that a
// file is read as what it is whatever its name, and formats we do not support are refused by name.
#pragma once

#include <cstddef>
#include <optional>
#include <span>
#include <string_view>

#include "softgpu/io/image_file.hpp"

namespace softgpu::io {

struct DetectedFormat {
  std::optional<ImageFileFormat> format;  ///< empty: not a format we read
  std::string_view unsupportedName;       ///< when known, the name of the format we do not read
};

DetectedFormat detectImageFileFormat(std::span<const std::byte> bytes);

}  // namespace softgpu::io
