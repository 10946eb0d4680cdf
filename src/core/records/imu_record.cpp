#include "records/imu_record.hpp"
#include "common/statistics.hpp"

#include <algorithm>
#include <sstream>
#include <stdexcept>

namespace forearm {

const char* record_column_name(int c) {
  static const char* names[kRecordCols] = {"t_s",      "ax_m_s2",  "ay_m_s2",  "az_m_s2",
                                           "gx_rad_s", "gy_rad_s", "gz_rad_s", "temp_c"};
  return c >= 0 && c < kRecordCols ? names[c] : "?";
}

void check_timestamp(TimestampCheck& c, double t, const std::string& where) {
  if (!std::isnan(c.last_t)) {
    const double dt = t - c.last_t;
    if (!(dt > 0)) {
      std::ostringstream o;
      o.precision(12);
      o << where << ": timestamp " << t << " s does not increase (previous " << c.last_t << " s)";
      throw std::runtime_error(o.str());
    }
    if (c.reject_gaps && c.period_s > 0 && dt > c.gap_factor * c.period_s) {
      std::ostringstream o;
      o.precision(12);
      o << where << ": gap in timestamps: " << c.last_t << " s -> " << t << " s, a step of " << dt
        << " s where the period is " << c.period_s << " s (about "
        << std::llround(dt / c.period_s) - 1
        << " samples missing); the Allan deviation needs an unbroken record";
      throw std::runtime_error(o.str());
    }
  }
  c.last_t = t;
}

double rate_from_timestamps(const std::vector<double>& t, const std::string& what) {
  if (t.size() < 2) throw std::runtime_error(what + ": fewer than 2 samples, cannot tell the rate");
  std::vector<double> dt;
  for (size_t i = 1; i < t.size(); ++i) dt.push_back(t[i] - t[i - 1]);
  const double med = median(dt);
  if (!(med > 0))
    throw std::runtime_error(what + ": timestamps do not increase, cannot tell the rate");
  return 1.0 / med;
}

}  // namespace forearm
