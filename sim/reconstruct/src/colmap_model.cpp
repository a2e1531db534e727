#include "saflip/sim/reconstruct/colmap_model.hpp"

#include <sqlite3.h>

#include <fstream>
#include <sstream>

namespace saflip::sim {
namespace {

bool open_text(const std::string& path, std::ifstream& in, std::string& error) {
  in.open(path);
  if (!in) {
    error = path + ": cannot open (is this a COLMAP text model?)";
    return false;
  }
  return true;
}

bool data_line(const std::string& line) {
  return !line.empty() && line[0] != '#';
}

}  // namespace

bool read_colmap_model(const std::string& dir, ColmapModel& out, std::string& error) {
  out = ColmapModel{};
  std::ifstream cams;
  std::ifstream imgs;
  std::ifstream pts;
  if (!open_text(dir + "/cameras.txt", cams, error) || !open_text(dir + "/images.txt", imgs, error) ||
      !open_text(dir + "/points3D.txt", pts, error)) {
    return false;
  }
  std::string line;
  while (std::getline(cams, line)) {
    if (data_line(line)) {
      out.camera_lines.push_back(line);
    }
  }
  // images.txt: two lines per image, the second (observations) may be empty.
  bool pose_line = true;
  std::size_t n = 0;
  while (std::getline(imgs, line)) {
    ++n;
    if (!line.empty() && line[0] == '#') {
      continue;
    }
    if (pose_line) {
      if (line.empty()) {
        continue;
      }
      std::istringstream s(line);
      ColmapImage im;
      double qw = 0;
      double qx = 0;
      double qy = 0;
      double qz = 0;
      if (!(s >> im.id >> qw >> qx >> qy >> qz >> im.t_cw.x() >> im.t_cw.y() >> im.t_cw.z() >> im.camera_id >>
            im.name)) {
        error = dir + "/images.txt:" + std::to_string(n) + ": expected IMAGE_ID QW QX QY QZ TX TY TZ CAMERA_ID NAME";
        return false;
      }
      im.q_cw = Eigen::Quaterniond(qw, qx, qy, qz).normalized();
      out.images.push_back(im);
    }
    pose_line = !pose_line;
  }
  n = 0;
  while (std::getline(pts, line)) {
    ++n;
    if (!data_line(line)) {
      continue;
    }
    std::istringstream s(line);
    std::uint64_t id = 0;
    ColmapPoint p;
    int r = 0;
    int g = 0;
    int b = 0;
    if (!(s >> id >> p.p.x() >> p.p.y() >> p.p.z() >> r >> g >> b >> p.error_px)) {
      error = dir + "/points3D.txt:" + std::to_string(n) + ": expected POINT3D_ID X Y Z R G B ERROR TRACK[]";
      return false;
    }
    std::uint64_t image_id = 0;
    std::uint64_t point2d = 0;
    while (s >> image_id >> point2d) {
      ++p.track_length;
    }
    out.points.push_back(p);
  }
  return true;
}

bool read_database_image_ids(const std::string& database_path, std::map<std::string, std::uint32_t>& ids,
                             std::string& error) {
  ids.clear();
  sqlite3* db = nullptr;
  if (sqlite3_open_v2(database_path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
    error = database_path + ": cannot open the COLMAP database: " + (db != nullptr ? sqlite3_errmsg(db) : "");
    sqlite3_close(db);
    return false;
  }
  sqlite3_stmt* st = nullptr;
  bool ok = sqlite3_prepare_v2(db, "SELECT image_id, name FROM images", -1, &st, nullptr) == SQLITE_OK;
  if (ok) {
    int rc = 0;
    while ((rc = sqlite3_step(st)) == SQLITE_ROW) {
      const auto* name = reinterpret_cast<const char*>(sqlite3_column_text(st, 1));
      ids[name != nullptr ? name : ""] = static_cast<std::uint32_t>(sqlite3_column_int64(st, 0));
    }
    ok = rc == SQLITE_DONE;
  }
  if (!ok) {
    error = database_path + ": cannot read its images table: " + sqlite3_errmsg(db);
  }
  sqlite3_finalize(st);
  sqlite3_close(db);
  return ok;
}

}  // namespace saflip::sim
