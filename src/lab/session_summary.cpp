#include "lab/session_summary.hpp"

#include "bus/log_reader.hpp"

#include "forearm/acquire_status_t.hpp"
#include "forearm/setpoint_t.hpp"
#include "forearm/tracker_status_t.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <cmath>

namespace forearm::lab {

SessionSummary summarize_session_log(const std::string& log_path, const bus::Channels& ch) {
  SessionSummary s;
  const std::string imu = ch.imu(), acq = ch.acquire_status(), trk = ch.tracker_status(),
                    sp = ch.setpoint();
  acquire_status_t a;
  tracker_status_t t;
  setpoint_t p;
  // A protocol session runs a new source and a new tracker per block, each counting from zero:
  // a count that falls starts a new process, whose counts add to the earlier ones' last.
  struct Running {
    int64_t done = 0, last = -1;
    void see(int64_t v) {
      if (last >= 0 && v < last) done += last;
      last = v;
    }
    int64_t total() const { return last < 0 ? -1 : done + last; }
  } published, received, gaps, missing;
  s.events = bus::for_each_log_event(log_path, [&](const bus::LogEvent& e) {
    ++s.events_per_channel[*e.channel];
    if (*e.channel == imu) {
      ++s.imu_logged;
    } else if (*e.channel == acq) {
      if (!bus::decode(e, a)) {
        ++s.undecodable;
        return;
      }
      published.see(a.imu_published);
    } else if (*e.channel == trk) {
      if (!bus::decode(e, t)) {
        ++s.undecodable;
        return;
      }
      // A new tracker's first count is below the last one's: gaps and losses restart with it.
      const bool new_tracker = received.last >= 0 && t.samples_received < received.last;
      received.see(t.samples_received);
      if (new_tracker) {
        gaps.done += gaps.last;
        missing.done += missing.last;
        gaps.last = missing.last = -1;
      }
      gaps.see(t.gaps);
      missing.see(t.samples_missing);
    } else if (*e.channel == sp) {
      if (!bus::decode(e, p)) {
        ++s.undecodable;
        return;
      }
      ++s.setpoints;
      if (p.active) ++s.active_setpoints;
      const Vec2 phi(p.phi_rad[0], p.phi_rad[1]);
      s.phi_min_rad = s.phi_min_rad.cwiseMin(phi);
      s.phi_max_rad = s.phi_max_rad.cwiseMax(phi);
    }
  });
  s.imu_published = published.total();
  s.tracker_received = received.total();
  s.tracker_gaps = gaps.total();
  s.tracker_missing = missing.total();
  return s;
}

std::string format_summary(const SessionSummary& s) {
  std::string out;
  out += fmt::format("  IMU samples published  {}\n", s.imu_published);
  out += fmt::format("  IMU samples logged     {}\n", s.imu_logged);
  out += fmt::format("  received by tracker    {}  (dropped {}, gaps {}, missing {})\n",
                     s.tracker_received, s.dropped(), s.tracker_gaps, s.tracker_missing);
  out += fmt::format("  set-points             {}  ({} with control active)\n", s.setpoints,
                     s.active_setpoints);
  if (s.setpoints > 0) {
    out += fmt::format("  phi1 range             {:.1f} .. {:.1f} deg\n",
                       rad_to_deg(s.phi_min_rad.x()), rad_to_deg(s.phi_max_rad.x()));
    out += fmt::format("  phi2 range             {:.1f} .. {:.1f} deg\n",
                       rad_to_deg(s.phi_min_rad.y()), rad_to_deg(s.phi_max_rad.y()));
  }
  out += fmt::format("  log events             {}", s.events);
  if (s.undecodable) out += fmt::format("  ({} undecodable)", s.undecodable);
  return out + "\n";
}

std::string summary_json(const SessionSummary& s) {
  nlohmann::json j;
  j["imu_published"] = s.imu_published;
  j["imu_logged"] = s.imu_logged;
  j["tracker_received"] = s.tracker_received;
  j["dropped"] = s.dropped();
  j["tracker_gaps"] = s.tracker_gaps;
  j["tracker_missing"] = s.tracker_missing;
  j["setpoints"] = s.setpoints;
  j["active_setpoints"] = s.active_setpoints;
  if (s.setpoints > 0) {
    j["phi1_min_deg"] = rad_to_deg(s.phi_min_rad.x());
    j["phi1_max_deg"] = rad_to_deg(s.phi_max_rad.x());
    j["phi2_min_deg"] = rad_to_deg(s.phi_min_rad.y());
    j["phi2_max_deg"] = rad_to_deg(s.phi_max_rad.y());
  }
  j["log_events"] = s.events;
  j["events_per_channel"] = s.events_per_channel;
  j["undecodable_events"] = s.undecodable;
  return j.dump(2) + "\n";
}

std::string format_latency_line(const std::string& label, const nlohmann::json& l) {
  if (l.is_null() || !l.contains("setpoint_to_frame")) return "";
  return fmt::format("  {}  p50 {:.1f} ms, p99 {:.1f} ms, max {:.1f} ms (frame period {:.1f} ms)\n",
                     label, l["setpoint_to_frame"].value("p50_ms", 0.0),
                     l["setpoint_to_frame"].value("p99_ms", 0.0),
                     l["setpoint_to_frame"].value("max_ms", 0.0), l.value("frame_period_ms", 0.0));
}

std::string format_block_lines(const nlohmann::json& r) {
  std::string line = fmt::format("  block {:<20} {}", r.value("name", ""),
                                 r.value("outcome", r.value("state", "")));
  if (r.contains("results_summary")) {
    const auto& t = r["results_summary"];
    const auto num = [&](const char* key) {
      return t.contains(key) && t[key].is_number() ? t[key].get<double>() : NAN;
    };
    line += fmt::format(": {} trials, {} successes, CT {:.2f} s, PE {:.2f}", t.value("trials", 0),
                        t.value("successes", 0), num("mean_completion_time_s"),
                        num("mean_path_efficiency"));
  }
  line += "\n";
  if (r.contains("guided_training") && r["guided_training"].value("took_place", false)) {
    const auto& g = r["guided_training"];
    line += fmt::format(
        "    training             {} targets placed, {} reached, {:.1f} s (not in the results)\n",
        g.value("targets_placed", 0), g.value("reached", 0), g.value("duration_s", 0.0));
  }
  if (r.contains("latency")) line += format_latency_line("  set-point -> frame", r["latency"]);
  return line;
}

}  // namespace forearm::lab
