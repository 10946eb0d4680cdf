#include "acquisition/replay_source.hpp"

#include "bus/clock.hpp"
#include "bus/convert.hpp"
#include "bus/log_reader.hpp"
#include "common/lcm_log_magic.hpp"
#include "common/text.hpp"
#include "records/imu_record_files.hpp"
#include "streams/xdf_record.hpp"

#include "forearm/emg_sample_t.hpp"
#include "forearm/imu_sample_t.hpp"
#include "forearm/imu_truth_t.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <deque>
#include <filesystem>
#include <map>
#include <sstream>
#include <stdexcept>

namespace forearm {

namespace {

std::string format_double(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}

ImuTruth truth_from_message(const imu_truth_t& m, int32_t imu_flags) {
  ImuTruth t;
  t.q_ns = Quat(m.q_ns[0], m.q_ns[1], m.q_ns[2], m.q_ns[3]);
  t.q_sb = Quat(m.q_sb[0], m.q_sb[1], m.q_sb[2], m.q_sb[3]);
  t.omega_s_rad_s = bus::to_vec3(m.omega_s_rad_s);
  t.specific_force_s_m_s2 = bus::to_vec3(m.specific_force_s_m_s2);
  t.gyro_bias_rad_s = bus::to_vec3(m.gyro_bias_rad_s);
  t.accel_bias_m_s2 = bus::to_vec3(m.accel_bias_m_s2);
  t.temperature_c = m.temperature_c;
  t.gyro_saturated = (imu_flags & imu_sample_t::FLAG_GYRO_SATURATED) != 0;
  t.accel_saturated = (imu_flags & imu_sample_t::FLAG_ACCEL_SATURATED) != 0;
  return t;
}

// ---- lcm-logger log ---------------------------------------------------------------------------

class LogReplayReader : public ReplayReader {
 public:
  LogReplayReader(const std::string& path, const std::string& channel)
      : path_(path), imu_(channel), reader_(path) {
    // IMU_TRUTH and EMG travel beside IMU under the same prefix (bus/channels.hpp).
    if (ends_with(channel, "IMU")) {
      const std::string prefix = channel.substr(0, channel.size() - 3);
      truth_ = prefix + "IMU_TRUTH";
      emg_ = prefix + "EMG";
    }
    probe();
  }

  bool next(SourceReading& out) override {
    // A few samples of look-ahead, so that a truth or EMG event logged just before or after
    // its sample still finds it.
    while (pending_.size() <= kLookAhead && !eof_) read_event();
    if (pending_.empty()) return false;
    out = std::move(pending_.front().reading);
    pending_.pop_front();
    return true;
  }

  std::string device_id() const override { return device_id_; }
  double rate_hz() const override { return rate_hz_; }
  std::string motion() const override { return motion_; }
  std::string damage() const override { return reader_.end().damage; }
  std::string description() const override { return "'" + path_ + "' channel " + imu_; }

 private:
  static constexpr size_t kLookAhead = 8;
  static constexpr size_t kMaxEarly = 64;

  struct Pending {
    SourceReading reading;
    bool has_emg = false;
  };

