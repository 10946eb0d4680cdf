// The questionnaire end to end in real windows (thesis §6.3.1, Appendix A): forearm-lab runs a
// one-block protocol ("cursor-imu", two trials) for a real participant on an Xvfb of its own,
// with the participant window and the operator panel. The participant's clicks switch control
// on and the static forearm lets each trial time out; once the block's task is done, the panel
// asks the shipped instrument's part after the block, and this test, the conductor, answers
// every question with real X input (xdotool: a click on an option, typed text and Return) where
// an offscreen copy of the same panel, given the same events, draws each item; then presses
// Done. The session must end by itself, its questionnaire.jsonl must hold exactly the answers
// entered, and forearm-report's counts and Fig. 6.16 must follow from them. Skipped, saying so,
// where Xvfb or xdotool are not installed (scripts/setup.sh installs them).

#include "support/background_process.hpp"
#include "support/run_command.hpp"
#include "support/scripted_surface.hpp"
#include "support/xvfb.hpp"
#include "viz/panel/operator_panel.hpp"
#include "viz/panel/questionnaire_form.hpp"

#include "bus/channels.hpp"
#include "bus/lcm_connection.hpp"
#include "forearm/task_state_t.hpp"
#include "forearm/tracker_status_t.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <optional>
#include <thread>

using namespace forearm;
using namespace forearm::test;
namespace fs = std::filesystem;

namespace {

using Kind = viz::SurfaceEvent::Kind;

constexpr const char* kParticipant = "forearm-viz: participant";
constexpr const char* kPanel = "forearm-viz: operator panel";

// One task block whose name the shipped instrument's "cursor-imu" part follows: two trials (a
// target and the origin) of 1 s each.
const char* kProtocol = R"({
  "format": "forearm-protocol", "version": 1, "name": "questionnaire-window",
  "title": "one cursor block with the IMU", "source": "test", "description": "",
  "participant_fields": [], "seed": 1, "dwell_s": 0.5, "timeout_s": 1.0, "break_s": 0,
  "blocks": [{"name": "cursor-imu", "kind": "task", "task": "cursor", "device": "imu",
              "runs": 1, "trials_per_run": 2}]
})";

std::vector<nlohmann::json> jsonl(const fs::path& path) {
  std::vector<nlohmann::json> lines;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) lines.push_back(nlohmann::json::parse(line));
  return lines;
}

template <class Pred>
bool wait_until(Pred pred, double timeout_s) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (!pred() && std::chrono::steady_clock::now() < end)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  return pred();
}

// The bus as the conductor's screen shows it: the task's phase and the tracker's status (the
// panel's SIMULATED SENSOR strip, above the form, comes from it).
struct Heard {
  Heard(const std::string& url, const bus::Channels& ch) : lcm(bus::open_lcm(url)) {
    bus::subscribe(*lcm, ch.task_state(), &Heard::on_task, this);
    bus::subscribe(*lcm, ch.tracker_status(), &Heard::on_status, this);
  }
  void on_task(const lcm::ReceiveBuffer*, const std::string&, const task_state_t* m) { task = *m; }
  void on_status(const lcm::ReceiveBuffer*, const std::string&, const tracker_status_t* m) {
    status = *m;
  }
  bool wait_for(const std::function<bool()>& pred, double timeout_s) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (!pred() && std::chrono::steady_clock::now() < end) lcm->handleTimeout(10);
    return pred();
  }
  std::unique_ptr<lcm::LCM> lcm;
  std::optional<task_state_t> task;
  std::optional<tracker_status_t> status;
};

