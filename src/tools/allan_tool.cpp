#include "tools/allan_tool.hpp"

#include "common/atomic_file.hpp"
#include "noise/noise_report.hpp"
#include "streams/xdf_record.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <csignal>
#include <sys/wait.h>
#include <unistd.h>

namespace forearm {
namespace fs = std::filesystem;

namespace {

// Progress on stderr: a bar redrawn in place on a terminal; otherwise a line every 25 %, and
// only for inputs of a million rows or more.
class Progress {
 public:
  Progress(std::string what, int64_t total, bool quiet)
      : what_(std::move(what)),
        total_(total),
        tty_(isatty(2)),
        quiet_(quiet || (!tty_ && total < 1000000)) {}
  void update(int64_t done) {
    if (quiet_ || total_ <= 0) return;
    const int pct = static_cast<int>(std::min<int64_t>(100, done * 100 / total_));
    if (tty_) {
      if (pct == last_) return;
      std::fprintf(stderr, "\r%s [%-40s] %3d%%", what_.c_str(),
                   std::string(pct * 40 / 100, '#').c_str(), pct);
      if (pct == 100) std::fprintf(stderr, "\n");
    } else if (pct / 25 != last_ / 25 || last_ < 0) {
      std::fprintf(stderr, "forearm-allan: %s %d%%\n", what_.c_str(), pct);
    }
    last_ = pct;
  }

 private:
  std::string what_;
  int64_t total_;
  bool tty_, quiet_;
  int last_ = -1;
};

void write_json(const fs::path& path, const nlohmann::json& j) {
  write_file_atomically(path.string(), j.dump(2) + "\n");
}

// allan_plots.py: `given` when not empty, else next to the sources (bin/../../scripts when the
// build folder is inside the source tree), else share/forearm next to bin; "" when not found.
std::string find_plot_script(const std::string& given) {
  if (!given.empty()) return given;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return "";
  for (const fs::path& p : {exe.parent_path() / "../../scripts/allan_plots.py",
                            exe.parent_path() / "../share/forearm/allan_plots.py"}) {
    if (fs::exists(p)) return fs::canonical(p).string();
  }
  return "";
}

// `python script --wait dir`, started before the analysis so that the interpreter and
// matplotlib load while the ADEV is computed; go() lets it plot the written folder. The
// interpreter: `python`, else Debian's /usr/bin/python3 (where python3-matplotlib is installed,
// even when another python3 comes first on PATH), else python3 on PATH. Destroyed without
// go() (the analysis failed), the script sees end of input and exits without plotting.
class PlotProcess {
 public:
  PlotProcess(const std::string& script, const std::string& dir, std::string python)
      : script_(script),
        python_(python.empty() ? (fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3")
                               : std::move(python)) {
    if (script.empty()) {
      why_ = "plot script scripts/allan_plots.py not found (give --plot-script)";
      return;
    }
    int fds[2];
    if (pipe(fds) != 0) {
      why_ = "pipe failed";
      return;
    }
    pid_ = fork();
    if (pid_ < 0) {
      why_ = "fork failed";
      close(fds[0]);
      close(fds[1]);
      return;
    }
    if (pid_ == 0) {
      dup2(fds[0], 0);
      close(fds[0]);
      close(fds[1]);
      execlp(python_.c_str(), python_.c_str(), script.c_str(), "--wait", dir.c_str(),
             static_cast<char*>(nullptr));
      _exit(127);
    }
    close(fds[0]);
    fd_ = fds[1];
  }
  PlotProcess(const PlotProcess&) = delete;
  PlotProcess& operator=(const PlotProcess&) = delete;
  ~PlotProcess() { finish(); }

  // Lets the script plot and waits for it: "" on success, else why not.
  std::string go() {
    if (!why_.empty()) return why_;
    if (fd_ >= 0) {
      // The script may have died already (no Python): its exit status says why, not SIGPIPE.
      struct sigaction ign {
      }, old{};
      ign.sa_handler = SIG_IGN;
      sigaction(SIGPIPE, &ign, &old);
      const ssize_t n = write(fd_, "go\n", 3);
      (void)n;
      sigaction(SIGPIPE, &old, nullptr);
    }
    const int status = finish();
    if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return "";
    if (WIFEXITED(status) && WEXITSTATUS(status) == 127) return python_ + " not found";
    return python_ + " " + script_ + " failed (exit " +
           std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) +
           "; needs numpy and matplotlib: scripts/setup.sh installs them)";
  }

 private:
  int finish() {
    if (fd_ >= 0) close(fd_);
    fd_ = -1;
    int status = 0;
    if (pid_ > 0) waitpid(pid_, &status, 0);
    pid_ = -1;
    return status;
  }

