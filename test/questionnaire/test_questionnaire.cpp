// The questionnaire instrument and its answers (questionnaire/questionnaire.hpp): the shipped thesis
// instrument loads and says which part follows which block and for whom; a wrong file is one
// error naming the file and the field; answers are appended one line each, as given, and a
// wrong answer writes nothing; and the shipped thesis counts equal Appendix A's text
// (data/questionnaires/thesis_appendix_a.txt, the appendix as the thesis prints it).

#include "questionnaire/questionnaire.hpp"

#include "support/run_command.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <regex>
#include <sstream>

namespace forearm {
namespace {

using json = nlohmann::json;

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string data_path(const std::string& name) {
  return std::string(FOREARM_SOURCE_DIR) + "/data/questionnaires/" + name;
}

std::vector<std::string> lines_of(const std::string& path) {
  std::vector<std::string> out;
  std::ifstream in(path);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

TEST(Questionnaire, TheShippedInstrumentSaysWhichPartFollowsWhichBlock) {
  const Questionnaire q = load_questionnaire("thesis_appendix_a");
  EXPECT_EQ(q.name, "thesis-appendix-a");
  ASSERT_EQ(q.parts.size(), 6u);
  ASSERT_EQ(q.parts_before("cursor-emg4", "able-bodied").size(), 1u);
  EXPECT_EQ(q.parts_before("cursor-emg4", "able-bodied")[0]->id, "about");
  for (const char* block : {"cursor-emg4", "prosthesis-emg4", "cursor-imu"}) {
    ASSERT_EQ(q.parts_after(block, "able-bodied").size(), 1u) << block;
    EXPECT_EQ(q.parts_after(block, "able-bodied")[0]->id, block);
  }
  EXPECT_TRUE(q.parts_after("cursor-mouse", "able-bodied").empty()) << "not after the mouse";
  EXPECT_EQ(q.parts_after("prosthesis-imu", "able-bodied").size(), 1u);
  ASSERT_EQ(q.parts_after("prosthesis-imu", "prosthesis-user").size(), 2u);
  EXPECT_EQ(q.parts_after("prosthesis-imu", "prosthesis-user")[1]->id, "comparison");
  // The prosthesis questions of part 1 are for prosthesis users only.
  const QuestionnairePart& about = *q.part("about");
  const auto hours = std::find_if(about.questions.begin(), about.questions.end(),
                                  [](const Question& x) { return x.id == "hours_per_day"; });
  ASSERT_NE(hours, about.questions.end());
  EXPECT_FALSE(asked_of(hours->groups, "able-bodied"));
  EXPECT_TRUE(asked_of(hours->groups, "prosthesis-user"));
  EXPECT_EQ(hours->type, QuestionType::kText);
  // The file and the compiled-in copy are the same instrument.
  const Questionnaire file = load_questionnaire(data_path("thesis_appendix_a.json"));
  EXPECT_EQ(file.parts.size(), q.parts.size());
  EXPECT_EQ(file.parts.back().questions.size(), q.parts.back().questions.size());
}

class BadInstrument : public ::testing::Test {
 protected:
  BadInstrument() : dir_("questionnaire") {}
  // The shipped instrument with one change, written to a file; returns the loader's error.
  template <typename Edit>
  std::string error_after(Edit edit) {
    json doc = json::parse(read_text(data_path("thesis_appendix_a.json")));
    edit(doc);
    const std::string path = dir_.path() + "/bad.json";
    std::ofstream(path) << doc.dump(1);
    try {
      load_questionnaire(path);
    } catch (const std::runtime_error& e) {
      return e.what();
    }
    return "(no error)";
  }
  test::TempDir dir_;
};

TEST_F(BadInstrument, EachErrorNamesTheFileTheFieldAndWhatWasExpected) {
  const std::string file = dir_.path() + "/bad.json: ";
  EXPECT_EQ(
      error_after([](json& d) { d["parts"][1]["questions"][0]["scale"] = "yes5"; }),
      file +
          "parts[1].questions[0].scale: unknown scale 'yes5' (scales: compare, comprehensible, "
          "difficulty, experience, hand, importance, range, sex, simultaneity, "
          "sufficient, yes-no, yes4)");
  EXPECT_EQ(error_after([](json& d) { d["parts"][2]["questions"][1]["tpye"] = "text"; }),
            file +
                "parts[2].questions[1].tpye: unknown field (known: id, text, type, scale, "
                "groups, when)");
  EXPECT_EQ(error_after([](json& d) { d["parts"][5]["groups"] = {"prosthesis-users"}; }),
            file +
                "parts[5].groups[0]: unknown group 'prosthesis-users' (the instrument's "
                "groups: able-bodied, prosthesis-user)");
  EXPECT_EQ(error_after([](json& d) { d["parts"][1]["questions"][1]["when"]["is_not"] = "Clear"; }),
            file +
                "parts[1].questions[1].when.is_not: 'Clear' is not an option of "
                "'explanation_control' (Completely comprehensible, Rather comprehensible, Rather "
                "incomprehensible, Completely incomprehensible)");
  EXPECT_EQ(error_after([](json& d) { d["parts"][0]["asked"] = json::object(); }),
            file +
                "parts[0].asked: expected one of before_block, after_block (a protocol "
                "block's name)");
  EXPECT_EQ(error_after([](json& d) { d["version"] = 2; }), file + "version: expected 1, got 2");
  EXPECT_EQ(error_after([](json& d) { d["parts"][3]["questions"][2]["type"] = "scale"; }),
            file + "parts[3].questions[2].type: expected choice, number or text, got 'scale'");
  const std::string missing = dir_.path() + "/none.json";
  try {
    load_questionnaire(missing);
    ADD_FAILURE() << "no error for a missing file";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "questionnaire '" + missing +
                                         "': no such file, and no shipped instrument of that "
                                         "name (shipped: thesis_appendix_a)");
  }
}

TEST(QuestionnaireAnswers, EachAnswerIsOneLineAppendedAsItIsGiven) {
  const Questionnaire q = load_questionnaire("thesis_appendix_a");
  test::TempDir dir("questionnaire-answers");
  const std::string path = dir.path() + "/questionnaire.jsonl";
  QuestionnaireAnswer a{
      "P01", "able-bodied", "cursor-emg4", "cursor-emg4", "difficulty_intended", "Fairly", 1000};
  append_answer(path, q, a);
  ASSERT_EQ(lines_of(path).size(), 1u) << "written at once, not at the end";
  a.question = "difficulty_intended_problems";
  a.answer = "switching the channel reliably";
  append_answer(path, q, a);
  a.part = "about";
  a.question = "age";
  a.answer = "26";
  append_answer(path, q, a);
  a.question = "sex";
  a.answer = "Maybe";  // not an option: refused, nothing written
  EXPECT_THROW(append_answer(path, q, a), std::invalid_argument);
  a.question = "age";
  a.answer = "26 years";
  EXPECT_THROW(append_answer(path, q, a), std::invalid_argument);

  const auto lines = lines_of(path);
  ASSERT_EQ(lines.size(), 3u);
  const json first = json::parse(lines[0]);
  EXPECT_EQ(first["format"], "forearm-questionnaire-answer");
  EXPECT_EQ(first["instrument"], "thesis-appendix-a");
  EXPECT_EQ(first["participant"], "P01");
  EXPECT_EQ(first["group"], "able-bodied");
  EXPECT_EQ(first["block"], "cursor-emg4");
  EXPECT_EQ(first["question"], "difficulty_intended");
  EXPECT_EQ(first["answer"], "Fairly");
  EXPECT_EQ(first["option_index"], 2) << "Not at all, Barely, Fairly, Remarkably";
  EXPECT_EQ(json::parse(lines[1])["type"], "text");
  EXPECT_EQ(json::parse(lines[1])["answer"], "switching the channel reliably");
  EXPECT_EQ(json::parse(lines[2])["answer"], 26.0);
  a.answer = "26";
  try {
    append_answer(dir.path() + "/no/such/folder/q.jsonl", q, a);
    ADD_FAILURE() << "no error for a folder that does not exist";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "cannot append to '" + dir.path() +
                                         "/no/such/folder/q.jsonl': No such file or directory");
  }
}

// --- the thesis' counts against the appendix text -------------------------------------------

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t") - b + 1);
}

