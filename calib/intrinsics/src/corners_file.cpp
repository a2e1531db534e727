#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include "saflip/calib/corners.hpp"

namespace saflip::calib {
namespace {

constexpr const char* kMagic = "# saflip-calib corners, version 1";

bool parse_header(const std::string& line, CornerSet& set) {
  int cols = 0;
  int rows = 0;
  double square = 0.0;
  int w = 0;
  int h = 0;
  if (std::sscanf(line.c_str(), "# board_cols=%d board_rows=%d square_m=%lf image_width=%d image_height=%d", &cols,
                  &rows, &square, &w, &h) != 5) {
    return false;
  }
  if (cols < 2 || rows < 2 || cols > 100 || rows > 100 || !(square > 0.0 && square < 10.0) || w < 1 || h < 1 ||
      w > 100000 || h > 100000) {
    return false;
  }
  set.board = BoardSpec{cols, rows, square};
  set.width_px = w;
  set.height_px = h;
  return true;
}

}  // namespace

bool write_corners_file(const std::string& path, const CornerSet& set, std::string& error) {
  std::ofstream out(path);
  if (!out) {
    error = path + ": cannot write the corners file";
    return false;
  }
  out << kMagic << "\n";
  char buf[256];
  std::snprintf(buf, sizeof buf, "# board_cols=%d board_rows=%d square_m=%.17g image_width=%d image_height=%d\n",
                set.board.cols, set.board.rows, set.board.square_m, set.width_px, set.height_px);
  out << buf << "image,corner,u_px,v_px\n";
  for (const ViewCorners& v : set.views) {
    if (v.image.find_first_of(",\n\r") != std::string::npos) {
      error = path + ": image name '" + v.image + "' contains a comma or line break, which the CSV cannot hold";
      return false;
    }
    for (std::size_t i = 0; i < v.px.size(); ++i) {
      // %.17g: the file reads back to the very same doubles.
      std::snprintf(buf, sizeof buf, ",%zu,%.17g,%.17g\n", i, v.px[i].x(), v.px[i].y());
      out << v.image << buf;
    }
  }
  out.flush();
  if (!out) {
    error = path + ": writing the corners file failed";
    return false;
  }
  return true;
}

bool read_corners_file(const std::string& path, CornerSet& out, std::string& error) {
  std::ifstream in(path);
  if (!in) {
    error = path + ": cannot open the corners file";
    return false;
  }
  CornerSet set;
  bool have_header = false;
  bool have_columns = false;
  std::string line;
  int line_no = 0;
  auto fail = [&](const std::string& what) {
    error = path + ":" + std::to_string(line_no) + ": " + what;
    return false;
  };
  std::map<std::string, std::size_t> view_index;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') {
      line.pop_back();
    }
    if (line.empty()) {
      continue;
    }
    if (line_no == 1) {
      if (line != kMagic) {
        return fail(std::string("expected the first line '") + kMagic + "', got '" + line + "'");
      }
      continue;
    }
    if (line[0] == '#') {
      if (line.rfind("# board_cols=", 0) == 0) {
        if (!parse_header(line, set)) {
          return fail(
              "expected '# board_cols=C board_rows=R square_m=S image_width=W image_height=H' with C, R in 2..100, S "
              "in (0, 10) m, W, H >= 1");
        }
        have_header = true;
      }
      continue;
    }
    if (!have_header) {
      return fail("the '# board_cols=...' header line must come before the corners");
    }
    if (!have_columns) {
      if (line != "image,corner,u_px,v_px") {
        return fail("expected the column line 'image,corner,u_px,v_px', got '" + line + "'");
      }
      have_columns = true;
      continue;
    }
    const std::size_t comma = line.find(',');
    if (comma == std::string::npos || comma == 0) {
      return fail("expected 'image,corner,u_px,v_px', got '" + line + "'");
    }
    const std::string image = line.substr(0, comma);
    long corner = -1;
    double u = NAN;
    double v = NAN;
    char tail = 0;
    if (std::sscanf(line.c_str() + comma + 1, "%ld,%lf,%lf%c", &corner, &u, &v, &tail) != 3 || !std::isfinite(u) ||
        !std::isfinite(v)) {
      return fail("expected 'image,corner,u_px,v_px' with an integer corner and finite pixel coordinates, got '" +
                  line + "'");
    }
    auto [it, inserted] = view_index.try_emplace(image, set.views.size());
    if (inserted) {
      set.views.push_back(ViewCorners{image, {}});
    }
    ViewCorners& view = set.views[it->second];
    if (corner != static_cast<long>(view.px.size()) || corner >= set.board.corner_count()) {
      return fail("corner " + std::to_string(corner) + " of image '" + image + "': expected corner " +
                  std::to_string(view.px.size()) + " (0.." + std::to_string(set.board.corner_count() - 1) +
                  ", in order)");
    }
    if (u < -0.5 || v < -0.5 || u > set.width_px - 0.5 || v > set.height_px - 0.5) {
      return fail("corner outside the " + std::to_string(set.width_px) + "x" + std::to_string(set.height_px) +
                  " image: '" + line + "'");
    }
    view.px.emplace_back(u, v);
  }
  if (!have_columns) {
    error = path + ": no corners (expected the header, the column line and one line per corner)";
    return false;
  }
  for (const ViewCorners& v : set.views) {
    if (static_cast<int>(v.px.size()) != set.board.corner_count()) {
      error = path + ": image '" + v.image + "' has " + std::to_string(v.px.size()) + " corners, expected " +
              std::to_string(set.board.corner_count()) + " (every corner of the board)";
      return false;
    }
  }
  if (set.views.empty()) {
    error = path + ": no views";
    return false;
  }
  out = std::move(set);
  return true;
}

}  // namespace saflip::calib