  // The device id, the nominal rate and the motion name come from the first samples; a log
  // without a single sample on the channel is an error that lists what the log does have.
  void probe() {
    bus::LogReader r(path_);
    std::vector<double> times;
    std::map<std::string, int64_t> channels;
    imu_sample_t m;
    imu_truth_t t;
    bool have_motion = truth_.empty();
    while (const bus::LogEvent* e = r.next()) {
      if (*e->channel == imu_) {
        if (!bus::decode(*e, m)) {
          // Damage after the first samples is the replay's to report, where it stops.
          if (!times.empty()) break;
          throw std::runtime_error("'" + path_ + "': event " + std::to_string(r.end().events) +
                                   " on channel " + imu_ + " is not an imu_sample_t");
        }
        if (times.empty()) device_id_ = m.device_id;
        times.push_back(double(m.device_time_us) * 1e-6);
      } else if (!have_motion && *e->channel == truth_ && bus::decode(*e, t)) {
        motion_ = t.motion;
        have_motion = true;
      } else if (times.empty()) {
        ++channels[*e->channel];
      }
      if (times.size() >= 2000 && have_motion) break;
    }
    if (times.empty()) {
      std::string seen;
      int listed = 0;
      for (const auto& [name, n] : channels) {
        if (listed++ == 12) {
          seen += ", …";
          break;
        }
        seen += (seen.empty() ? "" : ", ") + name + " (" + std::to_string(n) + ")";
      }
      std::string msg = "'" + path_ + "': no imu_sample_t events on channel '" + imu_ + "'";
      msg += seen.empty() ? " (the log has no intact events)" : "; the log has " + seen;
      if (r.end().damaged()) msg += "; " + r.end().damage;
      throw std::runtime_error(msg + "; pick the channel with --replay-channel");
    }
    rate_hz_ = 0.0;
    if (times.size() >= 2) {
      try {
        rate_hz_ = rate_from_timestamps(times, description());
      } catch (const std::runtime_error&) {
        rate_hz_ = 0.0;  // timestamps that do not increase say nothing of the rate; replay anyway
      }
    }
  }

  void read_event() {
    const bus::LogEvent* e = reader_.next();
    if (!e) {
      eof_ = true;
      return;
    }
    const std::string& ch = *e->channel;
    if (ch == imu_) {
      if (!bus::decode(*e, imu_msg_)) {
        reader_.stop_at_bad_event("not an imu_sample_t on channel " + imu_);
        eof_ = true;
        return;
      }
      Pending p;
      p.reading.imu = bus::from_message(imu_msg_);
      // The node sets FLAG_TEMPERATURE_VALID and FLAG_MAG_VALID again from the values themselves.
      p.reading.flags =
          imu_msg_.flags & ~(imu_sample_t::FLAG_TEMPERATURE_VALID | imu_sample_t::FLAG_MAG_VALID);
      if (imu_msg_.flags & imu_sample_t::FLAG_MAG_VALID)
        p.reading.mag_ut = bus::to_vec3(imu_msg_.mag_ut);
      pending_.push_back(std::move(p));
      attach_early();
    } else if (ch == truth_) {
      if (!bus::decode(*e, truth_msg_)) {
        reader_.stop_at_bad_event("not an imu_truth_t on channel " + truth_);
        eof_ = true;
        return;
      }
      if (!attach_truth(truth_msg_)) keep_early(early_truth_, truth_msg_);
    } else if (ch == emg_) {
      if (!bus::decode(*e, emg_msg_)) {
        reader_.stop_at_bad_event("not an emg_sample_t on channel " + emg_);
        eof_ = true;
        return;
      }
      if (!attach_emg(emg_msg_)) keep_early(early_emg_, emg_msg_);
    }
  }

  bool attach_truth(const imu_truth_t& t) {
    for (auto it = pending_.rbegin(); it != pending_.rend(); ++it) {
      if (it->reading.imu.device_time_us == t.device_time_us && !it->reading.truth) {
        it->reading.truth = truth_from_message(t, it->reading.flags);
        return true;
      }
    }
    return false;
  }

  bool attach_emg(const emg_sample_t& m) {
    for (auto it = pending_.rbegin(); it != pending_.rend(); ++it) {
      if (it->reading.imu.device_time_us == m.device_time_us && !it->has_emg) {
        it->reading.emg_v = m.envelope_v;
        it->has_emg = true;
        return true;
      }
    }
    return false;
  }

  template <typename T>
  void keep_early(std::deque<T>& early, const T& m) {
    early.push_back(m);
    if (early.size() > kMaxEarly) early.pop_front();  // belongs to no sample in the log
  }