// The operator panel offscreen with the form in the viz's state: each click and keystroke sent
// to the window goes here too, so its layout says where the window draws the next item.
class PanelCopy {
 public:
  PanelCopy(int w, int h, const fs::path& scratch)
      : surface_(w, h),
        panel_(surface_),
        form_(load_questionnaire("thesis_appendix_a"),
              {"P01", "able-bodied", "cursor-imu", (scratch / "copy.jsonl").string()}) {
    form_.block_done();
    info_.participant_id = "P01";
    info_.group = "able-bodied";
    info_.questionnaire = &form_;
  }
  void frame(const std::optional<tracker_status_t>& status) {
    info_.tracker = status;
    panel_.frame(info_, 1.0 / 60);
  }
  void click(const viz::QuestionnaireForm::Rect& r, const std::optional<tracker_status_t>& st) {
    const double x = (r[0] + r[2]) / 2, y = (r[1] + r[3]) / 2;
    surface_.inject(Kind::kMouseMove, x, y);
    frame(st);
    surface_.inject(Kind::kMousePress, x, y, 0);
    frame(st);
    surface_.inject(Kind::kMouseRelease, x, y, 0);
    frame(st);
    frame(st);
  }
  void type_and_enter(const std::string& text, const std::optional<tracker_status_t>& st) {
    frame(st);  // the field takes the keyboard on the frame after it shows
    surface_.type_text(text);
    frame(st);
    surface_.inject(Kind::kKeyPress, 0, 0, 257);  // Enter
    surface_.inject(Kind::kKeyRelease, 0, 0, 257);
    frame(st);
    frame(st);
  }
  viz::QuestionnaireForm& form() { return form_; }

 private:
  ScriptedSurface surface_;
  viz::OperatorPanel panel_;
  viz::QuestionnaireForm form_;
  viz::PanelInfo info_;
};

