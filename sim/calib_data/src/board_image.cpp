#include "saflip/sim/calib_data/board_image.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>

#include "saflip/sim/common/random.hpp"

namespace saflip::sim {
namespace {

// Grey level of the board (or the background) where a ray meets it.
double shade(const BoardTarget& b, const Eigen::Matrix3d& R_board_camera, const Eigen::Vector3d& t_board_camera,
             const Eigen::Vector3d& n_camera, double n_dot_t, const Eigen::Vector3d& ray, const RenderOptions& o) {
  const double den = n_camera.dot(ray);
  if (std::abs(den) < 1e-12) {
    return o.background;
  }
  const double lambda = n_dot_t / den;
  if (!(lambda > 0.0)) {
    return o.background;
  }
  const Eigen::Vector3d p = R_board_camera * (lambda * ray) + t_board_camera;
  const double x = p.x() - b.min_x_m();
  const double y = p.y() - b.min_y_m();
  if (x < 0.0 || y < 0.0 || x > b.width_m() || y > b.height_m()) {
    return o.background;
  }
  // Squares span [-square, cols * square] x [-square, rows * square] in the board frame.
  const double sx = p.x() + b.square_m;
  const double sy = p.y() + b.square_m;
  if (sx < 0.0 || sy < 0.0 || sx >= (b.cols + 1) * b.square_m || sy >= (b.rows + 1) * b.square_m) {
    return o.white;
  }
  const auto i = static_cast<long>(std::floor(sx / b.square_m));
  const auto j = static_cast<long>(std::floor(sy / b.square_m));
  return (i + j) % 2 == 0 ? o.black : o.white;
}

void blur(std::vector<double>& img, int w, int h, double sigma) {
  if (sigma <= 0.0) {
    return;
  }
  const int r = static_cast<int>(std::ceil(3.0 * sigma));
  std::vector<double> k(static_cast<std::size_t>(2 * r + 1));
  double sum = 0.0;
  for (int i = -r; i <= r; ++i) {
    k[static_cast<std::size_t>(i + r)] = std::exp(-0.5 * i * i / (sigma * sigma));
    sum += k[static_cast<std::size_t>(i + r)];
  }
  for (double& x : k) {
    x /= sum;
  }
  std::vector<double> tmp(img.size());
  auto at = [](const std::vector<double>& a, int W, int x, int y) {
    return a[static_cast<std::size_t>(y) * static_cast<std::size_t>(W) + static_cast<std::size_t>(x)];
  };
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      double s = 0.0;
      for (int i = -r; i <= r; ++i) {
        s += k[static_cast<std::size_t>(i + r)] * at(img, w, std::clamp(x + i, 0, w - 1), y);
      }
      tmp[static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x)] = s;
    }
  }
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      double s = 0.0;
      for (int i = -r; i <= r; ++i) {
        s += k[static_cast<std::size_t>(i + r)] * at(tmp, w, x, std::clamp(y + i, 0, h - 1));
      }
      img[static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x)] = s;
    }
  }
}

std::uint32_t crc32(const std::uint8_t* p, std::size_t n, std::uint32_t crc = 0xFFFFFFFFU) {
  for (std::size_t i = 0; i < n; ++i) {
    crc ^= p[i];
    for (int b = 0; b < 8; ++b) {
      crc = (crc >> 1U) ^ (0xEDB88320U & (0U - (crc & 1U)));
    }
  }
  return crc;
}

void put_be32(std::vector<std::uint8_t>& out, std::uint32_t v) {
  for (int s = 24; s >= 0; s -= 8) {
    out.push_back(static_cast<std::uint8_t>(v >> static_cast<unsigned>(s)));
  }
}

void chunk(std::vector<std::uint8_t>& out, const char* type, const std::vector<std::uint8_t>& data) {
  put_be32(out, static_cast<std::uint32_t>(data.size()));
  std::vector<std::uint8_t> td(type, type + 4);
  td.insert(td.end(), data.begin(), data.end());
  out.insert(out.end(), td.begin(), td.end());
  put_be32(out, crc32(td.data(), td.size()) ^ 0xFFFFFFFFU);
}

}  // namespace

bool RayGrid::build(const camera::Intrinsics& cam) {
  cam_ = cam;
  const int w = cam.width_px;
  const int h = cam.height_px;
  rays_.assign(static_cast<std::size_t>(w + 1) * static_cast<std::size_t>(h + 1), Eigen::Vector3f::Zero());
  for (int y = 0; y <= h; ++y) {
    for (int x = 0; x <= w; ++x) {
      std::array<double, 3> r{};
      if (!camera::unproject(cam, x - 0.5, y - 0.5, r)) {
        return false;
      }
      rays_[static_cast<std::size_t>(y) * static_cast<std::size_t>(w + 1) + static_cast<std::size_t>(x)] =
          Eigen::Vector3f(static_cast<float>(r[0]), static_cast<float>(r[1]), static_cast<float>(r[2]));
    }
  }
  return true;
}

