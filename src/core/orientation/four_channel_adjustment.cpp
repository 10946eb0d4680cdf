#include "orientation/four_channel_adjustment.hpp"

#include "common/enum_names.hpp"
#include "common/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace forearm {
namespace {

using Recording = std::vector<AdjustmentSample>;

std::string volts(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3f V", v);
  return text;
}

std::string electrode(int c) { return "electrode " + std::to_string(c + 1); }

double detection_level(const FourChannelAdjustmentSettings& s, const ChannelAdjustment& c) {
  return c.rest_mean_v + std::max(s.detect_k * c.rest_sd_v, s.detect_min_v);
}

// Rest mean and SD of each channel; false names the channel without a finite sample.
bool rest_figures(const Recording& rest, ChannelAdjustment (&channel)[2], std::string& why) {
  for (int c = 0; c < 2; ++c) {
    double sum = 0, sum2 = 0;
    int n = 0;
    for (const auto& x : rest) {
      if (!std::isfinite(x.u_v[c])) continue;
      sum += x.u_v[c];
      sum2 += x.u_v[c] * x.u_v[c];
      ++n;
    }
    if (n < 2) {
      why = electrode(c) + " gave no signal at rest";
      return false;
    }
    channel[c].rest_mean_v = sum / n;
    channel[c].rest_sd_v =
        std::sqrt(std::max(0.0, sum2 / n - channel[c].rest_mean_v * channel[c].rest_mean_v));
  }
  return true;
}

struct Contraction {
  size_t first = 0, last = 0;  // sample indices, inclusive
};

// The stretches of channel c above `level` lasting at least min_s.
std::vector<Contraction> contractions(const Recording& r, int c, double level, double min_s) {
  std::vector<Contraction> out;
  bool in = false;
  size_t first = 0;
  for (size_t i = 0; i <= r.size(); ++i) {
    const bool above = i < r.size() && r[i].u_v[c] > level;
    if (above && !in) {
      in = true;
      first = i;
    } else if (!above && in) {
      in = false;
      if (r[i - 1].t_s - r[first].t_s >= min_s) out.push_back({first, i - 1});
    }
  }
  return out;
}

// One contraction's level (the mean of its plateau: samples at or above 80 % of its peak) and
// whether it clips (flagged saturated, or a flat top).
struct ContractionLevel {
  double level_v = 0, peak_v = 0;
  size_t peak_index = 0;
  bool clipped = false;
};

ContractionLevel contraction_level(const FourChannelAdjustmentSettings& s, const Recording& r,
                                   int c, const Contraction& k) {
  ContractionLevel out;
  int saturated = 0;
  for (size_t i = k.first; i <= k.last; ++i) {
    if (r[i].u_v[c] > out.peak_v) {
      out.peak_v = r[i].u_v[c];
      out.peak_index = i;
    }
    saturated += r[i].saturated ? 1 : 0;
  }
  double sum = 0;
  int n = 0, at_peak = 0;
  for (size_t i = k.first; i <= k.last; ++i) {
    const double u = r[i].u_v[c];
    if (u >= 0.8 * out.peak_v) {
      sum += u;
      ++n;
    }
    if (u >= out.peak_v * (1.0 - 1e-4)) ++at_peak;
  }
  out.level_v = sum / std::max(n, 1);
  const double count = double(k.last - k.first + 1);
  out.clipped = saturated > 0.01 * count || at_peak > s.flat_top_share * count;
  return out;
}

// From the last sample below U_on before the contraction first reaches U_high, to that
// crossing, both interpolated linearly between samples. NaN when it never reaches U_high.
double rise_time(const Recording& r, int c, const Contraction& k, double u_on, double u_high) {
  size_t h = k.first;
  while (h <= k.last && !(r[h].u_v[c] >= u_high)) ++h;
  if (h > k.last || h == 0) return NAN;
  size_t o = h - 1;
  while (o > 0 && !(r[o].u_v[c] < u_on)) --o;
  auto crossing = [&](size_t i, double level) {  // between i and i + 1
    const double a = r[i].u_v[c], b = r[i + 1].u_v[c];
    const double f = b != a ? std::clamp((level - a) / (b - a), 0.0, 1.0) : 0.0;
    return r[i].t_s + f * (r[i + 1].t_s - r[i].t_s);
  };
  return crossing(h - 1, u_high) - crossing(o, u_on);
}

FourChannelAdjustmentResult refuse(FourChannelAdjustmentResult r, const std::string& why) {
  r.accepted = false;
  r.reason = why;
  return r;
}

}  // namespace

constexpr EnumNames<AdjustmentStep, 5> kAdjustmentStepNames{
    {{AdjustmentStep::kRest, "rest"},
     {AdjustmentStep::kMaximal, "maximal"},
     {AdjustmentStep::kModerate, "moderate"},
     {AdjustmentStep::kProposed, "proposed"},
     {AdjustmentStep::kRefused, "refused"}}};

const char* to_string(AdjustmentStep step) { return enum_name(kAdjustmentStepNames, step); }

