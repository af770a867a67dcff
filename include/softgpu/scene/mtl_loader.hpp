// Wavefront MTL (material library) files, as OBJ's `mtllib` names them, into Materials.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "softgpu/scene/load_error.hpp"
#include "softgpu/scene/material.hpp"

namespace softgpu {

/// Reads the materials of an MTL file in file order: `newmtl NAME`, `Kd r [g b]`, `d x` (or
/// `d -halo x`), `Tr x` and `map_Kd [options] FILE` (the file relative to the MTL's directory;
/// `\` separators are accepted when the file only exists with `/`). Other statements (Ka, Ks,
/// Ns, illum, other maps, ...) are ignored. A map_Kd file that does not exist adds a warning
/// naming it to `warnings` and is dropped. Throws LoadError naming the file and line for a
/// missing or unreadable file or a malformed line (a statement without its values, a value that
/// is not a finite number, a material statement before any newmtl).
std::vector<Material> loadMtl(const std::filesystem::path& path, std::vector<std::string>& warnings);

}  // namespace softgpu