using CountRun = std::vector<std::pair<std::string, int>>;  // (option label, lower case; count)

// Every answer count the appendix prints in one part: runs of "- Label: N" lines (blank lines
// between them allowed), and the one-line form "Sex: male x 11, female x 1" (zeros left out).
struct PartText {
  std::vector<CountRun> runs, one_line_runs;
  std::vector<std::string> lines;
};

PartText parse_part_text(const std::vector<std::string>& lines) {
  static const std::regex option(R"(^[\s\-\x96*]*(?:–\s*)?([^:]+?)\s*:\s*(\d+)\s*$)");
  static const std::regex one_line(R"(^([^\-*\s].*):\s*((?:[^,]+ x \d+)(?:,\s*[^,]+ x \d+)*)\s*$)");
  PartText out;
  out.lines = lines;
  CountRun run;
  for (const std::string& l : lines) {
    std::smatch m;
    if (trim(l).empty()) continue;
    if (std::regex_match(l, m, option)) {
      run.emplace_back(lower(trim(m[1])), std::stoi(m[2]));
      continue;
    }
    if (!run.empty()) out.runs.push_back(run);
    run.clear();
    if (std::regex_match(l, m, one_line)) {
      CountRun r;
      std::stringstream items(m[2].str());
      for (std::string item; std::getline(items, item, ',');) {
        const auto x = item.rfind(" x ");
        r.emplace_back(lower(trim(item.substr(0, x))), std::stoi(item.substr(x + 3)));
      }
      std::sort(r.begin(), r.end());  // "no x 6, yes x 6": in any order
      out.one_line_runs.push_back(r);
    }
  }
  if (!run.empty()) out.runs.push_back(run);
  return out;
}

