// The questionnaire on the operator panel (viz/panel/questionnaire_form.hpp), driven headlessly with
// injected panel events the way a window delivers them (test/support/scripted_surface.hpp):
// nothing is asked before the block's task is done; then the parts after the block, for the
// participant's group, one question at a time; a click on an option, or typed text and Enter,
// appends one line to questionnaire.jsonl at once; a condition skips its question; Done
// publishes "questionnaire:done". Then forearm-report draws the answers: the PNGs exist and are
// not blank, and the counts it says it drew equal the answers entered here. With the viz on a
// display PC of a rig, each line goes on the bus as it is written and the session host's lab
// (lab/questionnaire_relay.hpp) appends it to the session's file: byte-equal, each once.

#include "viz/viz_node.hpp"

#include "lab/questionnaire_relay.hpp"

#include "support/png_read.hpp"
#include "support/run_command.hpp"
#include "support/scripted_surface.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <map>
#include <set>

namespace forearm::viz {
namespace {

using json = nlohmann::json;
using Kind = SurfaceEvent::Kind;

struct Commands {
  std::vector<forearm::control_cmd_t> messages;
  void on(const lcm::ReceiveBuffer*, const std::string&, const forearm::control_cmd_t* m) {
    messages.push_back(*m);
  }
};

std::vector<json> jsonl(const std::string& path) {
  std::vector<json> out;
  std::ifstream in(path);
  for (std::string l; std::getline(in, l);) out.push_back(json::parse(l));
  return out;
}

// One participant answering the parts after `block` on the panel: choices from `choices` (by
// question id; the first option otherwise), text questions typed from `texts` (skipped when
// absent). Returns the answers entered, in order, as (part, question, answer).
struct Entered {
  std::string part, question, answer;
};

class PanelQuestionnaire {
 public:
  PanelQuestionnaire(const std::string& participant, const std::string& group,
                     const std::string& block, const std::string& out)
      : lcm_("memq://"), surface_(320, 240), panel_(800, 600) {
    VizNodeOptions o;
    o.participant_id = participant;
    o.group = group;
    o.block = block;
    o.questionnaire = "thesis_appendix_a";
    o.questionnaire_out = out;
    node_ = std::make_unique<VizNode>(lcm_, bus::Channels{}, surface_, o, &panel_);
    lcm_.subscribe("CONTROL_CMD", &Commands::on, &commands_);
  }

  void task_done(const std::string& task, const std::string& device) {
    forearm::task_state_t ts{};
    ts.task = task;
    ts.device = device;
    ts.phase = forearm::task_state_t::PHASE_DONE;
    lcm_.publish("TASK_STATE", &ts);
    node_->step();
  }

  void click(const std::optional<QuestionnaireForm::Rect>& r) {
    ASSERT_TRUE(r.has_value());
    const double x = ((*r)[0] + (*r)[2]) / 2, y = ((*r)[1] + (*r)[3]) / 2;
    panel_.inject(Kind::kMouseMove, x, y);
    node_->step();  // hover first, as a pointer does
    panel_.inject(Kind::kMousePress, x, y, 0);
    panel_.inject(Kind::kMouseRelease, x, y, 0);
    node_->step();
    node_->step();  // the release lands a frame later (operator_panel's feed_input)
    node_->step();  // and the form shows what follows
  }

  void type_and_enter(const std::string& text) {
    node_->step();  // the field takes the keyboard (SetKeyboardFocusHere) on the frame after
    panel_.type_text(text);
    node_->step();
    panel_.inject(Kind::kKeyPress, 0, 0, 257);  // Enter
    panel_.inject(Kind::kKeyRelease, 0, 0, 257);
    node_->step();
    node_->step();
  }

