#include "noise/noise_analysis.hpp"

#include "noise/drift_prediction.hpp"

#include <cmath>
#include <cstdio>

namespace forearm {

std::vector<int> analysable_columns(const RecordInfo& info) {
  std::vector<int> c;
  for (int col = kColAx; col <= kColGz; ++col) {
    if (info.present[col]) c.push_back(col);
  }
  return c;
}

NoiseAccumulator make_noise_accumulator(const RecordInfo& info, const std::vector<int>& columns,
                                        bool first_pass, const NoiseAnalysisSettings& s) {
  NoiseAccumulator acc;
  acc.rate_hz = info.rate_hz;
  acc.columns = columns;
  acc.cumsum.resize(columns.size());
  for (auto& c : acc.cumsum) cumsum_reserve(c, info.rows);
  acc.first_pass = first_pass;
  for (int c = 0; c < kRecordCols; ++c) acc.present[c] = info.present[c];
  const int64_t L = std::llround(s.drift.bin_s * info.rate_hz);
  acc.prefix_rows = first_pass ? L * (s.drift.bins + 1) : 0;
  acc.temperature.bin_c = s.temperature_bin_c;
  return acc;
}

void noise_accumulate(NoiseAccumulator& acc, const double* rows, int64_t n) {
  for (size_t i = 0; i < acc.columns.size(); ++i)
    cumsum_append(acc.cumsum[i], rows + acc.columns[i], n, kRecordCols);
  if (acc.first_pass) {
    const bool gyro = acc.present[kColGx] && acc.present[kColGy] && acc.present[kColGz];
    const bool accel = acc.present[kColAx] && acc.present[kColAy] && acc.present[kColAz];
    for (int64_t r = 0; r < n && acc.rows + r < acc.prefix_rows; ++r) {
      const double* x = rows + r * kRecordCols;
      if (gyro) acc.gyro_prefix.emplace_back(x[kColGx], x[kColGy], x[kColGz]);
      if (accel) acc.accel_prefix.emplace_back(x[kColAx], x[kColAy], x[kColAz]);
    }
    if (acc.present[kColTemp]) {
      for (int64_t r = 0; r < n; ++r) {
        const double* x = rows + r * kRecordCols;
        double v[6];
        for (int i = 0; i < 6; ++i) v[i] = acc.present[kColAx + i] ? x[kColAx + i] : 0.0;
        temperature_bias_add(acc.temperature, x[kColTemp], v);
      }
    }
  }
  acc.rows += n;
}

std::vector<AxisNoise> finish_axes(NoiseAccumulator& acc, const NoiseAnalysisSettings& s) {
  std::vector<AxisNoise> out;
  if (acc.columns.empty()) return out;
  const int64_t n = cumsum_samples(acc.cumsum.front());
  const std::vector<int64_t> m = tau_grid(s.grid, n, acc.rate_hz);
  std::vector<const std::vector<double>*> axes;
  for (auto& c : acc.cumsum) axes.push_back(&c.s);
  const auto curves = allan_variance_axes(axes, acc.rate_hz, m, s.allan);
  for (size_t i = 0; i < acc.columns.size(); ++i) {
    AxisNoise a;
    a.column = acc.columns[i];
    a.curve = curves[i];
    a.intervals = allan_intervals(a.curve, acc.cumsum[i].s, s.allan.mode, s.confidence);
    a.terms = identify_noise(a.curve, a.intervals, s.identification);
    out.push_back(std::move(a));
  }
  acc.cumsum.clear();
  acc.cumsum.shrink_to_fit();
  return out;
}

namespace {

const AxisNoise* find_axis(const std::vector<AxisNoise>& axes, int column) {
  for (const auto& a : axes) {
    if (a.column == column) return &a;
  }
  return nullptr;
}

bool random_walks(const std::vector<AxisNoise>& axes, int first_column, std::array<double, 3>& rw) {
  for (int i = 0; i < 3; ++i) {
    const AxisNoise* a = find_axis(axes, first_column + i);
    if (!a || !a->terms.random_walk.found) return false;
    rw[i] = a->terms.random_walk.value;
  }
  return true;
}

}  // namespace

std::optional<DriftReport> finish_drift(const NoiseAccumulator& first,
                                        const std::vector<AxisNoise>& axes,
                                        const NoiseAnalysisSettings& s, std::string* why_not) {
  DriftReport r;
  // The prefix holds rows only of a complete gyro or accelerometer triad; a record without one
  // is not short, it lacks the axes.
  if (first.gyro_prefix.empty() && first.accel_prefix.empty()) {
    if (why_not) *why_not = "needs all three gyro or all three accelerometer axes";
    return std::nullopt;
  }
  const int64_t have = std::max(first.gyro_prefix.size(), first.accel_prefix.size());
  r.streams = drift_streams_available(have, first.rate_hz, s.drift);
  r.bin_samples = std::llround(s.drift.bin_s * first.rate_hz);
  if (r.streams < 2) {
    if (why_not) {
      char bin[32];
      std::snprintf(bin, sizeof bin, "%g", s.drift.bin_s);
      *why_not = "record shorter than three drift bins of " + std::string(bin) + " s (" +
                 std::to_string(have) + " samples)";
    }
    return std::nullopt;
  }
  const double T = r.bin_samples / first.rate_hz;
  std::string missing;
  if (!first.gyro_prefix.empty() && random_walks(axes, kColGx, r.arw)) {
    r.angle_rad = verify_angle_drift(first.gyro_prefix, first.rate_hz, s.drift);
    for (int i = 0; i < 3; ++i)
      r.angle_ratio_at_end[i] = r.angle_rad->std[i].back() / predicted_angle_std(r.arw[i], T);
  } else {
    missing += "gyro (three axes with an identified ARW) ";
  }
  if (!first.accel_prefix.empty() && random_walks(axes, kColAx, r.vrw)) {
    r.accel = verify_velocity_position_drift(first.accel_prefix, first.rate_hz, s.drift);
    for (int i = 0; i < 3; ++i) {
      r.velocity_ratio_at_end[i] =
          r.accel->velocity_m_s.std[i].back() / predicted_velocity_std(r.vrw[i], T);
      r.position_ratio_at_end[i] =
          r.accel->position_m.std[i].back() / predicted_position_std(r.vrw[i], T);
    }
  } else {
    missing += "accelerometer (three axes with an identified VRW) ";
  }
  if (!r.angle_rad && !r.accel) {
    if (why_not) *why_not = "needs " + missing;
    return std::nullopt;
  }
  if (why_not) *why_not = missing.empty() ? "" : "not done for: " + missing;
  return r;
}

std::optional<PositionErrorResult> finish_position_error(const std::vector<AxisNoise>& axes,
                                                         double rate_hz,
                                                         const NoiseAnalysisSettings& s,
                                                         std::string* why_not) {
  std::array<double, 3> arw{}, vrw{};
  if (!random_walks(axes, kColGx, arw) || !random_walks(axes, kColAx, vrw)) {
    if (why_not) *why_not = "needs an identified ARW on gx, gy, gz and VRW on ax, ay, az";
    return std::nullopt;
  }
  PositionErrorSettings p = s.position;
  p.arw_rad_per_sqrt_s = Vec3(arw[0], arw[1], arw[2]);
  p.vrw_m_s_per_sqrt_s = Vec3(vrw[0], vrw[1], vrw[2]);
  p.rate_hz = rate_hz;
  return simulate_position_error(p);
}

}  // namespace forearm
