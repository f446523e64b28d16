#pragma once
// Plots of a measured g-g-v envelope (`esplab car-test --gg-plot FILE.png`).
#include <string>

#include "game/manoeuvres/gg_envelope.h"

namespace game {

// Writes the g-g diagram (a_x against a_y at the combined speeds) to `png_path` and the limits
// against speed to the same name with "-speed" before ".png"; each also as .svg. Returns the
// second path. Throws std::runtime_error naming a file that could not be written.
std::string writeGgPlots(const GgEnvelopeResult& r, const std::string& png_path);

}  // namespace game
