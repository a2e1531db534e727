#include <glob.h>

#include <algorithm>
#include <filesystem>

#include "commands.hpp"

namespace saflip::calib::tool {

bool expand_images(const std::vector<std::string>& args, std::vector<std::string>& out, std::string& error) {
  namespace fs = std::filesystem;
  std::vector<std::string> files;
  for (const std::string& a : args) {
    std::error_code ec;
    if (fs::is_directory(a, ec)) {
      const std::size_t before = files.size();
      for (const auto& e : fs::directory_iterator(a, ec)) {
        std::string ext = e.path().extension().string();
        std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
        if (e.is_regular_file() &&
            (ext == ".jpg" || ext == ".jpeg" || ext == ".png" || ext == ".bmp" || ext == ".tif" || ext == ".tiff")) {
          files.push_back(e.path().string());
        }
      }
      if (files.size() == before) {
        error = "--images: directory " + a + " holds no images (.jpg, .jpeg, .png, .bmp, .tif, .tiff)";
        return false;
      }
      continue;
    }
    glob_t g{};
    const int rc = glob(a.c_str(), 0, nullptr, &g);
    if (rc != 0 || g.gl_pathc == 0) {
      globfree(&g);
      error = "--images: no image matches " + a;
      return false;
    }
    for (std::size_t i = 0; i < g.gl_pathc; ++i) {
      files.emplace_back(g.gl_pathv[i]);
    }
    globfree(&g);
  }
  std::sort(files.begin(), files.end());
  files.erase(std::unique(files.begin(), files.end()), files.end());
  if (files.empty()) {
    error = "--images: no images given";
    return false;
  }
  out = std::move(files);
  return true;
}

}  // namespace saflip::calib::tool