TEST(QuestionnaireThesisCounts, EveryCountIsTheAppendixsAndEveryPrintedCountIsShipped) {
  const Questionnaire q = load_questionnaire("thesis_appendix_a");
  const json counts = json::parse(read_text(data_path("thesis_appendix_a_counts.json")));
  const std::vector<std::string> text = lines_of(data_path("thesis_appendix_a.txt"));
  const auto a2 = std::find_if(text.begin(), text.end(),
                               [](const std::string& l) { return l.rfind("A.2 ", 0) == 0; });
  ASSERT_NE(a2, text.end());
  const std::map<std::string, std::vector<std::string>> group_text = {
      {"able-bodied", {text.begin(), a2}}, {"prosthesis-user", {a2, text.end()}}};
  EXPECT_EQ(counts["groups"]["able-bodied"]["participants"], 12) << "§5.5.1: 12 able-bodied";
  EXPECT_EQ(counts["groups"]["prosthesis-user"]["participants"], 5) << "and 5 prosthesis users";

  int checked = 0;
  for (const auto& [group, lines] : group_text) {
    const json& g = counts["groups"][group];
    // The part sections: from a line that is a part's title to the next.
    std::vector<std::pair<size_t, const QuestionnairePart*>> starts;
    for (size_t i = 0; i < lines.size(); ++i)
      for (const QuestionnairePart& p : q.parts)
        if (lower(trim(lines[i])) == lower(p.title)) starts.emplace_back(i, &p);
    ASSERT_GE(starts.size(), 5u) << group;
    for (size_t k = 0; k < starts.size(); ++k) {
      const QuestionnairePart& part = *starts[k].second;
      const size_t end = k + 1 < starts.size() ? starts[k + 1].first : lines.size();
      PartText t = parse_part_text({lines.begin() + starts[k].first + 1, lines.begin() + end});
      ASSERT_TRUE(g["parts"].contains(part.id)) << group << " " << part.id;
      std::vector<bool> used(t.runs.size(), false), used_one(t.one_line_runs.size(), false);
      for (const Question& question : part.questions) {
        if (question.type != QuestionType::kChoice || !g["parts"][part.id].contains(question.id))
          continue;
        const json& c = g["parts"][part.id][question.id];
        const AnswerScale& scale = q.scales.at(question.scale);
        ASSERT_EQ(c.size(), scale.options.size()) << part.id << "." << question.id;
        CountRun expected, nonzero;
        int total = 0;
        for (const std::string& o : scale.options) {
          expected.emplace_back(lower(o), c.at(o).get<int>());
          if (c.at(o).get<int>() > 0) nonzero.emplace_back(lower(o), c.at(o).get<int>());
          total += c.at(o).get<int>();
        }
        std::sort(nonzero.begin(), nonzero.end());
        if (!question.when) {
          EXPECT_EQ(total, g["participants"].get<int>())
              << group << " " << part.id << "." << question.id << ": everyone answered";
        }
        auto same = [&](const CountRun& r, const CountRun& e) {
          if (r.size() != e.size()) return false;
          for (size_t i = 0; i < r.size(); ++i) {
            std::string label = r[i].first;
            for (const auto& [alias, option] : scale.aliases)
              if (label == lower(alias)) label = lower(option);
            if (label != e[i].first || r[i].second != e[i].second) return false;
          }
          return true;
        };
        bool found = false;
        for (size_t i = 0; i < t.runs.size() && !found; ++i)
          if (!used[i] && same(t.runs[i], expected)) found = used[i] = true;
        for (size_t i = 0; i < t.one_line_runs.size() && !found; ++i)
          if (!used_one[i] && same(t.one_line_runs[i], nonzero)) found = used_one[i] = true;
        EXPECT_TRUE(found) << group << " " << part.id << "." << question.id
                           << ": these counts are not in the appendix";
        ++checked;
      }
      for (size_t i = 0; i < t.runs.size(); ++i)
        EXPECT_TRUE(used[i]) << group << " " << part.id << ": the appendix' counts starting '"
                             << t.runs[i][0].first << ": " << t.runs[i][0].second
                             << "' are not in the counts file";
      for (size_t i = 0; i < t.one_line_runs.size(); ++i)
        EXPECT_TRUE(used_one[i]) << group << " " << part.id << ": a one-line count ('"
                                 << t.one_line_runs[i][0].first << "') is not in the counts file";
    }
    // The ages, as printed.
    std::vector<int> ages;
    for (const std::string& l : lines)
      if (l.rfind("Age: ", 0) == 0) {
        std::stringstream s(l.substr(5));
        for (std::string a; std::getline(s, a, ',');) ages.push_back(std::stoi(a));
      }
    EXPECT_EQ(g["numbers"]["about"]["age"].get<std::vector<int>>(), ages) << group;
  }
  EXPECT_EQ(checked, 40 + 51)
      << "choice questions with counts: 40 able-bodied, 51 prosthesis users";
}

}  // namespace
}  // namespace forearm
