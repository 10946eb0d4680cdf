#include "lab/alignment_driver.hpp"

#include "bus/lcm_connection.hpp"
#include "lab/json_file.hpp"

#include <fmt/format.h>

namespace forearm::lab {

nlohmann::json alignment_json(const alignment_t& m) {
  return {{"utime", m.utime},
          {"alignment_id", m.alignment_id},
          {"accepted", m.accepted},
          {"reason", m.reason},
          {"q_sb_wxyz", {m.q_sb[0], m.q_sb[1], m.q_sb[2], m.q_sb[3]}},
          {"axis_angle_deg", m.axis_angle_deg},
          {"stillness_vertical_rad_s", m.stillness_vertical_rad_s},
          {"stillness_horizontal_rad_s", m.stillness_horizontal_rad_s}};
}

nlohmann::json calibration_json(const calibration_t& m) {
  const auto arr = [](const double* v, int n) { return std::vector<double>(v, v + n); };
  return {{"utime", m.utime},
          {"device_id", m.device_id},
          {"calibration_id", m.calibration_id},
          {"file_path", m.file_path},
          {"accel",
           {{"T", arr(m.accel_misalignment, 9)},
            {"K", arr(m.accel_scale, 3)},
            {"b_m_s2", arr(m.accel_bias_m_s2, 3)}}},
          {"gyro",
           {{"T", arr(m.gyro_misalignment, 9)},
            {"K", arr(m.gyro_scale, 3)},
            {"b_rad_s", arr(m.gyro_bias_rad_s, 3)}}},
          {"num_poses", m.num_poses},
          {"note", "T row-major; the calibration file named here is the full record"}};
}

std::string q_sb_text(const nlohmann::json& alignment) {
  const auto& q = alignment["q_sb_wxyz"];
  return fmt::format("{:.9f},{:.9f},{:.9f},{:.9f}", q[0].get<double>(), q[1].get<double>(),
                     q[2].get<double>(), q[3].get<double>());
}

SettledWatch::SettledWatch(lcm::LCM& lcm, const bus::Channels& ch, std::filesystem::path dir)
    : dir_(std::move(dir)) {
  bus::subscribe(lcm, ch.alignment(), &SettledWatch::on_alignment, this);
  bus::subscribe(lcm, ch.calibration(), &SettledWatch::on_calibration, this);
}

void SettledWatch::on_alignment(const lcm::ReceiveBuffer*, const std::string&,
                                const alignment_t* m) {
  nlohmann::json j = alignment_json(*m);
  if (!m->accepted) {
    refused_alignments.push_back(j);
    ++refused_count;
    last_refusal = m->reason;
    return;
  }
  alignment = j;
  ++accepted_count;
  write_json_file(dir_ / "alignment.json", j);
}

void SettledWatch::on_calibration(const lcm::ReceiveBuffer*, const std::string&,
                                  const calibration_t* m) {
  calibration = calibration_json(*m);
  write_json_file(dir_ / "calibration.json", calibration);
}

std::string AlignmentDriver::Step::outcome() const {
  if (result == Result::kAccepted) return "accepted";
  if (result == Result::kNotAccepted) return "not accepted (" + ended + ")";
  return "";
}

AlignmentDriver::Step AlignmentDriver::step(double now_s, bool tracking, int accepted_count,
                                            int refused_count, const std::string& last_refusal) {
  Step s;
  s.attempt = s.ended_attempt = attempts_;
  const bool refused = refused_count > refused_before_;
  if (attempts_ == 0 || now_s > deadline_s_ || refused) {
    if (attempts_ > 0) {
      s.ended = refused ? "refused: " + last_refusal
                        : fmt::format("not finished within {:.0f} s", timeout_s_);
      if (attempts_ >= kAttempts) {
        s.result = Step::Result::kNotAccepted;
        return s;
      }
    }
    if (!tracking) return s;
    s.attempt = ++attempts_;
    accepted_before_ = accepted_count;
    refused_before_ = refused_count;
    deadline_s_ = now_s + timeout_s_;
    s.send_align_start = true;
    return s;
  }
  if (accepted_count > accepted_before_) s.result = Step::Result::kAccepted;
  return s;
}

}  // namespace forearm::lab