  std::string script_, python_, why_;
  pid_t pid_ = -1;
  int fd_ = -1;
};

}  // namespace

int run_allan_tool(const AllanToolSettings& t) {
  using Clock = std::chrono::steady_clock;
  const auto t_start = Clock::now();
  const NoiseAnalysisSettings& s = t.analysis;
  const RecordFormat format = detect_record_format(t.input);
  RecordInfo info = format == RecordFormat::kCsv      ? probe_csv(t.input, t.record)
                    : format == RecordFormat::kRawF64 ? probe_raw(t.input, t.record)
                    : format == RecordFormat::kXdf    ? probe_xdf_record(t.input, t.record, t.xdf)
                                                      : bus::probe_imu_log(t.input, t.log);
  const std::vector<int> columns = analysable_columns(info);
  if (columns.empty())
    throw std::runtime_error("'" + t.input + "' has no accelerometer or gyro column");
  // Fail early, before reading, when the record is too short for the τ asked.
  tau_grid(s.grid, info.rows, info.rate_hz);
  std::optional<PlotProcess> plots;
  if (t.plots != PlotMode::kOff)
    plots.emplace(find_plot_script(t.plot_script), fs::path(t.out_dir).string(), t.python);

  // Axes per pass so that the cumulative sums fit the memory budget.
  const double per_axis_mb = (info.rows + 1) * 8.0 / 1e6;
  const int per_pass = std::max(
      1, static_cast<int>(std::min<double>(columns.size(), t.max_memory_mb / per_axis_mb)));
  NoiseReport report;
  NoiseAccumulator first;
  for (size_t begin = 0; begin < columns.size(); begin += per_pass) {
    const std::vector<int> group(columns.begin() + begin,
                                 columns.begin() + std::min(columns.size(), begin + per_pass));
    const bool first_pass = begin == 0;
    NoiseAccumulator acc = make_noise_accumulator(info, group, first_pass, s);
    std::string label = "reading";
    if (per_pass < static_cast<int>(columns.size())) {
      label += " (pass " + std::to_string(begin / per_pass + 1) + " of " +
               std::to_string((columns.size() + per_pass - 1) / per_pass) + ")";
    }
    Progress progress(label, info.rows, t.quiet);
    const RecordSink sink = [&](const double* rows, int64_t n, int64_t first_row) {
      noise_accumulate(acc, rows, n);
      progress.update(first_row + n);
    };
    const int64_t rows = format == RecordFormat::kCsv      ? stream_csv(info, t.record, sink)
                         : format == RecordFormat::kRawF64 ? stream_raw(info, t.record, sink)
                         : format == RecordFormat::kXdf
                             ? stream_xdf_record(info, t.record, t.xdf, sink)
                             : bus::stream_imu_log(info, t.log, sink);
    progress.update(info.rows);
    info.rows = rows;  // exact now (the CSV probe counts lines)
    auto done = finish_axes(acc, s);
    report.axes.insert(report.axes.end(), std::make_move_iterator(done.begin()),
                       std::make_move_iterator(done.end()));
    if (first_pass) first = std::move(acc);
  }
  const double t_adev = std::chrono::duration<double>(Clock::now() - t_start).count();

  report.input = t.input;
  report.format = format;
  report.samples = info.rows;
  report.rate_hz = info.rate_hz;
  std::copy(std::begin(info.present), std::end(info.present), report.present.begin());
  report.settings = s;
  report.drift = finish_drift(first, report.axes, s, &report.drift_note);
  report.position = finish_position_error(report.axes, info.rate_hz, s, &report.position_note);
  if (info.present[kColTemp]) report.temperature = temperature_bias_finish(first.temperature);

  fs::create_directories(t.out_dir);
  const fs::path dir(t.out_dir);
  write_noise_csv_files(dir, report);
  nlohmann::json j = noise_report_json(report);
  std::string plot_note = "off";
  if (t.plots != PlotMode::kOff) {
    write_json(dir / "noise.json", j);  // the script reads it
    const std::string why = plots->go();
    if (!why.empty() && t.plots == PlotMode::kOn) throw std::runtime_error("plots: " + why);
    plot_note = why.empty() ? "adev.png, drift.png, position.png" +
                                  std::string(report.temperature ? ", temperature.png" : "")
                            : "skipped: " + why;
  }
  j["plots"] = plot_note;
  write_json(dir / "noise.json", j);
  std::fputs(noise_report_summary(report, t_adev, plot_note, t.out_dir).c_str(), stdout);
  return 0;
}

}  // namespace forearm
