#include "questionnaire/questionnaire.hpp"

#include "common/json_fields.hpp"
#include "common/text_file.hpp"
#include "common/text.hpp"
#include "questionnaire/questionnaire_presets.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <set>
#include <stdexcept>

namespace forearm {
namespace {

using json = nlohmann::json;

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

bool contains(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

std::vector<std::string> strings(const JsonFields& f, const json& obj, const std::string& path,
                                 const char* key, bool non_empty) {
  const json& arr = f.array(obj, path, key);
  const std::string p = JsonFields::join(path, key);
  if (non_empty && arr.empty()) f.fail(p, "expected at least one entry");
  std::vector<std::string> out;
  for (size_t i = 0; i < arr.size(); ++i) {
    if (!arr[i].is_string() || arr[i].get<std::string>().empty())
      f.fail(JsonFields::index(p, i), "expected a non-empty string");
    if (contains(out, arr[i].get<std::string>()))
      f.fail(JsonFields::index(p, i), "'" + arr[i].get<std::string>() + "' twice");
    out.push_back(arr[i].get<std::string>());
  }
  return out;
}

std::string optional_string(const JsonFields& f, const json& obj, const std::string& path,
                            const char* key) {
  return obj.contains(key) ? f.string(obj, path, key) : std::string();
}

std::vector<std::string> groups_of(const JsonFields& f, const json& obj, const std::string& path,
                                   const std::vector<std::string>& known) {
  if (!obj.contains("groups")) return {};
  std::vector<std::string> g = strings(f, obj, path, "groups", true);
  for (size_t i = 0; i < g.size(); ++i)
    if (!contains(known, g[i]))
      f.fail(JsonFields::index(JsonFields::join(path, "groups"), i),
             "unknown group '" + g[i] + "' (the instrument's groups: " + joined(known) + ")");
  return g;
}

AnswerScale parse_scale(const JsonFields& f, const json& obj, const std::string& path) {
  static const char* const kKnown[] = {"options", "aliases", "diverging"};
  f.reject_unknown(obj, path, kKnown);
  AnswerScale s;
  s.options = strings(f, obj, path, "options", true);
  if (s.options.size() < 2) f.fail(JsonFields::join(path, "options"), "expected two or more");
  if (obj.contains("aliases")) {
    const json& a = f.member(obj, path, "aliases");
    const std::string p = JsonFields::join(path, "aliases");
    if (!a.is_object()) f.fail(p, "expected an object {\"other spelling\": \"option\"}");
    for (auto it = a.begin(); it != a.end(); ++it) {
      if (!it->is_string() || !contains(s.options, it->get<std::string>()))
        f.fail(p + "." + it.key(), "expected one of the options (" + joined(s.options) + ")");
      s.aliases[it.key()] = it->get<std::string>();
    }
  }
  if (obj.contains("diverging")) s.diverging = f.boolean(obj, path, "diverging");
  return s;
}

Question parse_question(const JsonFields& f, const json& obj, const std::string& path,
                        const Questionnaire& q, const std::vector<Question>& earlier) {
  static const char* const kKnown[] = {"id", "text", "type", "scale", "groups", "when"};
  f.reject_unknown(obj, path, kKnown);
  Question out;
  out.id = f.string(obj, path, "id");
  if (out.id.empty()) f.fail(JsonFields::join(path, "id"), "expected a non-empty string");
  for (const Question& e : earlier)
    if (e.id == out.id) f.fail(JsonFields::join(path, "id"), "'" + out.id + "' twice in the part");
  out.text = f.string(obj, path, "text");
  const std::string type = f.string(obj, path, "type");
  if (type == "choice")
    out.type = QuestionType::kChoice;
  else if (type == "number")
    out.type = QuestionType::kNumber;
  else if (type == "text")
    out.type = QuestionType::kText;
  else
    f.fail(JsonFields::join(path, "type"), "expected choice, number or text, got '" + type + "'");
  if (out.type == QuestionType::kChoice) {
    out.scale = f.string(obj, path, "scale");
    if (q.scales.count(out.scale) == 0) {
      std::vector<std::string> names;
      for (const auto& [name, s] : q.scales) names.push_back(name);
      f.fail(JsonFields::join(path, "scale"),
             "unknown scale '" + out.scale + "' (scales: " + joined(names) + ")");
    }
  } else if (obj.contains("scale")) {
    f.fail(JsonFields::join(path, "scale"), "only a choice question has a scale");
  }
  out.groups = groups_of(f, obj, path, q.groups);
  if (obj.contains("when")) {
    const json& w = f.member(obj, path, "when");
    const std::string p = JsonFields::join(path, "when");
    static const char* const kWhen[] = {"question", "is", "is_not"};
    f.reject_unknown(w, p, kWhen);
    AnswerCondition c;
    c.question = f.string(w, p, "question");
    if (w.contains("is") == w.contains("is_not")) f.fail(p, "expected one of is, is_not");
    c.is = w.contains("is");
    c.option = f.string(w, p, c.is ? "is" : "is_not");
    const Question* ref = nullptr;
    for (const Question& e : earlier)
      if (e.id == c.question) ref = &e;
    if (ref == nullptr || ref->type != QuestionType::kChoice)
      f.fail(JsonFields::join(p, "question"),
             "expected an earlier choice question of this part, got '" + c.question + "'");
    const AnswerScale& s = q.scales.at(ref->scale);
    if (!contains(s.options, c.option))
      f.fail(
          JsonFields::join(p, c.is ? "is" : "is_not"),
          "'" + c.option + "' is not an option of '" + ref->id + "' (" + joined(s.options) + ")");
    out.when = c;
  }
  return out;
}

QuestionnairePart parse_part(const JsonFields& f, const json& obj, const std::string& path,
                             const Questionnaire& q) {
  static const char* const kKnown[] = {"id",     "title",  "asked",  "task",
                                       "device", "figure", "groups", "questions"};
  f.reject_unknown(obj, path, kKnown);
  QuestionnairePart p;
  p.id = f.string(obj, path, "id");
  if (p.id.empty()) f.fail(JsonFields::join(path, "id"), "expected a non-empty string");
  if (q.part(p.id) != nullptr) f.fail(JsonFields::join(path, "id"), "'" + p.id + "' twice");
  p.title = f.string(obj, path, "title");
  const json& asked = f.member(obj, path, "asked");
  const std::string ap = JsonFields::join(path, "asked");
  static const char* const kAsked[] = {"before_block", "after_block"};
  f.reject_unknown(asked, ap, kAsked);
  if (asked.contains("before_block") == asked.contains("after_block"))
    f.fail(ap, "expected one of before_block, after_block (a protocol block's name)");
  p.before_block = optional_string(f, asked, ap, "before_block");
  p.after_block = optional_string(f, asked, ap, "after_block");
  if (p.before_block.empty() && p.after_block.empty())
    f.fail(ap, "expected a non-empty block name");
  p.task = optional_string(f, obj, path, "task");
  p.device = optional_string(f, obj, path, "device");
  p.figure = optional_string(f, obj, path, "figure");
  p.groups = groups_of(f, obj, path, q.groups);
  const json& qs = f.array(obj, path, "questions");
  const std::string qp = JsonFields::join(path, "questions");
  if (qs.empty()) f.fail(qp, "expected at least one question");
  for (size_t i = 0; i < qs.size(); ++i)
    p.questions.push_back(parse_question(f, qs[i], JsonFields::index(qp, i), q, p.questions));
  return p;
}

const Question* find_question(const QuestionnairePart& p, const std::string& id) {
  for (const Question& q : p.questions)
    if (q.id == id) return &q;
  return nullptr;
}

}  // namespace

const QuestionnairePart* Questionnaire::part(const std::string& id) const {
  for (const QuestionnairePart& p : parts)
    if (p.id == id) return &p;
  return nullptr;
}

bool asked_of(const std::vector<std::string>& groups, const std::string& group) {
  return groups.empty() || group.empty() || contains(groups, group);
}

std::vector<const QuestionnairePart*> Questionnaire::parts_before(const std::string& block,
                                                                  const std::string& group) const {
  std::vector<const QuestionnairePart*> out;
  for (const QuestionnairePart& p : parts)
    if (p.before_block == block && asked_of(p.groups, group)) out.push_back(&p);
  return out;
}

std::vector<const QuestionnairePart*> Questionnaire::parts_after(const std::string& block,
                                                                 const std::string& group) const {
  std::vector<const QuestionnairePart*> out;
  for (const QuestionnairePart& p : parts)
    if (p.after_block == block && asked_of(p.groups, group)) out.push_back(&p);
  return out;
}

Questionnaire parse_questionnaire(const std::string& text, const std::string& where) {
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::parse_error& e) {
    throw std::runtime_error(where + ": not valid JSON (" + e.what() + ")");
  }
  const JsonFields f(where);
  static const char* const kKnown[] = {"format",      "version", "name",   "title", "source",
                                       "description", "groups",  "scales", "parts"};
  f.reject_unknown(doc, "", kKnown);
  if (f.string(doc, "", "format") != "forearm-questionnaire")
    f.fail("format", "expected \"forearm-questionnaire\"");
  Questionnaire q;
  q.version = int(f.integer(doc, "", "version"));
  if (q.version != kQuestionnaireVersion)
    f.fail("version", "expected " + std::to_string(kQuestionnaireVersion) + ", got " +
                          std::to_string(q.version));
  q.name = f.string(doc, "", "name");
  if (q.name.empty()) f.fail("name", "expected a non-empty string");
  q.title = f.string(doc, "", "title");
  q.source = optional_string(f, doc, "", "source");
  q.description = optional_string(f, doc, "", "description");
  q.groups = strings(f, doc, "", "groups", true);
  const json& scales = f.member(doc, "", "scales");
  if (!scales.is_object() || scales.empty()) f.fail("scales", "expected an object of scales");
  for (auto it = scales.begin(); it != scales.end(); ++it)
    q.scales[it.key()] = parse_scale(f, *it, "scales." + it.key());
  const json& parts = f.array(doc, "", "parts");
  if (parts.empty()) f.fail("parts", "expected at least one part");
  for (size_t i = 0; i < parts.size(); ++i)
    q.parts.push_back(parse_part(f, parts[i], JsonFields::index("parts", i), q));
  return q;
}

std::vector<std::string> questionnaire_names() {
  std::vector<std::string> names;
  for (const auto& [name, text] : detail::builtin_questionnaires()) names.push_back(name);
  return names;
}

Questionnaire load_questionnaire(const std::string& name_or_path) {
  for (const auto& [name, text] : detail::builtin_questionnaires())
    if (name == name_or_path) return parse_questionnaire(text, name + ".json (shipped)");
  const std::optional<std::string> text = read_text_file(name_or_path);
  if (!text)
    throw std::runtime_error("questionnaire '" + name_or_path +
                             "': no such file, and no shipped instrument of that name (shipped: " +
                             joined(questionnaire_names()) + ")");
  return parse_questionnaire(*text, name_or_path);
}

void check_answer(const Questionnaire& q, const QuestionnaireAnswer& a) {
  const QuestionnairePart* part = q.part(a.part);
  if (part == nullptr) throw std::invalid_argument("no part '" + a.part + "' in " + q.name);
  const Question* question = find_question(*part, a.question);
  if (question == nullptr)
    throw std::invalid_argument("no question '" + a.question + "' in part '" + a.part + "'");
  const std::string where = a.part + "." + a.question + ": ";
  if (question->type == QuestionType::kChoice) {
    const AnswerScale& s = q.scales.at(question->scale);
    if (!contains(s.options, a.answer))
      throw std::invalid_argument(where + "expected one of " + joined(s.options) + ", got '" +
                                  a.answer + "'");
  } else if (question->type == QuestionType::kNumber) {
    if (!to_double(a.answer))
      throw std::invalid_argument(where + "expected a number, got '" + a.answer + "'");
  }
}

std::string answer_json_line(const Questionnaire& q, const QuestionnaireAnswer& a) {
  check_answer(q, a);
  const Question& question = *find_question(*q.part(a.part), a.question);
  json line = {{"format", "forearm-questionnaire-answer"},
               {"version", kQuestionnaireAnswerVersion},
               {"instrument", q.name},
               {"instrument_version", q.version},
               {"participant", a.participant},
               {"group", a.group},
               {"block", a.block},
               {"part", a.part},
               {"question", a.question}};
  if (question.type == QuestionType::kChoice) {
    const auto& options = q.scales.at(question.scale).options;
    line["type"] = "choice";
    line["answer"] = a.answer;
    line["option_index"] = std::find(options.begin(), options.end(), a.answer) - options.begin();
  } else if (question.type == QuestionType::kNumber) {
    line["type"] = "number";
    line["answer"] = std::stod(a.answer);
  } else {
    line["type"] = "text";
    line["answer"] = a.answer;
  }
  line["utime_us"] = a.utime_us;
  return line.dump();
}

void append_answer_line(const std::string& path, const std::string& json_line) {
  const std::string line = json_line + "\n";
  const int fd = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error("cannot append to '" + path + "': " + std::strerror(errno));
  const ssize_t n = ::write(fd, line.data(), line.size());
  const int write_errno = errno;
  const bool synced = n == ssize_t(line.size()) && ::fsync(fd) == 0;
  const int sync_errno = errno;
  ::close(fd);
  if (n != ssize_t(line.size()))
    throw std::runtime_error("cannot append to '" + path +
                             "': " + (n < 0 ? std::strerror(write_errno) : "short write"));
  if (!synced) throw std::runtime_error("cannot sync '" + path + "': " + std::strerror(sync_errno));
}

std::string append_answer(const std::string& path, const Questionnaire& q,
                          const QuestionnaireAnswer& a) {
  std::string line = answer_json_line(q, a);
  append_answer_line(path, line);
  return line;
}

}  // namespace forearm