void validate(const FourChannelAdjustmentSettings& s) {
  auto positive = [](double v, const char* field) {
    if (!(v > 0.0))
      throw std::invalid_argument(std::string("four-channel adjustment: ") + field +
                                  " must be positive");
  };
  positive(s.rest_s, "rest_s");
  positive(s.step_timeout_s, "step_timeout_s");
  positive(s.detect_k, "detect_k");
  positive(s.detect_min_v, "detect_min_v");
  positive(s.min_contraction_s, "min_contraction_s");
  positive(s.on_k, "on_k");
  positive(s.rise_factor, "rise_factor");
  positive(s.t_s_min, "t_s_min");
  if (s.repeats < 1) throw std::invalid_argument("four-channel adjustment: repeats must be >= 1");
  if (!(s.on_fraction >= 0.0 && s.on_fraction < 1.0))
    throw std::invalid_argument("four-channel adjustment: on_fraction must be in [0, 1)");
  if (!(s.high_fraction >= 0.0 && s.high_fraction <= 1.0))
    throw std::invalid_argument("four-channel adjustment: high_fraction must be in [0, 1]");
  if (!(s.t_s_max >= s.t_s_min))
    throw std::invalid_argument("four-channel adjustment: t_s_max must be >= t_s_min");
  if (!(s.min_moderate_ratio > 1.0))
    throw std::invalid_argument("four-channel adjustment: min_moderate_ratio must exceed 1");
  if (!(s.flat_top_share > 0.0 && s.flat_top_share <= 1.0))
    throw std::invalid_argument("four-channel adjustment: flat_top_share must be in (0, 1]");
}

void four_channel_adjustment_start(FourChannelAdjustmentState& state) { state = {}; }

int four_channel_adjustment_steps_done(const FourChannelAdjustmentState& state) {
  return state.step == AdjustmentStep::kProposed ? kFourChannelAdjustmentSteps : state.index;
}

std::string four_channel_adjustment_guidance(const FourChannelAdjustmentSettings& s,
                                             const FourChannelAdjustmentState& st) {
  const std::string count = " (" + std::to_string(std::min(st.contractions + 1, s.repeats)) +
                            " of " + std::to_string(s.repeats) + ")";
  switch (st.step) {
    case AdjustmentStep::kRest: {
      char text[96];
      std::snprintf(text, sizeof text,
                    "sEMG adjustment: relax both muscles and keep still (%.0f s)", s.rest_s);
      return text;
    }
    case AdjustmentStep::kMaximal:
      return "sEMG adjustment, " + electrode(st.electrode) +
             ": contract fast and as hard as you can, hold about 1 s, relax" + count;
    case AdjustmentStep::kModerate:
      return "sEMG adjustment, " + electrode(st.electrode) +
             ": contract moderately, at a level you could hold for a while, relax" + count;
    case AdjustmentStep::kProposed:
      return "sEMG adjustment proposed: " + st.result.reason + "; accept or adjust";
    case AdjustmentStep::kRefused:
      return "sEMG adjustment refused: " + st.result.reason;
  }
  return "";
}

FourChannelAdjustmentResult four_channel_adjustment_propose(
    const FourChannelAdjustmentSettings& s, const std::vector<AdjustmentSample> (&recorded)[5]) {
  validate(s);
  FourChannelAdjustmentResult r;
  if (!rest_figures(recorded[0], r.channel, r.reason)) return refuse(r, r.reason);
  // Levels per channel, from its maximal (step 1 + 2c) and moderate (step 2 + 2c) recordings.
  std::vector<Contraction> maximal[2];
  for (int c = 0; c < 2; ++c) {
    ChannelAdjustment& ch = r.channel[c];
    const double level = detection_level(s, ch);
    for (int moderate = 0; moderate < 2; ++moderate) {
      const Recording& rec = recorded[1 + 2 * c + moderate];
      const auto found = contractions(rec, c, level, s.min_contraction_s);
      if (found.empty())
        return refuse(r, electrode(c) + ": no " + (moderate ? "moderate" : "maximal") +
                             " contraction in the recording");
      auto& levels = moderate ? ch.moderate_levels_v : ch.maximal_levels_v;
      for (const Contraction& k : found) {
        const ContractionLevel l = contraction_level(s, rec, c, k);
        if (l.clipped && !moderate)
          return refuse(r, electrode(c) + " clips at " + volts(l.peak_v) +
                               " (saturated samples or a flat top): lower the amplifier gain");
        levels.push_back(l.level_v);
      }
      if (!moderate) maximal[c] = found;
      double sum = 0;
      for (double v : levels) sum += v;
      (moderate ? ch.moderate_v : ch.maximal_v) = sum / double(levels.size());
    }
    if (!(ch.maximal_v >= s.min_moderate_ratio * ch.moderate_v))
      return refuse(r, electrode(c) + ": moderate " + volts(ch.moderate_v) +
                           " is not clearly below maximal " + volts(ch.maximal_v) +
                           ": repeat with a lighter moderate effort");
    ch.u_on_v = std::max(ch.rest_mean_v + s.on_k * ch.rest_sd_v,
                         ch.rest_mean_v + s.on_fraction * (ch.moderate_v - ch.rest_mean_v));
    ch.u_high_v = ch.moderate_v + s.high_fraction * (ch.maximal_v - ch.moderate_v);
  }
  FourChannelSettings& p = r.proposal;
  p = s.base;
  p.u_on_v = std::max(r.channel[0].u_on_v, r.channel[1].u_on_v);
  p.u_high_v = std::min(r.channel[0].u_high_v, r.channel[1].u_high_v);
  if (!(p.u_high_v > p.u_on_v))
    return refuse(r, "U_high " + volts(p.u_high_v) + " is not above U_on " + volts(p.u_on_v) +
                         ": the electrodes' levels differ too much for one pair of thresholds");
  std::vector<double> rises;
  for (int c = 0; c < 2; ++c) {
    for (const Contraction& k : maximal[c]) {
      const double rise = rise_time(recorded[1 + 2 * c], c, k, p.u_on_v, p.u_high_v);
      if (!std::isfinite(rise))
        return refuse(
            r, electrode(c) + ": a maximal contraction never reached U_high " + volts(p.u_high_v));
      r.channel[c].rise_times_s.push_back(rise);
      rises.push_back(rise);
    }
  }
  r.rise_time_median_s = median(rises);
  p.t_s = std::clamp(s.rise_factor * r.rise_time_median_s, s.t_s_min, s.t_s_max);
  r.accepted = true;
  char text[256];
  std::snprintf(text, sizeof text,
                "U_on %.3f V (max over electrodes of rest + %.0f SD or %.0f %% of moderate), "
                "U_high %.3f V (min of moderate + %.0f %% of maximal - moderate), t_s %.2f s "
                "(%.1f x median fast rise %.3f s)",
                p.u_on_v, s.on_k, 100 * s.on_fraction, p.u_high_v, 100 * s.high_fraction, p.t_s,
                s.rise_factor, r.rise_time_median_s);
  r.reason = text;
  return r;
}

