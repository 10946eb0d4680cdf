#include "noise/allan_tau_grid.hpp"

#include "common/text.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace forearm {

TauGridSpec parse_tau_grid(const std::string& text) {
  TauGridSpec spec;
  auto bad = [&](const std::string& why) {
    return std::invalid_argument("tau grid '" + text + "': " + why +
                                 " (expected octave, decade, log:N, all or list:TAU,TAU,... in s)");
  };
  if (text == "octave") {
    spec.kind = TauGridKind::kOctave;
  } else if (text == "decade") {
    spec.kind = TauGridKind::kDecade;
  } else if (text == "all") {
    spec.kind = TauGridKind::kAll;
  } else if (text.rfind("log:", 0) == 0) {
    spec.kind = TauGridKind::kLog;
    size_t used = 0;
    int n = 0;
    try {
      n = std::stoi(text.substr(4), &used);
    } catch (...) {
      throw bad("N is not an integer");
    }
    if (used != text.size() - 4) throw bad("N is not an integer");
    if (n < 2) throw bad("N must be at least 2");
    spec.log_points = n;
  } else if (text.rfind("list:", 0) == 0) {
    spec.kind = TauGridKind::kList;
    std::stringstream in(text.substr(5));
    std::string item;
    while (std::getline(in, item, ',')) {
      const std::optional<double> v = to_double(item);
      if (!v) throw bad("'" + item + "' is not a number");
      if (!(*v > 0)) throw bad("'" + item + "' is not a positive number");
      spec.taus_s.push_back(*v);
    }
    if (spec.taus_s.empty()) throw bad("empty list");
  } else {
    throw bad("unknown grid");
  }
  return spec;
}

std::string tau_grid_name(const TauGridSpec& spec) {
  switch (spec.kind) {
    case TauGridKind::kOctave:
      return "octave";
    case TauGridKind::kDecade:
      return "decade";
    case TauGridKind::kAll:
      return "all";
    case TauGridKind::kLog:
      return "log:" + std::to_string(spec.log_points);
    case TauGridKind::kList: {
      std::ostringstream o;
      o << "list:";
      for (size_t i = 0; i < spec.taus_s.size(); ++i) o << (i ? "," : "") << spec.taus_s[i];
      return o.str();
    }
  }
  return "?";
}

int64_t max_averaging_factor(int64_t n_samples) { return n_samples / 2; }

std::vector<int64_t> tau_grid(const TauGridSpec& spec, int64_t n, double rate_hz) {
  if (!(rate_hz > 0)) throw std::invalid_argument("tau grid: sample rate must be positive");
  const int64_t m_max = max_averaging_factor(n);
  const double T = n / rate_hz;
  if (m_max < 1) {
    throw std::invalid_argument("record too short: " + std::to_string(n) +
                                " samples; the Allan deviation needs at least 2");
  }
  std::vector<int64_t> m;
  switch (spec.kind) {
    case TauGridKind::kOctave:
      for (int64_t v = 1; v <= m_max; v *= 2) m.push_back(v);
      break;
    case TauGridKind::kDecade:
      for (int64_t d = 1; d <= m_max; d *= 10) {
        for (int64_t f : {1, 2, 4}) {
          if (f * d <= m_max) m.push_back(f * d);
        }
      }
      break;
    case TauGridKind::kAll:
      for (int64_t v = 1; v <= m_max; ++v) m.push_back(v);
      break;
    case TauGridKind::kLog: {
      // N distinct m from 1 to m_max, log-spaced; where log spacing would step by less than one
      // sample (the short end), consecutive integers instead. Fewer only when m_max < N.
      const int64_t count = std::min<int64_t>(spec.log_points, m_max);
      m.push_back(1);
      for (int64_t k = 1; k < count; ++k) {
        const double prev = static_cast<double>(m.back());
        const int64_t left = count - k;  // points still to place, the last one at m_max
        const double ratio = std::pow(static_cast<double>(m_max) / prev, 1.0 / left);
        int64_t next = std::max<int64_t>(m.back() + 1, std::llround(prev * ratio));
        next = std::min<int64_t>(next, m_max - (left - 1));
        m.push_back(next);
      }
      break;
    }
    case TauGridKind::kList:
      for (double tau : spec.taus_s) {
        const int64_t v = std::llround(tau * rate_hz);
        if (v < 1) {
          std::ostringstream o;
          o << "tau " << tau << " s is shorter than one sample period (" << 1.0 / rate_hz << " s)";
          throw std::invalid_argument(o.str());
        }
        if (v > m_max) {
          std::ostringstream o;
          o << "record too short for tau " << tau << " s: " << n << " samples = " << T << " s at "
            << rate_hz << " Hz allow tau up to " << m_max / rate_hz << " s (two clusters)";
          throw std::invalid_argument(o.str());
        }
        m.push_back(v);
      }
      break;
  }
  std::sort(m.begin(), m.end());
  m.erase(std::unique(m.begin(), m.end()), m.end());
  return m;
}

}  // namespace forearm
