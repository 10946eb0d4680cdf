#include "viz/input/keyboard_emg.hpp"

#include <algorithm>

namespace forearm::viz {

namespace {

// GLFW key codes, spelled out so this file needs no GLFW header (it is built without GUI too).
constexpr int kKeyJ = 74;
constexpr int kKeyK = 75;
constexpr int kKeyLeftShift = 340;
constexpr int kKeyRightShift = 344;

}  // namespace

int keyboard_emg_channel(int glfw_key) {
  if (glfw_key == kKeyJ) return 0;
  if (glfw_key == kKeyK) return 1;
  return -1;
}

bool KeyboardEmg::key_pressed(int key) {
  if (key == kKeyLeftShift || key == kKeyRightShift) {
    shift_ = true;
    return true;
  }
  const int c = keyboard_emg_channel(key);
  if (c < 0) return false;
  if (!held_[c]) fast_[c] = shift_;  // key repeat must not turn a slow hold into a fast one
  held_[c] = true;
  return true;
}

bool KeyboardEmg::key_released(int key) {
  if (key == kKeyLeftShift || key == kKeyRightShift) {
    shift_ = false;
    return true;
  }
  const int c = keyboard_emg_channel(key);
  if (c < 0) return false;
  held_[c] = false;
  return true;
}

const std::array<double, KeyboardEmg::kChannels>& KeyboardEmg::advance(double dt_s) {
  if (!(dt_s > 0)) return envelope_v_;
  for (int c = 0; c < kChannels; ++c) {
    double& u = envelope_v_[c];
    if (held_[c])
      u = std::min(u + (fast_[c] ? kKeyboardEmgFastRiseVPerS : kKeyboardEmgRiseVPerS) * dt_s,
                   kKeyboardEmgMaxV);
    else
      u = std::max(u - kKeyboardEmgFallVPerS * dt_s, kKeyboardEmgRestV);
  }
  return envelope_v_;
}

}  // namespace forearm::viz