AdjustmentEvent four_channel_adjustment_step(const FourChannelAdjustmentSettings& s,
                                             FourChannelAdjustmentState& st, double t, double u1,
                                             double u2, bool saturated) {
  validate(s);
  if (st.step == AdjustmentStep::kProposed || st.step == AdjustmentStep::kRefused)
    return AdjustmentEvent::kNone;
  if (std::isnan(st.step_start_s)) st.step_start_s = t;
  AdjustmentSample x;
  x.t_s = t;
  x.u_v[0] = u1;
  x.u_v[1] = u2;
  x.saturated = saturated;
  st.samples.push_back(x);
  auto fail = [&](const std::string& why) {
    st.result = refuse(st.result, why);
    st.step = AdjustmentStep::kRefused;
    st.samples = {};
    return AdjustmentEvent::kRefused;
  };
  auto next_step = [&]() {
    st.recorded[st.index] = std::move(st.samples);
    st.samples = {};
    ++st.index;
    st.step_start_s = t;
    st.contractions = st.other_contractions = 0;
    st.in_contraction[0] = st.in_contraction[1] = false;
    if (st.index == kFourChannelAdjustmentSteps) {
      st.result = four_channel_adjustment_propose(s, st.recorded);
      st.step = st.result.accepted ? AdjustmentStep::kProposed : AdjustmentStep::kRefused;
      return st.result.accepted ? AdjustmentEvent::kProposed : AdjustmentEvent::kRefused;
    }
    st.electrode = (st.index - 1) / 2;
    st.step = st.index % 2 ? AdjustmentStep::kMaximal : AdjustmentStep::kModerate;
    return AdjustmentEvent::kStepDone;
  };
  if (st.step == AdjustmentStep::kRest) {
    if (t - st.step_start_s < s.rest_s) return AdjustmentEvent::kNone;
    std::string why;
    if (!rest_figures(st.samples, st.result.channel, why)) return fail(why);
    return next_step();
  }
  for (int c = 0; c < 2; ++c) {
    const bool above = x.u_v[c] > detection_level(s, st.result.channel[c]);
    if (above && !st.in_contraction[c]) {
      st.in_contraction[c] = true;
      st.contraction_start_s[c] = t;
    } else if (!above && st.in_contraction[c]) {
      st.in_contraction[c] = false;
      if (t - st.contraction_start_s[c] >= s.min_contraction_s)
        ++(c == st.electrode ? st.contractions : st.other_contractions);
    }
  }
  const int other = 1 - st.electrode;
  if (st.contractions == 0 && st.other_contractions >= s.repeats)
    return fail(electrode(other) + " contracted where " + electrode(st.electrode) +
                " was asked for: are the electrodes swapped?");
  if (st.contractions >= s.repeats && !st.in_contraction[0] && !st.in_contraction[1])
    return next_step();
  if (t - st.step_start_s > s.step_timeout_s)
    return fail(std::string("no ") + to_string(st.step) + " contraction of " +
                electrode(st.electrode) + " within " +
                std::to_string(int(std::lround(s.step_timeout_s))) + " s (" +
                std::to_string(st.contractions) + " of " + std::to_string(s.repeats) + ")");
  return AdjustmentEvent::kNone;
}

}  // namespace forearm
