#include "stlio/dds/participant.hpp"

#include <dds/dds.h>

#include <string>

#include "stlio/dds/dds_error.hpp"

namespace stlio::dds {

Participant::Participant(uint32_t domain_id) : domain_(domain_id) {
  handle_ = dds_create_participant(domain_id, nullptr, nullptr);
  if (handle_ < 0)
    throw DdsError("cannot join DDS domain " + std::to_string(domain_id) + ": " +
                   dds_strretcode(handle_) + " (check CYCLONEDDS_URI)");
}

Participant::~Participant() { dds_delete(handle_); }

}  // namespace stlio::dds
