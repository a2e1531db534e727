#include "saflip/velodyne/velodyne_packet.hpp"

#include <algorithm>

#include "saflip/lidar/bytes.hpp"

namespace saflip::drivers::velodyne {
namespace {

using lidar::le16;
using lidar::le32;
using lidar::put_le16;
using lidar::put_le32;

// Vertical angles by laser id (../shared/notes/lidar-formats.md, "Vertical angles").
constexpr ModelInfo kVlp16{"vlp16", {-15, 1, -13, 3, -11, 5, -9, 7, -7, 9, -5, 11, -3, 13, -1, 15}, {0x22, 0x21}};
// The Puck LITE is a lighter VLP-16: same lasers, same product id.
constexpr ModelInfo kPuckLite{
    "puck-lite", {-15, 1, -13, 3, -11, 5, -9, 7, -7, 9, -5, 11, -3, 13, -1, 15}, {0x22, 0x21}};
constexpr ModelInfo kHiRes{"vlp16-hires",
                           {-10.0F, 0.667F, -8.667F, 2.0F, -7.333F, 3.333F, -6.0F, 4.667F, -4.667F, 6.0F, -3.333F,
                            7.333F, -2.0F, 8.667F, -0.667F, 10.0F},
                           {0x24, 0x24}};

struct RingTables {
  std::array<std::uint8_t, kLasers> ring_of_laser{};
  std::array<std::uint8_t, kLasers> laser_of_ring{};
};

constexpr RingTables make_rings(const ModelInfo& m) {
  RingTables t{};
  for (std::size_t l = 0; l < kLasers; ++l) {
    std::uint8_t below = 0;
    for (std::size_t k = 0; k < kLasers; ++k) {
      if (m.vertical_deg[k] < m.vertical_deg[l] || (m.vertical_deg[k] == m.vertical_deg[l] && k < l)) {
        ++below;
      }
    }
    t.ring_of_laser[l] = below;
    t.laser_of_ring[below] = static_cast<std::uint8_t>(l);
  }
  return t;
}

constexpr RingTables kVlp16Rings = make_rings(kVlp16);
constexpr RingTables kHiResRings = make_rings(kHiRes);
static_assert(kVlp16Rings.ring_of_laser[0] == 0 && kVlp16Rings.ring_of_laser[1] == 8 &&
              kVlp16Rings.ring_of_laser[15] == 15);

}  // namespace

const ModelInfo& model_info(Model m) {
  switch (m) {
    case Model::kVlp16:
      return kVlp16;
    case Model::kPuckLite:
      return kPuckLite;
    case Model::kVlp16HiRes:
      return kHiRes;
  }
  return kVlp16;
}

bool parse_model(std::string_view name, Model& out) {
  for (Model m : {Model::kVlp16, Model::kPuckLite, Model::kVlp16HiRes}) {
    if (model_info(m).name == name) {
      out = m;
      return true;
    }
  }
  return false;
}

std::string_view to_string(ReturnMode m) {
  switch (m) {
    case ReturnMode::kStrongest:
      return "strongest";
    case ReturnMode::kLast:
      return "last";
    case ReturnMode::kDual:
      return "dual";
  }
  return "unknown";
}

const std::array<std::uint8_t, kLasers>& ring_of_laser(Model m) {
  return m == Model::kVlp16HiRes ? kHiResRings.ring_of_laser : kVlp16Rings.ring_of_laser;
}
const std::array<std::uint8_t, kLasers>& laser_of_ring(Model m) {
  return m == Model::kVlp16HiRes ? kHiResRings.laser_of_ring : kVlp16Rings.laser_of_ring;
}

bool decode_packet(std::span<const std::uint8_t> payload, Model model, Packet& out, hal::LidarDrop& why) {
  if (payload.size() != kPacketBytes) {
    why = hal::LidarDrop::kWrongSize;
    return false;
  }
  const std::uint8_t* p = payload.data();
  const std::uint8_t mode = p[1204];
  if (mode != 0x37 && mode != 0x38 && mode != 0x39) {
    why = hal::LidarDrop::kBadReturnMode;
    return false;
  }
  const ModelInfo& info = model_info(model);
  const std::uint8_t product = p[1205];
  if (product != info.product_ids[0] && product != info.product_ids[1]) {
    why = hal::LidarDrop::kWrongModel;
    return false;
  }
  out.timestamp_us = le32(p + 1200);
  if (out.timestamp_us >= kMicrosPerHour) {
    why = hal::LidarDrop::kBadField;
    return false;
  }
  out.mode = static_cast<ReturnMode>(mode);
  out.product_id = product;
  for (std::size_t b = 0; b < kBlocks; ++b) {
    const std::uint8_t* blk = p + 100 * b;
    if (le16(blk) != kBlockFlag) {
      why = hal::LidarDrop::kBadMarker;
      return false;
    }
    std::uint16_t az = le16(blk + 2);
    if (az > kAzimuthUnitsPerRev) {
      why = hal::LidarDrop::kBadField;
      return false;
    }
    if (az == kAzimuthUnitsPerRev) {
      az = 0;  // firmware sends 36000 for 0 (ros-drivers #55); seen in the VeloView capture
    }
    Block& ob = out.blocks[b];
    ob.azimuth_cdeg = az;
    for (std::size_t c = 0; c < kChannelsPerBlock; ++c) {
      ob.distance_2mm[c] = le16(blk + 4 + 3 * c);
      ob.reflectivity[c] = blk[6 + 3 * c];
    }
  }
  if (out.mode == ReturnMode::kDual) {
    // Both returns of one firing share its azimuth; a pair that disagrees is not a dual packet.
    for (std::size_t b = 0; b < kBlocks; b += 2) {
      if (out.blocks[b].azimuth_cdeg != out.blocks[b + 1].azimuth_cdeg) {
        why = hal::LidarDrop::kBadField;
        return false;
      }
    }
  }
  return true;
}

void encode_packet(const Packet& in, std::span<std::uint8_t, kPacketBytes> out) {
  std::uint8_t* p = out.data();
  for (std::size_t b = 0; b < kBlocks; ++b) {
    std::uint8_t* blk = p + 100 * b;
    const Block& ib = in.blocks[b];
    put_le16(blk, kBlockFlag);
    put_le16(blk + 2, static_cast<std::uint16_t>(ib.azimuth_cdeg % kAzimuthUnitsPerRev));
    for (std::size_t c = 0; c < kChannelsPerBlock; ++c) {
      put_le16(blk + 4 + 3 * c, ib.distance_2mm[c]);
      blk[6 + 3 * c] = ib.reflectivity[c];
    }
  }
  put_le32(p + 1200, in.timestamp_us % kMicrosPerHour);
  p[1204] = static_cast<std::uint8_t>(in.mode);
  p[1205] = in.product_id;
}

}  // namespace saflip::drivers::velodyne
