#include "viz/panel/questionnaire_form.hpp"

#include "bus/clock.hpp"

#include <imgui.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace forearm::viz {

namespace {

std::string key_of(const QuestionnairePart& p, const Question& q) { return p.id + "." + q.id; }

// The thesis' typographic quotes as ASCII: ImGui's built-in font has no glyphs for them.
std::string plain(std::string s) {
  const std::pair<const char*, const char*> swaps[] = {
      {"\u201c", "\""}, {"\u201d", "\""}, {"\u2019", "'"}, {"\u2018", "'"}, {"\u2013", "-"}};
  for (const auto& [from, to] : swaps)
    for (size_t at = s.find(from); at != std::string::npos; at = s.find(from, at))
      s.replace(at, std::strlen(from), to);
  return s;
}

}  // namespace

QuestionnaireForm::QuestionnaireForm(Questionnaire instrument, QuestionnaireFormSettings settings)
    : instrument_(std::move(instrument)), settings_(std::move(settings)) {
  due_ = instrument_.parts_before(settings_.block, settings_.group);
  after_ = instrument_.parts_after(settings_.block, settings_.group);
  settle();
  load_text_field();
}

void QuestionnaireForm::block_done() {
  if (after_added_) return;
  after_added_ = true;
  due_.insert(due_.end(), after_.begin(), after_.end());
  settle();
  load_text_field();
}

bool QuestionnaireForm::showing() const {
  if (part_ < due_.size()) return true;
  return after_added_ && !after_.empty() && !finished_;
}

bool QuestionnaireForm::take_finished() {
  if (!finished_ || finished_taken_) return false;
  finished_taken_ = true;
  return true;
}

const QuestionnairePart* QuestionnaireForm::current_part() const {
  return part_ < due_.size() ? due_[part_] : nullptr;
}

const Question* QuestionnaireForm::current_question() const {
  const QuestionnairePart* p = current_part();
  return p != nullptr && question_ < p->questions.size() ? &p->questions[question_] : nullptr;
}

bool QuestionnaireForm::applicable(const QuestionnairePart& part, const Question& q) const {
  if (!asked_of(q.groups, settings_.group)) return false;
  if (!q.when) return true;
  const auto it = answers_.find(part.id + "." + q.when->question);
  if (it == answers_.end()) return false;  // the question it depends on was skipped
  return (it->second == q.when->option) == q.when->is;
}

void QuestionnaireForm::settle() {
  while (part_ < due_.size()) {
    const QuestionnairePart& p = *due_[part_];
    while (question_ < p.questions.size() && !applicable(p, p.questions[question_])) ++question_;
    if (question_ < p.questions.size()) return;
    ++part_;
    question_ = 0;
  }
}

void QuestionnaireForm::advance() {
  history_.emplace_back(part_, question_);
  ++question_;
  settle();
  load_text_field();
}

void QuestionnaireForm::back() {
  if (history_.empty()) return;
  std::tie(part_, question_) = history_.back();
  history_.pop_back();
  load_text_field();
}

void QuestionnaireForm::load_text_field() {
  text_.fill('\0');
  focus_text_ = true;
  const QuestionnairePart* p = current_part();
  const Question* q = current_question();
  if (p == nullptr || q == nullptr) return;
  const auto it = answers_.find(key_of(*p, *q));
  if (it != answers_.end() && q->type != QuestionType::kChoice)
    std::strncpy(text_.data(), it->second.c_str(), text_.size() - 1);
}

void QuestionnaireForm::record(const std::string& answer) {
  const QuestionnairePart& p = *current_part();
  const Question& q = *current_question();
  QuestionnaireAnswer a{
      settings_.participant_id, settings_.group, settings_.block, p.id, q.id, answer,
      bus::host_utime()};
  try {
    if (settings_.answers_path.empty())
      throw std::runtime_error("no answers file (--questionnaire-out): the answer is not saved");
    lines_.push_back(append_answer(settings_.answers_path, instrument_, a));
  } catch (const std::exception& e) {
    error_ = e.what();
    std::fprintf(stderr, "forearm-viz: questionnaire: %s\n", e.what());
    return;  // stays on the question
  }
  error_.clear();
  answers_[key_of(p, q)] = answer;
  ++answers_written_;
  advance();
}

void QuestionnaireForm::keep_rect(FormItem item, const std::string& option) {
  const ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
  rects_[{item, option}] = Rect{a.x, a.y, b.x, b.y};
}

std::optional<QuestionnaireForm::Rect> QuestionnaireForm::rect(FormItem item,
                                                               const std::string& option) const {
  const auto it = rects_.find({item, option});
  if (it == rects_.end()) return std::nullopt;
  return it->second;
}

void QuestionnaireForm::draw() {
  rects_.clear();
  const QuestionnairePart* p = current_part();
  const Question* q = current_question();
  if (p == nullptr || q == nullptr) {
    ImGui::TextColored(ImVec4(1, 0.85f, 0.3f, 1), "Questionnaire: the parts after '%s' are done",
                       settings_.block.c_str());
    ImGui::Text("%d answers written to %s", answers_written_, settings_.answers_path.c_str());
    if (ImGui::Button("Done: end the block")) finished_ = true;
    keep_rect(FormItem::kDone);
    if (!history_.empty()) {
      ImGui::SameLine();
      if (ImGui::Button("Back")) back();
      keep_rect(FormItem::kBack);
    }
    return;
  }
  int shown = 0, position = 0;
  for (size_t i = 0; i < p->questions.size(); ++i)
    if (i == question_ || applicable(*p, p->questions[i])) {
      ++shown;
      if (i <= question_) position = shown;
    }
  ImGui::TextColored(ImVec4(1, 0.85f, 0.3f, 1), "Questionnaire: %s", plain(p->title).c_str());
  ImGui::Text("question %d of %d (ask it aloud; enter the participant's answer)", position, shown);
  ImGui::TextWrapped("%s", plain(q->text).c_str());
  ImGui::PushID(key_of(*p, *q).c_str());
  if (q->type == QuestionType::kChoice) {
    const auto it = answers_.find(key_of(*p, *q));
    for (const std::string& option : instrument_.scales.at(q->scale).options) {
      const bool chosen =
          ImGui::RadioButton(option.c_str(), it != answers_.end() && it->second == option);
      keep_rect(FormItem::kOption, option);
      if (chosen) {
        record(option);
        break;  // the form moved on; the rest is drawn next frame
      }
    }
  } else {
    // The field has the keyboard while its question shows (unless a button is being pressed),
    // so the conductor types at once, and again after an Enter on an empty field.
    if (focus_text_ || !ImGui::IsAnyItemActive()) ImGui::SetKeyboardFocusHere();
    focus_text_ = false;
    const bool entered = ImGui::InputText("##answer", text_.data(), text_.size(),
                                          ImGuiInputTextFlags_EnterReturnsTrue);
    keep_rect(FormItem::kAnswerField);
    ImGui::SameLine();
    const bool save = ImGui::Button("Save");
    keep_rect(FormItem::kSave);
    if ((entered || save) && text_[0] != '\0') record(text_.data());
  }
  ImGui::PopID();
  if (ImGui::Button("Skip")) advance();
  keep_rect(FormItem::kSkip);
  if (!history_.empty()) {
    ImGui::SameLine();
    if (ImGui::Button("Back")) back();
    keep_rect(FormItem::kBack);
  }
  if (!error_.empty()) ImGui::TextColored(ImVec4(1, 0.3f, 0.3f, 1), "%s", error_.c_str());
}

}  // namespace forearm::viz
