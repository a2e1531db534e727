#pragma once
// 8-bit RGB PNG files through libpng (Debian's libpng-dev), for the rendered captures.
// Host code: allocates; any thread (one file per call).

#include <string>

#include "saflip/sim/render/renderer.hpp"

namespace saflip::sim {

/// Writes `image` to `path`. False with a message naming the file when it cannot.
bool write_png(const std::string& path, const Image& image, std::string& error);
/// Reads an 8-bit RGB or RGBA or grey PNG into `image` (RGB). False with a message naming the file.
bool read_png(const std::string& path, Image& image, std::string& error);

}  // namespace saflip::sim
