#include "saflip/sim/reconstruct/reconstruct.hpp"

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "saflip/sim/point_cloud_io.hpp"
#include "saflip/sim/reconstruct/cloud_score.hpp"
#include "saflip/sim/reconstruct/colmap_model.hpp"
#include "saflip/sim/reconstruct/process.hpp"
#include "saflip/sim/reconstruct/recon_report.hpp"
#include "saflip/sim/render/capture_set.hpp"
#include "saflip/sim/world/mesh_io.hpp"

namespace saflip::sim {
namespace {

namespace fs = std::filesystem;

struct Paths {
  std::string mission, recon, db, images, stages, logs;
};

bool mkdirs(const std::string& p, std::string& error) {
  std::error_code ec;
  fs::create_directories(p, ec);
  if (ec) {
    error = p + ": cannot create the folder: " + ec.message();
    return false;
  }
  return true;
}

bool stage_done(const Paths& p, const std::string& stage, double& seconds) {
  std::ifstream in(p.stages + "/" + stage + ".done");
  return static_cast<bool>(in >> seconds);
}

bool mark_done(const Paths& p, const std::string& stage, double seconds, std::string& error) {
  std::ofstream out(p.stages + "/" + stage + ".done");
  out << seconds << "\n";
  out.flush();
  if (!out) {
    error = p.stages + "/" + stage + ".done: cannot write the stage marker";
    return false;
  }
  return true;
}

// Runs one COLMAP command of a stage; its output goes to logs/<stage>.log.
bool colmap(const Paths& p, const ReconstructOptions& o, const std::string& stage, std::vector<std::string> args,
            std::string& error) {
  args.insert(args.begin(), o.colmap);
  const std::string log = p.logs + "/" + stage + ".log";
  const auto on_line = [&](const std::string& line) {
    if (o.progress && is_colmap_progress_line(line)) {
      o.progress("    " + stage + ": " + line);
    }
  };
  const ProcessResult r = run_process(args, log, on_line, error);
  if (!r.started) {
    error = "stage " + stage + ": " + error;
    return false;
  }
  if (r.exit_code != 0) {
    error = "stage " + stage + ": " + o.colmap + " " + args[1] + " failed (" +
            (r.signal != 0 ? "signal " + std::to_string(r.signal) : "exit " + std::to_string(r.exit_code)) +
            "); its output is in " + log;
    return false;
  }
  return true;
}

// "1 PINHOLE 640 480 fx fy cx cy" -> model and comma-separated params.
bool camera_of(const std::string& cameras_txt, std::string& model, std::string& params, std::string& error) {
  std::ifstream in(cameras_txt);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') {
      continue;
    }
    std::istringstream s(line);
    std::string id;
    std::string w;
    std::string h;
    if (!(s >> id >> model >> w >> h)) {
      break;
    }
    std::string v;
    params.clear();
    while (s >> v) {
      params += (params.empty() ? "" : ",") + v;
    }
    return !params.empty();
  }
  error = cameras_txt + ": expected one camera line (CAMERA_ID MODEL WIDTH HEIGHT PARAMS...)";
  return false;
}

bool log_says(const std::string& path, const std::string& text) {
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    if (line.find(text) != std::string::npos) {
      return true;
    }
  }
  return false;
}

// Sum of the triangulator's "=> Triangulated N points" lines.
std::size_t triangulated_in_log(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::size_t total = 0;
  const std::string key = "Triangulated ";
  while (std::getline(in, line)) {
    const std::size_t at = line.find(key);
    if (at != std::string::npos && line.find(" points", at) != std::string::npos) {
      total += std::strtoul(line.c_str() + at + key.size(), nullptr, 10);
    }
  }
  return total;
}

std::string threads(const ReconstructOptions& o) {
  return std::to_string(o.threads);
}

bool write_posed_input(const Paths& p, const ColmapModel& truth, std::string& error) {
  std::map<std::string, std::uint32_t> ids;
  if (!read_database_image_ids(p.db, ids, error)) {
    return false;
  }
  const std::string dir = p.recon + "/posed_input";
  if (!mkdirs(dir, error)) {
    return false;
  }
  std::error_code ec;
  fs::copy_file(p.mission + "/colmap/cameras.txt", dir + "/cameras.txt", fs::copy_options::overwrite_existing, ec);
  std::ofstream images(dir + "/images.txt");
  std::ofstream points(dir + "/points3D.txt");
  for (const ColmapImage& im : truth.images) {
    const auto it = ids.find(im.name);
    if (it == ids.end()) {
      error = p.db + ": image " + im.name + " of colmap/images.txt is not in the database";
      return false;
    }
    images << it->second << " " << im.q_cw.w() << " " << im.q_cw.x() << " " << im.q_cw.y() << " " << im.q_cw.z() << " "
           << im.t_cw.x() << " " << im.t_cw.y() << " " << im.t_cw.z() << " 1 " << im.name << "\n\n";
  }
  images.flush();
  points.flush();
  if (ec || !images || !points) {
    error = dir + ": cannot write the known-pose model";
    return false;
  }
  return true;
}

