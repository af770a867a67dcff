// A pass over the run-length encoded scan lines of a Radiance HDR file before stb_image decodes
// it: stb_image (Debian's 2022-09 snapshot) loops forever on a run length of zero, which a
// corrupt or truncated file easily holds.
#pragma once

#include <cstddef>
#include <filesystem>
#include <span>

namespace softgpu::io {

/// Throws IoError when a scan line holds a zero run length or the file ends inside the
/// run-length data. Other faults (bad header, bad lengths) are left for stb_image to report.
/// width and height are the header's (stbi_info), already within the size limits.
void checkHdrRunLengths(std::span<const std::byte> bytes, int width, int height, const std::filesystem::path& name);

}  // namespace softgpu::io
