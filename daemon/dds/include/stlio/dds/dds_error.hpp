#pragma once
// A failed Cyclone DDS call: what() names the call and Cyclone's reason.
#include <stdexcept>
#include <string>

namespace stlio::dds {

class DdsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace stlio::dds
