#pragma once
// `saflip sim reconstruct out/<mission>`: does the inspection's imagery build a model? Runs COLMAP
// (Debian's `colmap`, CPU only, headless) on the images `saflip sim run --images` rendered:
//
//   features  SIFT extraction, the mission's camera fixed (one camera for all images)
//   matching  exhaustive for small sets, sequential for large ones
//   blind     structure from motion with no pose prior (COLMAP's mapper): how many images
//             register into one model is the real test of the overlap the mission achieved
//   posed     triangulation with the known capture poses (point_triangulator): the densest
//             cloud COLMAP makes without a GPU (its dense stereo needs CUDA)
//   score     the posed cloud against the true mesh (cloud-to-mesh mean, median, p95; coverage of
//             the region of interest within 0.5 m), the blind cameras against the true capture
//             positions after a similarity alignment
//
// Writes <out>/reconstruction/{reconstruction.json, posed.ply, blind.ply, logs/, stages/} and a
// section in <out>/report.html. Each stage leaves a marker in stages/ when it completes, so a run
// that was stopped resumes at the first unfinished stage.
//
// Host code: allocates, runs processes; one thread.

#include <cstdint>
#include <functional>
#include <string>

namespace saflip::sim {

enum class MatcherKind : std::uint8_t { kAuto, kExhaustive, kSequential };

struct ReconstructOptions {
  std::string colmap = "colmap";  // the COLMAP binary
  MatcherKind matcher = MatcherKind::kAuto;
  std::size_t exhaustive_up_to = 60;  // kAuto: exhaustive up to this many images
  int threads = -1;                   // COLMAP's num_threads (-1: all cores)
  bool restart = false;               // ignore finished stages and run everything again
  double coverage_radius_m = 0.5;
  /// Progress lines (stage starts and ends, COLMAP's own progress lines).
  std::function<void(const std::string&)> progress;
};

struct ReconstructSummary {
  std::size_t images = 0;
  std::size_t registered_blind = 0;
  std::size_t posed_points = 0;
  std::size_t blind_points = 0;
  double c2m_mean_m = 0.0;
  double c2m_median_m = 0.0;
  double c2m_p95_m = 0.0;
  double roi_coverage_0p5m = 0.0;
  double blind_position_error_mean_m = 0.0;
  double blind_position_error_max_m = 0.0;
};

enum class ReconstructStatus : std::uint8_t {
  kOk,
  kBadInput,  // the folder lacks the rendered captures or a file is malformed
  kFailed,    // COLMAP or a file write failed
};

/// Whether a line of COLMAP's output is one of its progress lines (shown while a stage runs), in
/// every stage: features, exhaustive or sequential matching, the mapper, the triangulator.
bool is_colmap_progress_line(const std::string& line);

/// Runs (or resumes) the reconstruction of the mission output folder `mission_dir`. Otherwise a
/// message naming the file, or the COLMAP stage (and its log) that failed.
ReconstructStatus reconstruct(const std::string& mission_dir, const ReconstructOptions& options,
                              ReconstructSummary& summary, std::string& error);

}  // namespace saflip::sim
