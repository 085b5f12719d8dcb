#pragma once
// The domain participant every reader and writer of a process hangs from. Deleting it deletes
// them all; readers and writers must still be destroyed first (their own destructors do that).
#include <cstdint>

namespace stlio::dds {

class Participant {
 public:
  // Throws DdsError when the domain cannot be joined (bad CYCLONEDDS_URI, no interface...).
  explicit Participant(uint32_t domain_id);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  int32_t handle() const { return handle_; }  // dds_entity_t
  uint32_t domain() const { return domain_; }

 private:
  int32_t handle_ = 0;
  uint32_t domain_ = 0;
};

}  // namespace stlio::dds
