#pragma once
// The whole noise analysis of a static record (thesis §6.1.1–6.1.2, §6.2.2–6.2.3), fed by the
// record readers chunk by chunk and finished into plain results that forearm-allan writes out:
//   ADEV with intervals and identified terms per axis (allan_*.hpp, noise_identification.hpp),
//   drift verification on the first 5-s bins (drift_verification.hpp), position error
//   propagation from the identified ARW/VRW (position_tracking.hpp), bias versus temperature
//   (temperature_bias.hpp).
// Held in memory: the cumulative sum of each axis of this pass (8 bytes per sample and axis),
// the samples of the first (bins+1) drift bins (2505 s × 6 axes at most), the temperature bins.
// A caller short of memory runs several passes over the file, each with a subset of the axes.

#include "noise/allan_confidence.hpp"
#include "noise/allan_deviation.hpp"
#include "noise/allan_tau_grid.hpp"
#include "noise/drift_verification.hpp"
#include "noise/noise_identification.hpp"
#include "records/imu_record.hpp"
#include "noise/position_error.hpp"
#include "calibration/temperature_bias.hpp"

#include <optional>
#include <vector>

namespace forearm {

struct NoiseAnalysisSettings {
  TauGridSpec grid;
  AllanSettings allan;
  double confidence = 0.683;  // the thesis plots 1σ intervals
  NoiseIdentificationSettings identification;
  DriftVerificationSettings drift;
  PositionErrorSettings position;  // ARW/VRW are filled in from the identification
  double temperature_bin_c = 1.0;
};

struct NoiseAccumulator {
  double rate_hz = 0.0;
  std::vector<int> columns;           // canonical columns whose ADEV this pass computes
  std::vector<CumulativeSum> cumsum;  // one per column
  bool first_pass = true;             // collects the drift prefix and the temperature bins
  bool present[kRecordCols] = {};
  int64_t prefix_rows = 0;
  std::vector<Vec3> gyro_prefix, accel_prefix;
  TemperatureBiasAccumulator temperature;
  int64_t rows = 0;
};

// The canonical columns to analyse: the accelerometer and gyro axes the record has.
std::vector<int> analysable_columns(const RecordInfo& info);

NoiseAccumulator make_noise_accumulator(const RecordInfo& info, const std::vector<int>& columns,
                                        bool first_pass, const NoiseAnalysisSettings& settings);
void noise_accumulate(NoiseAccumulator& acc, const double* rows, int64_t n);

struct AxisNoise {
  int column = 0;
  std::vector<AllanPoint> curve;
  std::vector<AllanInterval> intervals;
  NoiseTerms terms;
};

// ADEV, intervals and terms of the accumulator's columns; releases the cumulative sums.
std::vector<AxisNoise> finish_axes(NoiseAccumulator& acc, const NoiseAnalysisSettings& settings);

struct DriftReport {
  int streams = 0;
  int64_t bin_samples = 0;
  std::optional<DriftSpread> angle_rad;         // gyro present
  std::optional<VelocityPositionSpread> accel;  // accelerometer present
  std::array<double, 3> arw{}, vrw{};           // used for the predictions
  std::array<double, 3> angle_ratio_at_end{}, velocity_ratio_at_end{},
      position_ratio_at_end{};  // observed/predicted
};

// From the first-pass prefix and the identified terms (axes: all of them, any order).
std::optional<DriftReport> finish_drift(const NoiseAccumulator& first,
                                        const std::vector<AxisNoise>& axes,
                                        const NoiseAnalysisSettings& settings,
                                        std::string* why_not);

std::optional<PositionErrorResult> finish_position_error(const std::vector<AxisNoise>& axes,
                                                         double rate_hz,
                                                         const NoiseAnalysisSettings& settings,
                                                         std::string* why_not);

}  // namespace forearm
