#include "stlio/dds/topic_qos.hpp"

#include <stdexcept>

namespace stlio::dds {

TopicQos sensorDataQos() {
  TopicQos q;
  q.reliable = false;
  q.depth = 5;
  return q;
}

TopicQos reliableQos(int32_t depth) {
  TopicQos q;
  q.depth = depth;
  return q;
}

TopicQos latchedQos(int32_t depth) {
  TopicQos q;
  q.transient_local = true;
  q.depth = depth;
  return q;
}

bool parseReliability(const std::string& text) {
  if (text == "reliable") return true;
  if (text == "best_effort") return false;
  throw std::invalid_argument("'" + text + "' is not a reliability (best_effort or reliable)");
}

}  // namespace stlio::dds
