#include "viz/scenes/status_overlay.hpp"

#include "viz/gl/text2d.hpp"

#include <cmath>
#include <cstdio>
#include <vector>

namespace forearm::viz {

namespace {

constexpr float kStatusScale = 2.0f;
constexpr float kBannerScale = 2.0f;
constexpr float kBannerPaddingPx = 10.0f;
constexpr float kSimulatedTextScale = 2.0f;  // capitals 14 px high in the 18-px strip
constexpr Rgba8 kStatusActiveColour{20, 120, 20, 255};
constexpr Rgba8 kStatusInactiveColour{90, 90, 90, 255};
constexpr Rgba8 kStatusFrozenColour{200, 90, 0, 255};
constexpr Rgba8 kStatusTextColour{30, 30, 30, 255};

// Greedy word wrap; a single word wider than the line stays on a line of its own.
std::vector<std::string> wrap(const std::string& text, float max_width_px, float scale) {
  std::vector<std::string> lines;
  std::string line, word;
  auto flush_word = [&] {
    if (word.empty()) return;
    const std::string candidate = line.empty() ? word : line + " " + word;
    if (!line.empty() && text_width(candidate, scale) > max_width_px) {
      lines.push_back(line);
      line = word;
    } else {
      line = candidate;
    }
    word.clear();
  };
  for (char c : text) {
    if (c == ' ' || c == '\n') {
      flush_word();
      if (c == '\n' && !line.empty()) {
        lines.push_back(line);
        line.clear();
      }
    } else {
      word += c;
    }
  }
  flush_word();
  if (!line.empty()) lines.push_back(line);
  return lines;
}

}  // namespace

const char* status_text(const StatusLines& s) {
  if (s.frozen) return "control FROZEN: input stale";
  if (s.mouse_input) return "mouse control";
  return s.control_active ? "control ACTIVE: click to stop" : "control inactive: click to start";
}

void draw_status_lines(const StatusLines& s, int width_px, Batch2D& out) {
  TextStyle style{kStatusScale, kStatusInactiveColour, TextDirection::kLeftToRight};
  if (s.frozen)
    style.colour = kStatusFrozenColour;
  else if (s.control_active || s.mouse_input)
    style.colour = kStatusActiveColour;
  draw_text(out, kStatusInsetPx, kStatusTopPx, status_text(s), style);
  char readout[64];
  std::snprintf(readout, sizeof(readout), "φ1 %+.1f°  φ2 %+.1f°", rad_to_deg(s.phi_rad.x()),
                rad_to_deg(s.phi_rad.y()));
  style.colour = kStatusTextColour;
  draw_text(out, std::round(float(width_px) - kStatusInsetPx - text_width(readout, kStatusScale)),
            kStatusTopPx, readout, style);
  if (!s.detail.empty())
    draw_text(out, kStatusInsetPx, kStatusTopPx + kStatusLineStepPx, s.detail, style);
}

void draw_banner(const std::string& text, int width_px, Batch2D& out) {
  const float max_text_w = float(width_px) - 2 * (kStatusInsetPx + kBannerPaddingPx);
  const std::vector<std::string> lines = wrap(text, max_text_w, kBannerScale);
  if (lines.empty()) return;
  const float line_h = kFontLineHeight * kBannerScale;
  const float bottom = kBannerTopPx + 2 * kBannerPaddingPx + line_h * float(lines.size());
  out.rect(kStatusInsetPx, kBannerTopPx, float(width_px) - kStatusInsetPx, bottom,
           kBannerFillColour);
  const TextStyle style{kBannerScale, kBannerTextColour, TextDirection::kLeftToRight};
  float y = kBannerTopPx + kBannerPaddingPx;
  for (const std::string& line : lines) {
    draw_text(out, std::round((float(width_px) - text_width(line, kBannerScale)) / 2), y, line,
              style);
    y += line_h;
  }
}

std::string simulated_sensor_text(bool imu_simulated, bool emg_simulated) {
  if (imu_simulated && emg_simulated) return "SIMULATED SENSOR (IMU, EMG)";
  if (imu_simulated) return "SIMULATED SENSOR (IMU)";
  if (emg_simulated) return "SIMULATED SENSOR (EMG)";
  return "";
}

void draw_simulated_banner(const std::string& text, int width_px, int height_px, Batch2D& out) {
  if (text.empty()) return;
  const float w = float(width_px), h = float(height_px), f = kSimulatedFramePx;
  out.rect(0, 0, w, f, kSimulatedColour);
  out.rect(0, f, f, h, kSimulatedColour);
  out.rect(w - f, f, w, h, kSimulatedColour);
  out.rect(f, h - kSimulatedStripPx, w - f, h, kSimulatedColour);
  const float cap_h = kFontCapHeight * kSimulatedTextScale;
  draw_text(out, std::round((w - text_width(text, kSimulatedTextScale)) / 2),
            std::round(h - kSimulatedStripPx + (kSimulatedStripPx - cap_h) / 2), text,
            TextStyle{kSimulatedTextScale, kSimulatedTextColour, TextDirection::kLeftToRight});
}

}  // namespace forearm::viz
