#include "lab/questionnaire_relay.hpp"

#include "bus/lcm_connection.hpp"
#include "questionnaire/questionnaire.hpp"

#include <nlohmann/json.hpp>

#include <cstdio>

namespace forearm::lab {

QuestionnaireRelay::QuestionnaireRelay(lcm::LCM& lcm, const bus::Channels& channels,
                                       std::string path, std::string participant)
    : lcm_(lcm), path_(std::move(path)), participant_(std::move(participant)) {
  subscription_ =
      bus::subscribe(lcm_, channels.questionnaire_answer(), &QuestionnaireRelay::on_answer, this);
}

QuestionnaireRelay::~QuestionnaireRelay() { lcm_.unsubscribe(subscription_); }

void QuestionnaireRelay::on_answer(const lcm::ReceiveBuffer*, const std::string&,
                                   const questionnaire_answer_t* m) {
  if (written_.count(m->line) != 0) {
    ++repeats_;
    return;
  }
  const nlohmann::json j = nlohmann::json::parse(m->line, nullptr, false);
  const bool answer = j.is_object() && j.value("format", "") == "forearm-questionnaire-answer";
  if (!answer || j.value("participant", "") != participant_) {
    if (refused_++ == 0)
      std::fprintf(stderr,
                   "forearm-lab: warning: QUESTIONNAIRE_ANSWER seq %lld is not an answer of "
                   "participant '%s' (a viz of another session on this bus?): not written\n",
                   static_cast<long long>(m->seq), participant_.c_str());
    return;
  }
  try {
    append_answer_line(path_, m->line);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "forearm-lab: error: questionnaire answer: %s\n", e.what());
    return;  // the viz sends it again at Done
  }
  written_.insert(m->line);
  ++appended_;
}

}  // namespace forearm::lab