  void attach_early() {
    for (auto it = early_truth_.begin(); it != early_truth_.end();) {
      it = attach_truth(*it) ? early_truth_.erase(it) : it + 1;
    }
    for (auto it = early_emg_.begin(); it != early_emg_.end();) {
      it = attach_emg(*it) ? early_emg_.erase(it) : it + 1;
    }
  }

  std::string path_, imu_, truth_, emg_;
  bus::LogReader reader_;
  std::string device_id_, motion_;
  double rate_hz_ = 0.0;
  bool eof_ = false;
  std::deque<Pending> pending_;
  std::deque<imu_truth_t> early_truth_;
  std::deque<emg_sample_t> early_emg_;
  imu_sample_t imu_msg_;
  imu_truth_t truth_msg_;
  emg_sample_t emg_msg_;
};

// ---- CSV --------------------------------------------------------------------------------------

// One row of a record (records/imu_record.hpp's columns) as a reading. A CSV or an XDF stream has
// no counter: a time step of more than gap_factor nominal periods is a gap, as the readers count
// it.
SourceReading record_row_reading(const double* row, const RecordInfo& info, double gap_factor,
                                 int64_t counter, double last_t) {
  SourceReading out;
  out.imu.device_time_us = std::llround(row[kColTime] * 1e6);
  out.imu.counter = counter;
  out.imu.accel_m_s2 = Vec3(row[kColAx], row[kColAy], row[kColAz]);
  out.imu.gyro_rad_s = Vec3(row[kColGx], row[kColGy], row[kColGz]);
  out.imu.temperature_c = info.present[kColTemp] ? row[kColTemp] : NAN;
  if (counter > 0 && info.rate_hz > 0 && row[kColTime] - last_t > gap_factor / info.rate_hz) {
    out.flags |= imu_sample_t::FLAG_GAP_BEFORE;
  }
  return out;
}

// The reading part both record formats share: rows of the record stream (CsvRecordStream or
// XdfRecordStream, read in chunks) become readings, with a gap flag from the time step.
template <typename Stream>
class RecordRowReader : public ReplayReader {
 public:
  bool next(SourceReading& out) override {
    if (at_ == in_buffer_) {
      in_buffer_ = stream_->read(rows_.data(), kChunk);
      at_ = 0;
      if (in_buffer_ == 0) return false;
    }
    const double* row = rows_.data() + at_ * kRecordCols;
    ++at_;
    out = record_row_reading(row, info_, settings_.gap_factor, counter_++, last_t_);
    last_t_ = row[kColTime];
    return true;
  }
  double rate_hz() const override { return info_.rate_hz; }

 protected:
  RecordRowReader() { settings_.reject_gaps = false; }  // the record as it is, gaps and all
  void open(std::unique_ptr<Stream> stream) {
    stream_ = std::move(stream);
    rows_.resize(kChunk * kRecordCols);
  }

  RecordReadSettings settings_;
  RecordInfo info_;
  std::unique_ptr<Stream> stream_;

 private:
  static constexpr int64_t kChunk = 256;
  std::vector<double> rows_;
  int64_t in_buffer_ = 0, at_ = 0, counter_ = 0;
  double last_t_ = NAN;
};

class CsvReplayReader : public RecordRowReader<CsvRecordStream> {
 public:
  explicit CsvReplayReader(const std::string& path) : path_(path) {
    info_ = probe_csv(path, settings_);
    static const char* kNames[] = {"t", "ax", "ay", "az", "gx", "gy", "gz"};
    for (int c = kColTime; c <= kColGz; ++c) {
      if (!info_.present[c]) {
        throw std::runtime_error(
            "'" + path + "': the header has no column '" + kNames[c] +
            "'; replay needs t,ax,ay,az,gx,gy,gz[,temp_c] (s, m/s^2, rad/s, degC)");
      }
    }
    // Every line is checked before the first sample goes out.
    stream_csv(info_, settings_, [](const double*, int64_t, int64_t) {});
    open(std::make_unique<CsvRecordStream>(info_, settings_));
  }

