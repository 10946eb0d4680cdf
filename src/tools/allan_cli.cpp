#include "tools/allan_cli.hpp"

#include "bus/cli.hpp"
#include "common/text.hpp"

#include <sstream>
#include <stdexcept>

namespace forearm {
namespace {

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, sep)) out.push_back(item);
  return out;
}

}  // namespace

void add_allan_options(CLI::App& app, AllanCliOptions& o) {
  app.add_option("INPUT", o.input,
                 "record: .lcmlog (or any lcm-logger file), .csv, .f64/.bin, .xdf")
      ->required();
  app.add_option("--out", o.out_dir, "output folder (created)")->required();
  app.add_option("--rate", o.rate_hz,
                 "sample rate in Hz (raw files without t; checked against timestamps otherwise)")
      ->check(CLI::PositiveNumber);
  app.add_option("--columns", o.columns, "raw float64: values per row")->check(CLI::PositiveNumber);
  app.add_option("--names", o.names,
                 "raw float64: column names, e.g. t,ax,ay,az,gx,gy,gz ('-' skips)");
  app.add_option("--taus", o.taus, "tau grid: octave | decade | log:N | all | list:TAU,TAU,... (s)")
      ->capture_default_str();
  app.add_flag("--non-overlapping", o.non_overlapping,
               "non-overlapping clusters (thesis eq. 3.18) instead of overlapping");
  app.add_option("--confidence", o.confidence,
                 "confidence of the intervals (0.683 = 1 sigma, as the thesis)")
      ->capture_default_str()
      ->check(CLI::Range(0.01, 0.9999));
  app.add_option("--channel", o.channel, "LCM log: IMU channel")->capture_default_str();
  app.add_option(
         "--bias-bin", o.bias_bin,
         "drift check: bias from the bin preceding each stream, or one bin before the first")
      ->capture_default_str()
      ->check(CLI::IsMember({"preceding", "first"}));
  app.add_option("--rw-range", o.rw_range,
                 "fit the -1/2 line (ARW/VRW) on tau LO:HI s instead of searching");
  app.add_option("--rrw-range", o.rrw_range,
                 "fit the +1/2 line (RRW) on tau LO:HI s instead of searching");
  app.add_option("--max-memory-mb", o.max_memory_mb,
                 "budget for the cumulative sums; more axes take more passes")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--plots", o.plots,
                 "PNG plots via python3 scripts/allan_plots.py: auto (skip with a note) | on | off")
      ->capture_default_str()
      ->check(CLI::IsMember({"auto", "on", "off"}));
  app.add_option("--plot-script", o.plot_script, "path of allan_plots.py");
  app.add_option("--python", o.python,
                 "Python interpreter for the plots (default /usr/bin/python3, else python3)");
  app.add_flag("--quiet", o.quiet, "no progress output");
  bus::add_xdf_options(app, o.xdf_stream, &o.device_profile);
}

std::optional<TauRange> parse_tau_range(const std::string& text, const std::string& what) {
  if (text.empty()) return std::nullopt;
  const auto parts = split(text, ':');
  if (parts.size() == 2) {
    const std::optional<double> lo = to_double(parts[0]), hi = to_double(parts[1]);
    if (lo && hi && *lo > 0 && *hi >= *lo) return TauRange{*lo, *hi};
  }
  throw std::invalid_argument(what + " '" + text + "': expected LO:HI in seconds, 0 < LO <= HI");
}

AllanToolSettings allan_tool_settings(const AllanCliOptions& o) {
  AllanToolSettings t;
  t.input = o.input;
  t.out_dir = o.out_dir;
  NoiseAnalysisSettings& s = t.analysis;
  s.grid = parse_tau_grid(o.taus);
  s.allan.mode = o.non_overlapping ? AllanMode::kNonOverlapping : AllanMode::kOverlapping;
  s.confidence = o.confidence;
  s.drift.bias = parse_bias_bin(o.bias_bin);
  s.identification.white_range = parse_tau_range(o.rw_range, "--rw-range");
  s.identification.rrw_range = parse_tau_range(o.rrw_range, "--rrw-range");

  t.record.rate_hz = o.rate_hz;
  t.record.raw_columns = o.columns;
  if (!o.names.empty()) t.record.raw_names = split(o.names, ',');
  t.xdf = {o.xdf_stream, o.device_profile};
  t.log.channel = o.channel;
  t.log.rate_hz = o.rate_hz;

  t.max_memory_mb = o.max_memory_mb;
  t.plots = o.plots == "on" ? PlotMode::kOn : o.plots == "off" ? PlotMode::kOff : PlotMode::kAuto;
  t.plot_script = o.plot_script;
  t.python = o.python;
  t.quiet = o.quiet;
  return t;
}

}  // namespace forearm
