#pragma once
// Point-cloud files for host tools (DESIGN 7, 11): PLY (format ascii 1.0, binary_little_endian 1.0,
// binary_big_endian 1.0) and PCD (DATA ascii, DATA binary), any numeric x, y, z fields, points in
// `map`. Only x, y, z are kept; every other field and element is skipped.
//
// Why hand-written: Assimp (already allowed for site meshes) keeps vertex-only PLY clouds, but it
// accepts a truncated binary body (returns garbage coordinates), a body shorter than its vertex
// count (repeats the last vertex) and a vertex element without x/y/z (returns zeros) without any
// error - each of those must be a message and exit code 2 here. It has no PCD reader, and PCL costs
// about 875 MB of packages. The readers below check every count against the bytes present before
// allocating, so no header can make them allocate more than the file justifies.
//
// Non-finite coordinates are kept (they mean "no return" to the planner) and counted.
// PCD `binary_compressed` is refused with a message (not needed by saflip's tools yet).
//
// Host only: allocates, reads files. Thread-safe (no shared state).

#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace saflip::sim {

struct PointCloud {
  std::vector<Eigen::Vector3f> points;
  std::uint32_t width = 0;   // PCD WIDTH / PLY vertex count
  std::uint32_t height = 1;  // PCD HEIGHT (organised clouds); 1 for PLY
  std::uint64_t non_finite = 0;
};

enum class CloudFormat : std::uint8_t { kUnknown, kPly, kPcd };

/// By content: "ply" magic, or a PCD header keyword (comment lines first are fine).
CloudFormat detect_cloud_format(std::span<const std::uint8_t> bytes);

/// Reads a file; false with a message naming the file and what was wrong.
bool read_point_cloud(const std::string& path, PointCloud& out, std::string& error);

/// The same from bytes; `name` stands for the file in messages.
bool parse_ply(std::span<const std::uint8_t> bytes, const std::string& name, PointCloud& out, std::string& error);
bool parse_pcd(std::span<const std::uint8_t> bytes, const std::string& name, PointCloud& out, std::string& error);

}  // namespace saflip::sim