  std::string device_id() const override {
    return "csv:" + std::filesystem::path(path_).filename().string();
  }
  std::string description() const override { return "'" + path_ + "'"; }

 private:
  std::string path_;
};

// ---- XDF --------------------------------------------------------------------------------------

class XdfReplayReader : public RecordRowReader<XdfRecordStream> {
 public:
  XdfReplayReader(const std::string& path, const XdfStreamSettings& xdf) : path_(path) {
    info_ = probe_xdf_record(path, settings_, xdf);
    // Every sample is checked before the first one goes out, as for a CSV.
    stream_xdf_record(info_, settings_, xdf, [](const double*, int64_t, int64_t) {});
    open(std::make_unique<XdfRecordStream>(info_, settings_, xdf));
    name_ = stream_->stream().name;
  }

  std::string device_id() const override { return info_.device_id; }
  std::string description() const override { return "'" + path_ + "' stream '" + name_ + "'"; }

 private:
  std::string path_, name_;
};

}  // namespace

ReplayFormat detect_replay_format(const std::string& path) {
  if (ends_with(path, ".csv")) return ReplayFormat::kCsv;
  if (ends_with(path, ".xdf") || is_xdf_file(path)) return ReplayFormat::kXdf;
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw std::runtime_error("cannot open '" + path + "': " + std::strerror(errno));
  unsigned char magic[4] = {};
  const size_t got = std::fread(magic, 1, 4, f);
  std::fclose(f);
  if (starts_with_lcm_log_magic(magic, got)) return ReplayFormat::kLcmLog;
  throw std::runtime_error(
      "'" + path +
      "': neither a .csv (t,ax,ay,az,gx,gy,gz[,temp_c]), an lcm-logger log nor an "
      "XDF file (no LCM log or XDF magic at the start)");
}

std::unique_ptr<ReplayReader> open_log_replay(const std::string& path,
                                              const std::string& imu_channel) {
  return std::make_unique<LogReplayReader>(path, imu_channel);
}

std::unique_ptr<ReplayReader> open_csv_replay(const std::string& path) {
  return std::make_unique<CsvReplayReader>(path);
}

std::unique_ptr<ReplayReader> open_xdf_replay(const std::string& path,
                                              const XdfStreamSettings& xdf) {
  return std::make_unique<XdfReplayReader>(path, xdf);
}

std::unique_ptr<ReplayReader> open_replay(const std::string& path, const std::string& imu_channel,
                                          const XdfStreamSettings& xdf) {
  switch (detect_replay_format(path)) {
    case ReplayFormat::kCsv:
      return open_csv_replay(path);
    case ReplayFormat::kXdf:
      return open_xdf_replay(path, xdf);
    case ReplayFormat::kLcmLog:
      break;
  }
  return open_log_replay(path, imu_channel);
}

// ---- pacing -----------------------------------------------------------------------------------

ReplaySource::ReplaySource(std::unique_ptr<ReplayReader> reader, double speed)
    : reader_(std::move(reader)), speed_(speed) {
  if (!(speed >= 0) || !std::isfinite(speed)) {
    throw std::invalid_argument(
        "--speed must be 0 (as fast as possible) or a positive factor, not " +
        format_double(speed));
  }
}

bool ReplaySource::peek() {
  if (next_) return true;
  if (finished_) return false;
  SourceReading r;
  if (!reader_->next(r)) {
    finished_ = true;
    return false;
  }
  next_ = std::move(r);
  return true;
}

SourceState ReplaySource::read(std::vector<SourceReading>& out, int64_t deadline_ns) {
  // At speed 0 a bounded batch per call keeps the node's status and stop checks going.
  constexpr size_t kMaxBatch = 256;
  if (start_ns_ < 0) {
    start_ns_ = bus::monotonic_ns();
    if (peek()) t0_us_ = last_t_us_ = next_->imu.device_time_us;
  }
  // A wake-up is late when it misses its deadline by more than one (replayed) period.
  const double period_ns = (rate_hz() > 0 ? 1e9 / rate_hz() : 1e6) / (speed_ > 0 ? speed_ : 1.0);
  // `out` may already hold readings (the caller's): count only what this call appends.
  const size_t before = out.size();
  while (out.size() - before < kMaxBatch) {
    if (!peek()) return SourceState::kFinished;
    const int64_t t_us = next_->imu.device_time_us;
    if (t_us < last_t_us_) {
      // The device clock went back (a reset, or two recordings in one log): pace the rest
      // from here rather than publish it all at once.
      start_ns_ = bus::monotonic_ns();
      t0_us_ = t_us;
    }
    if (speed_ > 0) {
      // Absolute deadlines from the first sample: no drift accumulates over a long replay.
      const int64_t due = start_ns_ + int64_t(std::llround(double(t_us - t0_us_) * 1e3 / speed_));
      if (due > deadline_ns) {
        if (out.size() == before) bus::sleep_until_monotonic_ns(deadline_ns);
        return SourceState::kStreaming;
      }
      if (out.size() > before && due > bus::monotonic_ns())
        return SourceState::kStreaming;  // publish what is due first
      bus::sleep_until_monotonic_ns(due);
      if (bus::monotonic_ns() - due > int64_t(period_ns)) ++late_;
    }
    last_t_us_ = t_us;
    if (next_->flags & imu_sample_t::FLAG_GAP_BEFORE) ++gaps_;
    out.push_back(std::move(*next_));
    next_.reset();
    ++replayed_;
  }
  return peek() ? SourceState::kStreaming : SourceState::kFinished;
}

std::string ReplaySource::warning() const {
  const std::string d = reader_->damage();
  return d.empty() ? std::string() : "replayed " + std::to_string(replayed_) + " IMU samples; " + d;
}

std::string ReplaySource::message() const {
  if (finished_) {
    const std::string w = warning();
    return w.empty() ? "replayed " + std::to_string(replayed_) + " IMU samples from " +
                           reader_->description()
                     : w;
  }
  return "replaying " + reader_->description() +
         (speed_ > 0 ? " at speed " + format_double(speed_) : std::string(" as fast as possible"));
}

// ---- export -----------------------------------------------------------------------------------

CsvExportReport export_replay_csv(const std::string& input, const std::string& imu_channel,
                                  const std::string& csv_path, const XdfStreamSettings& xdf) {
  // The header must say whether there is a temperature column before the first row is out.
  bool all_temperature = true;
  {
    std::unique_ptr<ReplayReader> r = open_replay(input, imu_channel, xdf);
    SourceReading x;
    while (all_temperature && r->next(x)) all_temperature = std::isfinite(x.imu.temperature_c);
  }
  std::unique_ptr<ReplayReader> r = open_replay(input, imu_channel, xdf);
  CsvRecordWriter w(csv_path, all_temperature,
                    {"forearm IMU samples from " + r->description() + ", device " + r->device_id(),
                     "t: device clock, s; ax ay az: m/s^2; gx gy gz: rad/s" +
                         std::string(all_temperature ? "; temp_c: degC" : "")});
  CsvExportReport report;
  SourceReading x;
  double row[kRecordCols];
  while (r->next(x)) {
    row[kColTime] = double(x.imu.device_time_us) * 1e-6;
    for (int k = 0; k < 3; ++k) {
      row[kColAx + k] = x.imu.accel_m_s2[k];
      row[kColGx + k] = x.imu.gyro_rad_s[k];
    }
    row[kColTemp] = x.imu.temperature_c;
    w.write(row);
    if (x.flags & imu_sample_t::FLAG_GAP_BEFORE) ++report.gaps;
  }
  w.close();
  report.rows = w.rows();
  report.damage = r->damage();
  return report;
}

}  // namespace forearm