Eigen::Vector3d RayGrid::ray(double u, double v) const {
  const int w = cam_.width_px;
  const double gx = std::clamp(u + 0.5, 0.0, static_cast<double>(w));
  const double gy = std::clamp(v + 0.5, 0.0, static_cast<double>(cam_.height_px));
  const int x0 = std::min(static_cast<int>(gx), w - 1);
  const int y0 = std::min(static_cast<int>(gy), cam_.height_px - 1);
  const double fx = gx - x0;
  const double fy = gy - y0;
  auto at = [&](int x, int y) {
    return rays_[static_cast<std::size_t>(y) * static_cast<std::size_t>(w + 1) + static_cast<std::size_t>(x)]
        .cast<double>();
  };
  return (1 - fy) * ((1 - fx) * at(x0, y0) + fx * at(x0 + 1, y0)) +
         fy * ((1 - fx) * at(x0, y0 + 1) + fx * at(x0 + 1, y0 + 1));
}

void render_board(const RayGrid& rays, const BoardTarget& board, const Eigen::Isometry3d& T_camera_board,
                  const RenderOptions& opt, std::vector<std::uint8_t>& grey) {
  const int w = rays.camera().width_px;
  const int h = rays.camera().height_px;
  const Eigen::Matrix3d R_board_camera = T_camera_board.rotation().transpose();
  const Eigen::Vector3d t_board_camera = -R_board_camera * T_camera_board.translation();
  const Eigen::Vector3d n = T_camera_board.rotation().col(2);
  const double n_dot_t = n.dot(T_camera_board.translation());
  const int ss = std::max(1, opt.supersample);
  std::vector<double> img(static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      double s = 0.0;
      for (int j = 0; j < ss; ++j) {
        for (int i = 0; i < ss; ++i) {
          const double u = x - 0.5 + (i + 0.5) / ss;
          const double v = y - 0.5 + (j + 0.5) / ss;
          s += shade(board, R_board_camera, t_board_camera, n, n_dot_t, rays.ray(u, v), opt);
        }
      }
      img[static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x)] = s / (ss * ss);
    }
  }
  blur(img, w, h, opt.blur_sigma_px);
  Rng rng(opt.seed);
  grey.resize(img.size());
  for (std::size_t i = 0; i < img.size(); ++i) {
    const double g = img[i] + opt.noise_grey * rng.normal();
    grey[i] = static_cast<std::uint8_t>(std::clamp(std::lround(g), 0L, 255L));
  }
}

bool write_png_grey(const std::string& path, int width, int height, const std::vector<std::uint8_t>& grey,
                    std::string& error) {
  std::vector<std::uint8_t> ihdr;
  put_be32(ihdr, static_cast<std::uint32_t>(width));
  put_be32(ihdr, static_cast<std::uint32_t>(height));
  ihdr.insert(ihdr.end(), {8, 0, 0, 0, 0});  // 8-bit greyscale, deflate, no filter, no interlace
  // Raw scanlines, each with filter byte 0, in a zlib stream of stored blocks.
  std::vector<std::uint8_t> raw;
  raw.reserve(static_cast<std::size_t>(height) * static_cast<std::size_t>(width + 1));
  for (int y = 0; y < height; ++y) {
    raw.push_back(0);
    const auto row = grey.begin() + static_cast<std::ptrdiff_t>(y) * width;
    raw.insert(raw.end(), row, row + width);
  }
  std::vector<std::uint8_t> z = {0x78, 0x01};
  std::size_t pos = 0;
  do {
    const std::size_t n = std::min<std::size_t>(65535, raw.size() - pos);
    z.push_back(pos + n == raw.size() ? 1 : 0);
    z.push_back(static_cast<std::uint8_t>(n & 0xFFU));
    z.push_back(static_cast<std::uint8_t>(n >> 8U));
    z.push_back(static_cast<std::uint8_t>(~n & 0xFFU));
    z.push_back(static_cast<std::uint8_t>((~n >> 8U) & 0xFFU));
    z.insert(z.end(), raw.begin() + static_cast<std::ptrdiff_t>(pos),
             raw.begin() + static_cast<std::ptrdiff_t>(pos + n));
    pos += n;
  } while (pos < raw.size());
  std::uint32_t a = 1;
  std::uint32_t b = 0;
  for (std::uint8_t c : raw) {
    a = (a + c) % 65521U;
    b = (b + a) % 65521U;
  }
  put_be32(z, (b << 16U) | a);
  std::vector<std::uint8_t> png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  chunk(png, "IHDR", ihdr);
  chunk(png, "IDAT", z);
  chunk(png, "IEND", {});
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(png.data()), static_cast<std::streamsize>(png.size()));
  if (!out) {
    error = path + ": cannot write the image";
    return false;
  }
  return true;
}

}  // namespace saflip::sim
