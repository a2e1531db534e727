#pragma once
// image_scores.csv beside metrics.json: one row per image with its true pose, its sweep and what
// scoring found for it (DESIGN 7.1), so a failing run can be read image by image - where the
// viewing distance went wrong, which pair of sweeps overlaps too little - without the MCAP log.
// (Not captures.csv: that is saflip-fw's camera log, which `sim serve` copies beside it.)
// Columns: index, t_s, x_m, y_m, z_m, yaw_deg, sweep, d_true_m, vd_error_m, forward_overlap,
// side_overlap; an empty cell where scoring had no value (no surface in view, no pair).
// Host code: allocates; O(captures); one thread.

#include <cstdint>
#include <span>
#include <string>

#include "saflip/sim/scoring/captures.hpp"
#include "saflip/sim/scoring/score.hpp"

namespace saflip::sim {

/// Writes the table; false with `error` naming the file when it cannot be written. `captures`
/// and `score.per_capture` are in the same order; t_s counts from t0_ns.
bool write_image_scores_csv(const std::string& path, std::span<const Capture> captures, const FlightScore& score,
                            double d_view_m, std::int64_t t0_ns, std::string& error);

}  // namespace saflip::sim
