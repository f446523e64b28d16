#pragma once
// `--size WIDTHxHEIGHT` for the commands that draw (capture, play).
#include <cstdio>
#include <stdexcept>
#include <string>

namespace game {

// "1280x720" → width, height, each 16..7680 px; anything else is bad input (exit 2).
inline void parseWindowSize(const std::string& text, int& w, int& h) {
  int a = 0, b = 0;
  char x = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &a, &x, &b, &extra) != 3 || x != 'x' || a < 16 ||
      b < 16 || a > 7680 || b > 7680)
    throw std::invalid_argument("--size '" + text + "': expected WIDTHxHEIGHT, 16..7680 px each");
  w = a;
  h = b;
}

}  // namespace game
