// A walk over a JPEG file's marker segments before stb_image decodes it: stb_image (Debian's
// 2022-09 snapshot) builds a Huffman table from a DHT segment without checking that its 16
// code counts add up to at most 256, and a larger sum overruns the table (found by
// tests/fuzz/fuzz_stb_image). Valid files never have such a table.
#pragma once

#include <cstddef>
#include <filesystem>
#include <span>

namespace softgpu::io {

/// Throws IoError for a DHT table of more than 256 codes or a segment length below 2 anywhere
/// stb_image would read it. Everything else is left for stb_image to check.
void checkJpegHuffmanTables(std::span<const std::byte> bytes, const std::filesystem::path& name);

}  // namespace softgpu::io
