#pragma once
// The questionnaire of a study session (thesis §5.5.1 "Questionnaire Design", Appendix A): the
// instrument as a versioned JSON file people edit (data/questionnaires/*.json; the thesis' one
// ships compiled in as `thesis_appendix_a`), and the answers as they are given.
//
// An instrument has answer scales (ordered options, e.g. "Not at all" … "Remarkably") and parts;
// a part is asked before or after a named protocol block (lab/protocol.hpp's block names, e.g.
// "cursor-emg4"), may be for some groups only ("prosthesis-user"), and holds choice, number and
// free-text questions; a question may be asked only when an earlier answer is (or is not) a
// given option ("If not “Not at all”: what were the problems?"). Every error names the file,
// the field and what was expected.
//
// Answers are appended to the session's questionnaire.jsonl, one JSON line per answered
// question, as each is given (one write(2) of the whole line on an O_APPEND descriptor, then
// fsync), so a crash loses at most the answer being entered. A question answered again appends a
// new line; readers take the last line per participant, part and question.

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace forearm {

inline constexpr int kQuestionnaireVersion = 1;        // of the instrument format
inline constexpr int kQuestionnaireAnswerVersion = 1;  // of a questionnaire.jsonl line

enum class QuestionType { kChoice, kNumber, kText };

struct AnswerScale {
  std::vector<std::string> options;            // in the order the thesis lists them
  std::map<std::string, std::string> aliases;  // other spellings of an option (the appendix')
  bool diverging = true;                       // drawn as a diverging bar (ordered scales)
};

struct AnswerCondition {
  std::string question;  // an earlier choice question of the same part
  std::string option;
  bool is = true;  // asked when the answer is `option` (true) or is not (false)
};

struct Question {
  std::string id;  // unique within the part; the same id in two parts is the same question
  std::string text;
  QuestionType type = QuestionType::kChoice;
  std::string scale;                // kChoice: a key of Questionnaire::scales
  std::vector<std::string> groups;  // empty: every group
  std::optional<AnswerCondition> when;
};

struct QuestionnairePart {
  std::string id, title;
  std::string before_block, after_block;  // exactly one is set
  std::string task, device;               // the experiment the part is about, if any
  std::string figure;                     // the thesis figure that draws it, if any
  std::vector<std::string> groups;        // empty: every group
  std::vector<Question> questions;
};

struct Questionnaire {
  std::string name, title, source, description;
  int version = kQuestionnaireVersion;
  std::vector<std::string> groups;
  std::map<std::string, AnswerScale> scales;
  std::vector<QuestionnairePart> parts;

  const QuestionnairePart* part(const std::string& id) const;
  // The parts asked before / after block `block` of a participant of `group`.
  std::vector<const QuestionnairePart*> parts_before(const std::string& block,
                                                     const std::string& group) const;
  std::vector<const QuestionnairePart*> parts_after(const std::string& block,
                                                    const std::string& group) const;
};

// Whether a part or question with `groups` is asked of `group` (empty `groups`: of everyone; an
// empty `group`, i.e. none given, is asked everything).
bool asked_of(const std::vector<std::string>& groups, const std::string& group);

// Parses and validates an instrument; `where` names it in errors ("q.json: parts[2].questions[0]
// .scale: unknown scale 'yes5' (scales: …)"). Throws std::runtime_error.
Questionnaire parse_questionnaire(const std::string& text, const std::string& where);

// A shipped instrument by name (`thesis_appendix_a`), else a file. Throws std::runtime_error
// naming the file (or the names shipped).
Questionnaire load_questionnaire(const std::string& name_or_path);
std::vector<std::string> questionnaire_names();

struct QuestionnaireAnswer {
  std::string participant, group, block, part, question;
  std::string answer;  // the option (choice), the number as typed (number), the text (text)
  int64_t utime_us = 0;
};

// Checks the answer against the instrument (the part and question exist; a choice is one of
// the scale's options, a number parses as a finite number); throws std::invalid_argument
// naming the part, question and what was expected.
void check_answer(const Questionnaire& q, const QuestionnaireAnswer& a);

// The questionnaire.jsonl line (no newline): {"format": "forearm-questionnaire-answer",
// "version", "instrument", "instrument_version", "participant", "group", "block", "part",
// "question", "type", "answer", "option_index" (choice only), "utime_us"}.
std::string answer_json_line(const Questionnaire& q, const QuestionnaireAnswer& a);

// Checks `a`, then appends its line to `path` as described above; returns the line (no
// newline). Throws std::runtime_error naming the path and the reason.
std::string append_answer(const std::string& path, const Questionnaire& q,
                          const QuestionnaireAnswer& a);
// Appends a line made elsewhere (a relayed answer, lab/questionnaire_relay.hpp) the same way.
void append_answer_line(const std::string& path, const std::string& json_line);

}  // namespace forearm