  std::vector<Entered> answer_all(const std::map<std::string, std::string>& choices,
                                  const std::map<std::string, std::string>& texts,
                                  const std::string& out) {
    std::vector<Entered> entered;
    QuestionnaireForm& form = *node_->questionnaire();
    for (int guard = 0; guard < 100 && form.current_question() != nullptr; ++guard) {
      const QuestionnairePart& part = *form.current_part();
      const Question& q = *form.current_question();
      const size_t lines_before = jsonl(out).size();
      if (q.type == QuestionType::kChoice) {
        const auto it = choices.find(part.id + "." + q.id);
        const std::string option = it != choices.end() ? it->second : first_option(q);
        click(form.rect(FormItem::kOption, option));
        entered.push_back({part.id, q.id, option});
      } else if (texts.count(q.id) != 0) {
        type_and_enter(texts.at(q.id));
        entered.push_back({part.id, q.id, texts.at(q.id)});
      } else {
        click(form.rect(FormItem::kSkip));
        EXPECT_EQ(jsonl(out).size(), lines_before) << q.id << ": skipped, nothing written";
        continue;
      }
      EXPECT_EQ(jsonl(out).size(), lines_before + 1)
          << part.id << "." << q.id << ": written as it was answered";
      EXPECT_NE(form.current_question(), &q) << "moved on";
    }
    return entered;
  }

  std::string first_option(const Question& q) const {
    return load_questionnaire("thesis_appendix_a").scales.at(q.scale).options.front();
  }

  VizNode& node() { return *node_; }
  lcm::LCM& lcm() { return lcm_; }
  const Commands& commands() {
    while (lcm_.handleTimeout(0) > 0) {}
    return commands_;
  }

