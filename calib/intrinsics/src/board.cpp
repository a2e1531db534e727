#include "saflip/calib/board.hpp"

#include <cmath>
#include <cstdio>

namespace saflip::calib {

bool parse_board(const std::string& text, double square_m, BoardSpec& out, std::string& error) {
  int cols = 0;
  int rows = 0;
  char tail = 0;
  if (std::sscanf(text.c_str(), "%dx%d%c", &cols, &rows, &tail) != 2 || cols < 2 || rows < 2 || cols > 100 ||
      rows > 100) {
    error = "--board: expected COLSxROWS inner corners (each 2..100), e.g. 9x6, got '" + text + "'";
    return false;
  }
  if (cols == rows) {
    error = "--board: a square board (" + text +
            ") has no unique corner order under a quarter turn; use one with unequal counts, e.g. 9x6";
    return false;
  }
  if (!(std::isfinite(square_m) && square_m > 0.0 && square_m < 10.0)) {
    error = "--square-m: expected the square side in metres in (0, 10), got " + std::to_string(square_m);
    return false;
  }
  out = BoardSpec{cols, rows, square_m};
  return true;
}

}  // namespace saflip::calib
