#pragma once
// The HUD drawn over a frame: speed, gear and rpm bar; ABS/TCS/ESP lamps lit amber while
// intervening, like the dashboard's; the ESP mode; lap, sector and gap times (green faster,
// red slower than the best); an optional strip chart of yaw rate against its reference and
// body slip. Text from a real font through FreeType, one glyph atlas texture, one blended
// draw call. Needs a current GLES 3 context.
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "render/frame_profile.h"
#include "render/snapshot.h"

namespace render {

struct HudSettings {
  // Fonts tried in order (Debian: fonts-dejavu-core); the first that exists is used.
  std::vector<std::string> font_paths = {
      "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf", "/usr/share/fonts/TTF/DejaVuSans.ttf",
      "/usr/share/fonts/dejavu/DejaVuSans.ttf", "/usr/local/share/fonts/DejaVuSans.ttf"};
  std::vector<std::string> bold_font_paths = {
      "/usr/share/fonts/truetype/dejavu/DejaVuSans-Bold.ttf",
      "/usr/share/fonts/TTF/DejaVuSans-Bold.ttf", "/usr/share/fonts/dejavu/DejaVuSans-Bold.ttf",
      "/usr/local/share/fonts/DejaVuSans-Bold.ttf"};
  bool show_strip_chart = true;        // when a history is passed
  double chart_yaw_scale_radps = 1.0;  // yaw rate at the chart's top edge [rad/s]
  double chart_slip_scale_deg = 10;    // body slip at the chart's top edge [deg]
};

// Pixel rectangle, origin at the top-left corner [px].
struct PixelRect {
  int x = 0, y = 0, w = 0, h = 0;
};

class Hud {
 public:
  // Loads the fonts (throws RenderError naming every path tried if none exists) and creates
  // the GL objects; needs a current context.
  explicit Hud(const HudSettings& settings = {});
  ~Hud();
  Hud(const Hud&) = delete;
  Hud& operator=(const Hud&) = delete;

  // Draws over the bound framebuffer's (0, 0, width, height) viewport. `chart` may be null.
  void draw(const FrameSnapshot& snap, int width, int height,
            const StripChartHistory* chart = nullptr);

  // A panel of text lines over the bound framebuffer (the player's notes and key help): its top
  // left corner at (x, y) [px, from the top left], sized to the lines. `highlight[i]` draws line
  // i in amber (a warning such as "behind real time"); missing entries are plain. A tab in a
  // line starts a second, aligned column (key, then what it does).
  void drawNotes(const std::vector<std::string>& lines, const std::vector<bool>& highlight, int x,
                 int y, int width, int height);

  // Benchmarks only: each draw() and drawNotes() books its text layout ("hud layout") and its
  // drawing ("hud draw") into `profiler` (see render/frame_profile.h). Null: off.
  void setProfiler(FrameProfiler* profiler);

  // Where the panels are for a frame size (tests look there).
  static PixelRect speedBox(int width, int height);
  static PixelRect lampBox(int width, int height);
  static PixelRect lapBox(int width, int height);
  static PixelRect chartBox(int width, int height);

  // "1:23.456" (negative: "--:--.---").
  static std::string formatLapTime(double t_s);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace render