// Converts every model under `sparse` to text and keeps the one with the most images.
bool best_model(const Paths& p, const ReconstructOptions& o, const std::string& stage, const std::string& sparse,
                ColmapModel& best, std::string& error) {
  best = ColmapModel{};
  std::error_code ec;
  // The mapper writes numbered models (sparse/0, sparse/1, ...); the triangulator writes one model
  // straight into its output folder.
  std::vector<std::string> models;
  if (fs::exists(sparse + "/images.bin")) {
    models.push_back(sparse);
  }
  for (const auto& entry : fs::directory_iterator(sparse, ec)) {
    if (entry.is_directory() && fs::exists(entry.path() / "images.bin")) {
      models.push_back(entry.path().string());
    }
  }
  for (const std::string& model : models) {
    const std::string txt = model + "_txt";
    if (!mkdirs(txt, error) ||
        !colmap(p, o, stage, {"model_converter", "--input_path", model, "--output_path", txt, "--output_type", "TXT"},
                error)) {
      return false;
    }
    ColmapModel m;
    if (!read_colmap_model(txt, m, error)) {
      return false;
    }
    if (m.images.size() > best.images.size()) {
      best = std::move(m);
    }
  }
  return true;  // no model at all (nothing registered) is an answer, not a failure
}

}  // namespace

bool is_colmap_progress_line(const std::string& line) {
  // Files processed (features), matching blocks (exhaustive) or images (sequential, spatial),
  // images registered (mapper) or triangulated (known poses).
  for (const char* key :
       {"Processed file", "Matching block", "Matching image", "Registering image", "Triangulating image"}) {
    if (line.find(key) != std::string::npos) {
      return true;
    }
  }
  return false;
}