 private:
  lcm::LCM lcm_;
  test::ScriptedSurface surface_, panel_;
  std::unique_ptr<VizNode> node_;
  Commands commands_;
};

bool has_done(const Commands& c) {
  for (const auto& m : c.messages)
    if (m.argument == bus::kQuestionnaireDone && m.source == kPanelSource) return true;
  return false;
}

TEST(PanelQuestionnaireForm, AnswersEnteredOnThePanelAreSavedAsGivenAndReported) {
  test::TempDir dir("panel-questionnaire");
  const std::string s1 = dir.path() + "/P07/session", s2 = dir.path() + "/P08/session";
  std::filesystem::create_directories(s1);
  std::filesystem::create_directories(s2);
  const std::string out1 = s1 + "/questionnaire.jsonl", out2 = s2 + "/questionnaire.jsonl";

  // A prosthesis user after the IMU repositioning block: that part, then the comparison.
  std::vector<Entered> p07;
  {
    PanelQuestionnaire panel("P07", "prosthesis-user", "prosthesis-imu", out1);
    panel.node().step();
    EXPECT_FALSE(panel.node().questionnaire()->showing()) << "nothing before the block ends";
    EXPECT_FALSE(std::filesystem::exists(out1));
    panel.task_done("prosthesis", "imu");
    ASSERT_TRUE(panel.node().questionnaire()->showing());
    EXPECT_EQ(panel.node().questionnaire()->current_part()->id, "prosthesis-imu");
    p07 = panel.answer_all(
        {{"prosthesis-imu.explanation_control", "Rather comprehensible"},
         {"prosthesis-imu.range_comfortable", "Rather yes"},
         {"prosthesis-imu.range_direction", "Rather too big"},
         {"prosthesis-imu.pain", "No"},
         {"prosthesis-imu.delay", "No"},
         {"comparison.accuracy_compare", "Rather with the orientation-based control"},
         {"comparison.imagine_open_close", "No"}},
        {{"explanation_control_unclear", "the fast-rise window"},
         {"joint_relation", "wrist rotation: IMU"}},
        out1);
    EXPECT_FALSE(has_done(panel.commands())) << "not before Done";
    panel.click(panel.node().questionnaire()->rect(FormItem::kDone));
    EXPECT_TRUE(has_done(panel.commands()));
    EXPECT_FALSE(panel.node().questionnaire()->showing());
  }
  // An able-bodied participant after the IMU cursor block: no comparison part for this group.
  std::vector<Entered> p08;
  {
    PanelQuestionnaire panel("P08", "able-bodied", "cursor-imu", out2);
    panel.task_done("cursor", "imu");
    p08 =
        panel.answer_all({{"cursor-imu.difficulty_intended", "Barely"}, {"cursor-imu.pain", "Yes"}},
                         {{"pain_detail", "shoulder"}}, out2);
    panel.click(panel.node().questionnaire()->rect(FormItem::kDone));
    EXPECT_TRUE(has_done(panel.commands()));
  }

  // The files hold exactly the answers entered, in order, with who and which block.
  auto check_file = [](const std::string& path, const std::vector<Entered>& entered,
                       const std::string& participant, const std::string& group,
                       const std::string& block) {
    const std::vector<json> lines = jsonl(path);
    ASSERT_EQ(lines.size(), entered.size()) << path;
    for (size_t i = 0; i < lines.size(); ++i) {
      EXPECT_EQ(lines[i]["participant"], participant);
      EXPECT_EQ(lines[i]["group"], group);
      EXPECT_EQ(lines[i]["block"], block);
      EXPECT_EQ(lines[i]["part"], entered[i].part);
      EXPECT_EQ(lines[i]["question"], entered[i].question);
      EXPECT_EQ(lines[i]["answer"], entered[i].answer);
    }
  };
  check_file(out1, p07, "P07", "prosthesis-user", "prosthesis-imu");
  check_file(out2, p08, "P08", "able-bodied", "cursor-imu");
  std::set<std::string> p07_questions, p08_parts;
  for (const Entered& e : p07) p07_questions.insert(e.part + "." + e.question);
  for (const Entered& e : p08) p08_parts.insert(e.part);
  EXPECT_TRUE(p07_questions.count("prosthesis-imu.range_direction")) << "asked: not \"Yes\"";
  EXPECT_FALSE(p07_questions.count("prosthesis-imu.pain_detail")) << "skipped: no pain";
  EXPECT_TRUE(p07_questions.count("prosthesis-imu.explanation_control_unclear"));
  EXPECT_TRUE(p07_questions.count("comparison.imagine_open_close"));
  EXPECT_EQ(p08_parts, std::set<std::string>{"cursor-imu"});
  // Prosthesis-imu: 11 choices and the one text its "Rather comprehensible" asks for; the
  // comparison: 10 choices and joint_relation (the other texts skipped).
  EXPECT_EQ(p07.size(), 12u + 11u);

  // forearm-report over both sessions, with the thesis' figures next to them.
  const std::string report = dir.path() + "/report";
  const test::CommandResult r = test::run_command(
      {test::bin("forearm-report"), dir.path(), "--out", report, "--thesis-reference"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json figures = json::parse(std::ifstream(report + "/questionnaire_figures.json"));
  std::map<std::string, int> drawn;  // "source group part.question=option" -> count drawn
  std::set<std::string> files;
  for (const json& f : figures["figures"]) {
    files.insert(f["file"].get<std::string>());
    for (const json& bar : f["bars"])
      for (auto it = bar["counts"].begin(); it != bar["counts"].end(); ++it)
        drawn[f["source"].get<std::string>() + " " + f["group"].get<std::string>() + " " +
              bar["part"].get<std::string>() + "." + bar["question"].get<std::string>() + "=" +
              it.key()] += it->get<int>();
  }
  // Every choice answer entered is drawn once in a session figure (diverging scales only), and
  // nothing else is.
  const Questionnaire q = load_questionnaire("thesis_appendix_a");
  std::map<std::string, int> expected;
  auto expect = [&](const std::vector<Entered>& entered, const std::string& group) {
    for (const Entered& e : entered) {
      const Question* question = nullptr;
      for (const Question& x : q.part(e.part)->questions)
        if (x.id == e.question) question = &x;
      if (question->type == QuestionType::kChoice && q.part(e.part)->figure != "" &&
          q.scales.at(question->scale).diverging)
        expected["these sessions " + group + " " + e.part + "." + e.question + "=" + e.answer] += 1;
    }
  };
  expect(p07, "prosthesis-user");
  expect(p08, "able-bodied");
  std::map<std::string, int> drawn_sessions;
  for (const auto& [k, v] : drawn)
    if (k.rfind("these sessions ", 0) == 0 && v > 0) drawn_sessions[k] = v;
  EXPECT_EQ(drawn_sessions, expected);
  EXPECT_EQ(drawn["thesis prosthesis-user comparison.accuracy_compare=With the orientation-based "
                  "control"],
            2)
      << "the thesis' own counts (A.2)";
  for (const char* name :
       {"questionnaire_fig6.17_prosthesis-user.png", "questionnaire_fig6.18_prosthesis-user.png",
        "questionnaire_fig6.16_able-bodied.png", "thesis_questionnaire_fig6.16_able-bodied.png",
        "thesis_questionnaire_fig6.18_prosthesis-user.png"}) {
    ASSERT_TRUE(files.count(name)) << name;
    const test::PngImage png = test::read_png(report + "/" + std::string(name));
    std::set<uint32_t> colours;
    for (size_t i = 0; i + 3 < png.rgba.size(); i += 4 * 7)
      colours.insert(uint32_t(png.rgba[i]) << 16 | uint32_t(png.rgba[i + 1]) << 8 |
                     png.rgba[i + 2]);
    EXPECT_GT(png.width, 400) << name;
    EXPECT_GT(colours.size(), 5u) << name << ": not blank";
  }
  // The counts file: P07's part of Fig. 6.17 as entered.
  const json counts = json::parse(std::ifstream(report + "/questionnaire_counts.json"));
  EXPECT_EQ(counts["groups"]["prosthesis-user"]["participants"], 1);
  EXPECT_EQ(counts["groups"]["prosthesis-user"]["parts"]["prosthesis-imu"]["range_direction"]
                  ["Rather too big"],
            1);
  EXPECT_EQ(counts["groups"]["able-bodied"]["parts"]["cursor-imu"]["pain"]["Yes"], 1);
}

std::string file_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), {});
}

TEST(PanelQuestionnaireForm, AnswersOnADisplayPcReachTheSessionFileAsTheyAreGivenEachOnce) {
  test::TempDir dir("panel-questionnaire-relay");
  const std::string display = dir.path() + "/display.jsonl",
                    session = dir.path() + "/session.jsonl";
  PanelQuestionnaire panel("P08", "able-bodied", "cursor-imu", display);
  lab::QuestionnaireRelay relay(panel.lcm(), bus::Channels{}, session, "P08");
  panel.task_done("cursor", "imu");
  const QuestionnaireForm& form = *panel.node().questionnaire();
  // As each answer is written on the display side, the session's file has the same bytes.
  std::vector<Entered> entered;
  for (int guard = 0; guard < 20 && entered.size() < 3 && form.current_question() != nullptr;
       ++guard) {
    const Question& q = *form.current_question();
    if (q.type != QuestionType::kChoice) {
      panel.click(form.rect(FormItem::kSkip));
      continue;
    }
    const std::string option = panel.first_option(q);
    panel.click(form.rect(FormItem::kOption, option));
    entered.push_back({form.current_part()->id, q.id, option});
    panel.commands();  // serves the bus: the relay hears the line
    ASSERT_EQ(jsonl(display).size(), entered.size());
    EXPECT_EQ(file_text(session), file_text(display)) << "after answer " << entered.size();
  }
  ASSERT_EQ(entered.size(), 3u);
  panel.answer_all({}, {}, display);
  const size_t n = jsonl(display).size();
  EXPECT_GT(n, entered.size());
  EXPECT_EQ(relay.appended(), int64_t(n));
  EXPECT_EQ(relay.repeats(), 0);
  // Done sends every line again ahead of itself (for a datagram lost on the LAN): written once.
  panel.click(form.rect(FormItem::kDone));
  EXPECT_TRUE(has_done(panel.commands()));
  EXPECT_EQ(relay.repeats(), int64_t(n));
  EXPECT_EQ(relay.appended(), int64_t(n));
  EXPECT_EQ(jsonl(display).size(), n) << "the viz's own file: each answer once";
  EXPECT_EQ(file_text(session), file_text(display));
  // A line of another participant (a viz of another session on the bus) is not written.
  forearm::questionnaire_answer_t other{};
  json line = json::parse(jsonl(display).front().dump());
  line["participant"] = "P09";
  other.line = line.dump();
  panel.lcm().publish("QUESTIONNAIRE_ANSWER", &other);
  panel.commands();
  EXPECT_EQ(relay.refused(), 1);
  EXPECT_EQ(file_text(session), file_text(display));
}

}  // namespace
}  // namespace forearm::viz