TEST(LabQuestionnaireWindow, AnswersEnteredOnThePanelAreSavedAndReported) {
  for (const char* tool : {kXvfb, kXdotool})
    if (!fs::exists(tool))
      GTEST_SKIP() << "needs " << tool << " (scripts/setup.sh installs xvfb and xdotool)";
  Xvfb x;
  ASSERT_FALSE(x.display().empty()) << "Xvfb did not start";
  setenv("DISPLAY", x.display().c_str(), 1);  // the lab and its viz inherit it
  TempDir root("labqwin");
  const fs::path protocol = fs::path(root.path()) / "protocol.json";
  std::ofstream(protocol) << kProtocol;
  const std::string url = isolated_lcm_url();
  const std::string prefix = "LABQWIN" + std::to_string(getpid()) + "_";
  Heard heard(url, bus::Channels{prefix});
  const fs::path sessions = fs::path(root.path()) / "sessions";
  Background lab(
      {bin("forearm-lab"), "--session-root", sessions.string(), "--protocol", protocol.string(),
       "--participant", "P01", "--group", "able-bodied", "--source", "sim", "--autostart",
       "--panel-position", "660,0", "--lcm-url", url, "--channel-prefix", prefix},
      90.0);
  // A failed assertion ends the test early: the lab must not outlive it (the Background waits).
  bool joined = false;
  struct StopLab {
    Background& lab;
    const bool& joined;
    ~StopLab() {
      if (!joined && lab.pid() > 0) kill(lab.pid(), SIGINT);
    }
  } stop_lab{lab, joined};

  const std::string participant = x_window(kParticipant), panel = x_window(kPanel);
  ASSERT_FALSE(participant.empty()) << "no participant window";
  ASSERT_FALSE(panel.empty()) << "no operator panel window";
  const std::array<int, 4> g = x_geometry(panel);
  // The participant clicks to switch control on for each trial (the static forearm then times
  // out); a click while a trial runs is ignored (the clutch rule).
  const auto done = [&] { return heard.task && heard.task->phase == task_state_t::PHASE_DONE; };
  for (int i = 0; i < 40 && !done(); ++i) {
    x_command({kXdotool, "mousemove", "--window", participant, "320", "240", "click", "1"});
    heard.wait_for(done, 0.4);
  }
  ASSERT_TRUE(done()) << "the block's task did not finish";
  ASSERT_TRUE(heard.wait_for([&] { return heard.status.has_value(); }, 5));
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // the viz heard PHASE_DONE too

  fs::path dir;
  for (const auto& e : fs::recursive_directory_iterator(sessions))
    if (e.path().filename() == "manifest.json") dir = e.path().parent_path();
  ASSERT_FALSE(dir.empty());
  const fs::path answers = dir / "questionnaire.jsonl";

  PanelCopy copy(g[2], g[3], root.path());
  const auto send_click = [&](const viz::QuestionnaireForm::Rect& r) {
    x_command({kXdotool, "mousemove", "--window", panel, std::to_string(int((r[0] + r[2]) / 2)),
               std::to_string(int((r[1] + r[3]) / 2)), "click", "1"});
    copy.click(r, heard.status);
  };
  struct Entered {
    std::string question, type, answer;
  };
  std::vector<Entered> entered;
  viz::QuestionnaireForm& form = copy.form();
  const Questionnaire instrument = load_questionnaire("thesis_appendix_a");
  for (int k = 0; k < 60 && form.current_question() != nullptr; ++k) {
    for (int f = 0; f < 3; ++f) copy.frame(heard.status);  // ImGui's layout settles
    const Question& q = *form.current_question();
    const size_t before = jsonl(answers).size();
    if (q.type == QuestionType::kChoice) {
      // Options in turn, so that some follow-up questions apply and the counts differ.
      const std::vector<std::string>& options = instrument.scales.at(q.scale).options;
      const std::string option = options[k % options.size()];
      const auto r = form.rect(viz::FormItem::kOption, option);
      ASSERT_TRUE(r) << q.id;
      entered.push_back({q.id, "choice", option});
      send_click(*r);
    } else {
      const std::string text = q.type == QuestionType::kNumber ? "31" : "typed for " + q.id;
      entered.push_back({q.id, q.type == QuestionType::kNumber ? "number" : "text", text});
      std::this_thread::sleep_for(std::chrono::milliseconds(150));  // the field takes focus
      x_command({kXdotool, "type", "--delay", "5", text});
      x_command({kXdotool, "key", "Return"});
      copy.type_and_enter(text, heard.status);
    }
    ASSERT_TRUE(wait_until([&] { return jsonl(answers).size() == before + 1; }, 5))
        << q.id << ": the panel did not write the answer";
  }
  ASSERT_EQ(form.current_question(), nullptr) << "the copy did not reach the end";
  for (int f = 0; f < 3; ++f) copy.frame(heard.status);
  const auto done_button = form.rect(viz::FormItem::kDone);
  ASSERT_TRUE(done_button);
  send_click(*done_button);

  const CommandResult& r = lab.join();  // Done ends the block, and the protocol
  joined = true;
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("questionnaire: done"), std::string::npos) << r.out;

  // Saved: every answer as entered, in order, and nothing else.
  const std::vector<nlohmann::json> lines = jsonl(answers);
  ASSERT_EQ(lines.size(), entered.size());
  ASSERT_GE(entered.size(), 9u);  // the part's unconditional questions at least
  EXPECT_TRUE(std::any_of(entered.begin(), entered.end(), [](const Entered& e) {
    return e.type == "text";
  })) << "no follow-up question was typed into";
  std::map<std::string, std::map<std::string, int>> chosen;  // question -> option -> count
  for (size_t i = 0; i < lines.size(); ++i) {
    EXPECT_EQ(lines[i]["participant"], "P01");
    EXPECT_EQ(lines[i]["part"], "cursor-imu");
    EXPECT_EQ(lines[i]["question"], entered[i].question);
    EXPECT_EQ(lines[i]["type"], entered[i].type);
    if (entered[i].type == "number")
      EXPECT_EQ(lines[i]["answer"].get<double>(), 31.0);
    else
      EXPECT_EQ(lines[i]["answer"], entered[i].answer);
    if (entered[i].type == "choice") ++chosen[entered[i].question][entered[i].answer];
  }

  // Reported: the counts are the answers entered, and Fig. 6.16 is drawn for the group.
  const std::string out = root.path() + "/report";
  const CommandResult rep = run_command({bin("forearm-report"), sessions.string(), "--out", out},
                                        CommandOptions{120.0, {}, {}});
  ASSERT_EQ(rep.exit_code, 0) << rep.out << rep.err;
  std::ifstream counts_file(out + "/questionnaire_counts.json");
  const nlohmann::json counts = nlohmann::json::parse(counts_file);
  const nlohmann::json& group = counts["groups"]["able-bodied"];
  EXPECT_EQ(group["participants"], 1);
  const nlohmann::json& part = group["parts"]["cursor-imu"];
  EXPECT_EQ(part.size(), chosen.size());
  for (const auto& [question, options] : chosen)
    for (auto it = part[question].begin(); it != part[question].end(); ++it) {
      const auto c = options.find(it.key());
      EXPECT_EQ(it.value().get<int>(), c == options.end() ? 0 : c->second)
          << question << ": " << it.key();
    }
  const fs::path figure = fs::path(out) / "questionnaire_fig6.16_able-bodied.png";
  ASSERT_TRUE(fs::exists(figure)) << rep.out;
  EXPECT_GT(fs::file_size(figure), 10000u);
}

}  // namespace
