#pragma once
// The questionnaire on the operator panel (thesis §6.3.1: "the participant was asked to answer
// the relevant part of the questionnaire" after each experiment; Appendix A). The conductor reads
// each question out and enters the participant's answer: a click on an option, or typed text or
// a number and Save (or Enter). One question at a time, so the form fits any panel size; Skip
// leaves a question unanswered, Back returns to the previous one (a new answer is appended and
// the last one counts).
//
// Which parts are due comes from the instrument (questionnaire/questionnaire.hpp): the parts asked
// before this viz's block from the start, the parts asked after it once the block's task is done
// (TASK_STATE PHASE_DONE), each with the questions for the participant's group whose condition
// holds. Every answer is appended to the session's questionnaire.jsonl as it is entered (and kept
// in lines_written, which the node publishes for a session host on another PC). When the
// parts after the block are through, Done reports it (take_finished), and the node tells the lab
// on CONTROL_CMD, which then ends the block.
//
// The form draws into the operator panel's ImGui window (operator_panel.hpp calls draw()); input
// comes through the panel's surface events, so tests click options and type text with injected
// events as a window would deliver them.

#include "questionnaire/questionnaire.hpp"

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace forearm::viz {

struct QuestionnaireFormSettings {
  std::string participant_id, group;
  std::string block;         // the protocol block this viz shows (lab/protocol.hpp's name)
  std::string answers_path;  // the session's questionnaire.jsonl
};

enum class FormItem { kOption, kAnswerField, kSave, kSkip, kBack, kDone };

class QuestionnaireForm {
 public:
  using Rect = std::array<float, 4>;  // x0, y0, x1, y1 in the panel's framebuffer pixels

  QuestionnaireForm(Questionnaire instrument, QuestionnaireFormSettings settings);

  // The block's task is done: the parts asked after it become due (once).
  void block_done();
  // Whether a part is due and not through, or the final Done is still to be pressed.
  bool showing() const;
  // Whether parts follow this block for this participant (the lab waits for them).
  bool parts_follow() const { return !after_.empty(); }

  // Lays out the current question in the current ImGui window; answers are written here.
  void draw();
  // True once, after Done was pressed at the end of the parts after the block.
  bool take_finished();

  const QuestionnairePart* current_part() const;
  const Question* current_question() const;  // null at the end
  // Where an item of the current question was drawn in the last frame (kOption: `option`).
  std::optional<Rect> rect(FormItem item, const std::string& option = "") const;
  int answers_written() const { return answers_written_; }
  // Every line written to answers_path, in order, byte for byte (the node publishes them).
  const std::vector<std::string>& lines_written() const { return lines_; }
  const std::string& error() const { return error_; }  // the last failed write, if any

 private:
  bool applicable(const QuestionnairePart& part, const Question& q) const;
  void settle();   // moves forward to an applicable question (or the end)
  void advance();  // past the current question
  void back();
  void record(const std::string& answer);
  void load_text_field();
  void keep_rect(FormItem item, const std::string& option = "");

  Questionnaire instrument_;
  QuestionnaireFormSettings settings_;
  std::vector<const QuestionnairePart*> due_, after_;
  bool after_added_ = false, finished_ = false, finished_taken_ = false;
  size_t part_ = 0, question_ = 0;
  std::vector<std::pair<size_t, size_t>> history_;  // for Back
  std::map<std::string, std::string> answers_;      // "part.question" -> the last answer
  std::array<char, 1024> text_{};
  bool focus_text_ = true;
  int answers_written_ = 0;
  std::vector<std::string> lines_;
  std::string error_;
  std::map<std::pair<FormItem, std::string>, Rect> rects_;
};

}  // namespace forearm::viz
