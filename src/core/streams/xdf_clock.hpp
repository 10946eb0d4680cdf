#pragma once
// The clock synchronisation of an XDF stream as pyxdf's load_xdf makes it (synchronize_clocks and
// handle_clock_resets at their defaults): the stream's clock offsets, measured by the recorder
// now and then, split into segments where the stream's clock was reset, and one robust linear fit
// offset ≈ a + b·t per segment. xdf_file.hpp applies them to every sample.

#include <cstddef>
#include <utility>
#include <vector>

namespace forearm {

struct XdfClockOffset {
  double collection_time_s = 0.0;  // on the stream's clock
  double offset_s = 0.0;           // add to the stream's time to get the recorder's
};

// pyxdf's _robust_fit of offsets over collection times with its default winsor threshold
// (1e-4 s): returns {a, b} with offset ≈ a + b·t.
std::pair<double, double> xdf_clock_fit(const std::vector<XdfClockOffset>& offsets);
// pyxdf's _detect_clock_resets with its defaults: [first, last] offset indices of each segment.
std::vector<std::pair<size_t, size_t>> xdf_clock_segments(
    const std::vector<XdfClockOffset>& offsets);

}  // namespace forearm