ReconstructStatus reconstruct(const std::string& mission_dir, const ReconstructOptions& o, ReconstructSummary& summary,
                              std::string& error) {
  summary = ReconstructSummary{};
  Paths p;
  p.mission = mission_dir;
  p.recon = mission_dir + "/reconstruction";
  p.db = p.recon + "/database.db";
  p.images = mission_dir + "/images";
  p.stages = p.recon + "/stages";
  p.logs = p.recon + "/logs";
  ColmapModel truth;
  if (!read_colmap_model(mission_dir + "/colmap", truth, error)) {
    error += " (render the captures first: saflip sim run --images)";
    return ReconstructStatus::kBadInput;
  }
  if (truth.images.size() < 2) {
    error = mission_dir + "/colmap/images.txt: " + std::to_string(truth.images.size()) +
            " captures; a reconstruction needs at least 2";
    return ReconstructStatus::kBadInput;
  }
  for (const auto& im : truth.images) {
    if (!fs::exists(p.images + "/" + im.name)) {
      error = p.images + "/" + im.name + ": missing (render the captures again: saflip sim run --images)";
      return ReconstructStatus::kBadInput;
    }
  }
  summary.images = truth.images.size();
  if (o.restart) {
    std::error_code ec;
    fs::remove_all(p.recon, ec);
  }
  if (!mkdirs(p.stages, error) || !mkdirs(p.logs, error)) {
    return ReconstructStatus::kFailed;
  }
  std::string model;
  std::string params;
  if (!camera_of(mission_dir + "/colmap/cameras.txt", model, params, error)) {
    return ReconstructStatus::kBadInput;
  }
  const bool exhaustive = o.matcher == MatcherKind::kExhaustive ||
                          (o.matcher == MatcherKind::kAuto && truth.images.size() <= o.exhaustive_up_to);
  bool posed_empty = false;  // the triangulation found no point at all
  struct Stage {
    std::string name;
    std::function<bool()> run;
  };
  const std::vector<Stage> stages = {
      {"features",
       [&] {
         std::error_code ec;
         fs::remove(p.db, ec);  // a half-written database from a stopped run
         return colmap(
             p, o, "features",
             {"feature_extractor", "--database_path", p.db, "--image_path", p.images, "--ImageReader.single_camera",
              "1", "--ImageReader.camera_model", model, "--ImageReader.camera_params", params,
              "--SiftExtraction.use_gpu", "0", "--SiftExtraction.num_threads", threads(o)},
             error);
       }},
      {"matching",
       [&] {
         if (exhaustive) {
           return colmap(p, o, "matching",
                         {"exhaustive_matcher", "--database_path", p.db, "--SiftMatching.use_gpu", "0",
                          "--SiftMatching.num_threads", threads(o)},
                         error);
         }
         return colmap(p, o, "matching",
                       {"sequential_matcher", "--database_path", p.db, "--SiftMatching.use_gpu", "0",
                        "--SiftMatching.num_threads", threads(o), "--SequentialMatching.overlap", "12",
                        "--SequentialMatching.quadratic_overlap", "1"},
                       error);
       }},
      {"blind",
       [&] {
         std::error_code ec;
         fs::remove_all(p.recon + "/blind_sparse", ec);
         if (!mkdirs(p.recon + "/blind_sparse", error)) {
           return false;
         }
         if (colmap(p, o, "blind",
                    {"mapper", "--database_path", p.db, "--image_path", p.images, "--output_path",
                     p.recon + "/blind_sparse", "--Mapper.num_threads", threads(o), "--Mapper.ba_refine_focal_length",
                     "0", "--Mapper.ba_refine_principal_point", "0", "--Mapper.ba_refine_extra_params", "0"},
                    error)) {
           return true;
         }
         // No two images overlap enough to start a model: nothing registers, which is the answer
         // for a mission without overlap (COLMAP's mapper exits 1 then), not a failure.
         return log_says(p.logs + "/blind.log", "No good initial image pair found");
       }},
      {"posed",
       [&] {
         std::error_code ec;
         fs::remove_all(p.recon + "/posed_sparse", ec);
         if (!write_posed_input(p, truth, error) || !mkdirs(p.recon + "/posed_sparse", error)) {
           return false;
         }
         if (colmap(p, o, "posed",
                    {"point_triangulator", "--database_path", p.db, "--image_path", p.images, "--input_path",
                     p.recon + "/posed_input", "--output_path", p.recon + "/posed_sparse",
                     "--Mapper.ba_refine_focal_length", "0", "--Mapper.ba_refine_principal_point", "0",
                     "--Mapper.ba_refine_extra_params", "0"},
                    error)) {
           return true;
         }
         // COLMAP 3.8 aborts in its bundle adjustment when no image pair gave a single point: for a
         // mission whose images do not overlap that is the answer (an empty cloud), not a failure.
         if (triangulated_in_log(p.logs + "/posed.log") == 0 &&
             log_says(p.logs + "/posed.log", "bundle_adjuster.Solve")) {
           posed_empty = true;
           return true;
         }
         return false;
       }},
  };
  nlohmann::json stage_times = nlohmann::json::object();
  for (const Stage& s : stages) {
    double seconds = 0.0;
    if (stage_done(p, s.name, seconds)) {
      if (o.progress) {
        o.progress("  " + s.name + ": done in an earlier run (" + std::to_string(seconds) + " s), skipped");
      }
    } else {
      if (o.progress) {
        o.progress("  " + s.name + ": running COLMAP (log: " + p.logs + "/" + s.name + ".log)");
      }
      const auto t0 = std::chrono::steady_clock::now();
      if (!s.run()) {
        return ReconstructStatus::kFailed;
      }
      seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (!mark_done(p, s.name, seconds, error)) {
        return ReconstructStatus::kFailed;
      }
      if (o.progress) {
        o.progress("  " + s.name + ": done in " + std::to_string(seconds) + " s");
      }
    }
    stage_times[s.name] = seconds;
  }

  // --- score --------------------------------------------------------------------------------
  if (o.progress) {
    o.progress("  score: cloud-to-mesh distances against " + mission_dir + "/truth/mesh.ply");
  }
  ColmapModel posed;
  ColmapModel blind;
  posed_empty = posed_empty || !fs::exists(p.recon + "/posed_sparse/images.bin");
  if ((!posed_empty && !best_model(p, o, "posed", p.recon + "/posed_sparse", posed, error)) ||
      !best_model(p, o, "blind", p.recon + "/blind_sparse", blind, error)) {
    return ReconstructStatus::kFailed;
  }
  TriangleMesh mesh;
  if (!load_mesh_file(mission_dir + "/truth/mesh.ply", MeshLoadOptions{}, mesh, error)) {
    return ReconstructStatus::kFailed;
  }
  std::unique_ptr<World> world = World::create(std::move(mesh), error);
  if (!world) {
    error = mission_dir + "/truth/mesh.ply: " + error;
    return ReconstructStatus::kFailed;
  }
  PointCloud roi_cloud;
  if (!read_point_cloud(mission_dir + "/truth/roi_points.ply", roi_cloud, error)) {
    return ReconstructStatus::kFailed;
  }
  std::vector<SurfaceSample> roi;
  for (const auto& q : roi_cloud.points) {
    roi.push_back({q.cast<double>(), Eigen::Vector3d::Zero()});
  }
  std::vector<Eigen::Vector3d> posed_points;
  for (const auto& q : posed.points) {
    posed_points.push_back(q.p);
  }
  const CloudScore posed_score = score_cloud(*world, posed_points, roi, o.coverage_radius_m);

  // Blind: its cameras against the true capture positions, its cloud after that alignment.
  std::map<std::string, Eigen::Vector3d> true_centre;
  for (const auto& im : truth.images) {
    true_centre[im.name] = im.centre();
  }
  std::vector<Eigen::Vector3d> model_c;
  std::vector<Eigen::Vector3d> truth_c;
  for (const auto& im : blind.images) {
    const auto it = true_centre.find(im.name);
    if (it != true_centre.end()) {
      model_c.push_back(im.centre());
      truth_c.push_back(it->second);
    }
  }
  CameraAlignment align;
  const bool aligned = align_cameras(model_c, truth_c, align);
  std::vector<Eigen::Vector3d> blind_points;
  if (aligned) {
    for (const auto& q : blind.points) {
      blind_points.push_back((align.T_truth_model * q.p.homogeneous()).head<3>());
    }
  }
  const CloudScore blind_score = score_cloud(*world, blind_points, roi, o.coverage_radius_m);
  // How far the triangulation moved the known poses (it should not move them at all).
  double posed_pose_change_m = 0.0;
  for (const auto& im : posed.images) {
    const auto it = true_centre.find(im.name);
    if (it != true_centre.end()) {
      posed_pose_change_m = std::max(posed_pose_change_m, (im.centre() - it->second).norm());
    }
  }

  summary.registered_blind = blind.images.size();
  summary.posed_points = posed_points.size();
  summary.blind_points = blind_points.size();
  summary.c2m_mean_m = posed_score.c2m_mean_m;
  summary.c2m_median_m = posed_score.c2m_median_m;
  summary.c2m_p95_m = posed_score.c2m_p95_m;
  summary.roi_coverage_0p5m = posed_score.roi_coverage;
  summary.blind_position_error_mean_m = aligned ? align.position_error_mean_m : 0.0;
  summary.blind_position_error_max_m = aligned ? align.position_error_max_m : 0.0;

  if (!write_points_ply(p.recon + "/posed.ply", posed_points, {}, posed_score.distances_m, "c2m_m", error) ||
      !write_points_ply(p.recon + "/blind.ply", blind_points, {}, blind_score.distances_m, "c2m_m", error)) {
    return ReconstructStatus::kFailed;
  }
  nlohmann::json j;
  j["images"] = summary.images;
  j["registered_blind"] = summary.registered_blind;
  j["registered_fraction"] = static_cast<double>(summary.registered_blind) / static_cast<double>(summary.images);
  j["posed_points"] = summary.posed_points;
  j["c2m_mean_m"] = summary.c2m_mean_m;
  j["c2m_median_m"] = summary.c2m_median_m;
  j["c2m_p95_m"] = summary.c2m_p95_m;
  j["roi_coverage_0p5m"] = summary.roi_coverage_0p5m;
  j["roi_samples"] = roi.size();
  j["posed_pose_change_max_m"] = posed_pose_change_m;
  j["posed_empty"] = posed_empty;
  j["blind"] = {{"points", blind_points.size()},
                {"aligned", aligned},
                {"scale", aligned ? align.scale : 0.0},
                {"position_error_mean_m", summary.blind_position_error_mean_m},
                {"position_error_max_m", summary.blind_position_error_max_m},
                {"c2m_mean_m", blind_score.c2m_mean_m},
                {"c2m_median_m", blind_score.c2m_median_m},
                {"c2m_p95_m", blind_score.c2m_p95_m},
                {"roi_coverage_0p5m", blind_score.roi_coverage}};
  j["matcher"] = exhaustive ? "exhaustive" : "sequential";
  j["stage_seconds"] = stage_times;
  const std::string json_path = p.recon + "/reconstruction.json";
  std::ofstream out(json_path);
  out << j.dump(2) << "\n";
  out.flush();
  if (!out) {
    error = json_path + ": cannot write it";
    return ReconstructStatus::kFailed;
  }
  ReconReportData rd;
  rd.summary = summary;
  rd.json = j;
  rd.posed_points = posed_points;
  rd.posed_error_m = posed_score.distances_m;
  rd.roi_points = roi_cloud.points;
  for (const auto& im : truth.images) {
    rd.true_cameras.push_back(im.centre());
    rd.registered.push_back(
        std::any_of(blind.images.begin(), blind.images.end(), [&](const ColmapImage& b) { return b.name == im.name; }));
  }
  return add_reconstruction_section(mission_dir + "/report.html", rd, error) ? ReconstructStatus::kOk
                                                                             : ReconstructStatus::kFailed;
}

}  // namespace saflip::sim
