#pragma once
// The one error type of strict YAML reading. It has its own header, free of yaml-cpp, so that a
// module's public header can name it (as an alias of its own error type) without exposing YAML.
#include <stdexcept>

namespace stlio::yaml {

class YamlError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace stlio::yaml
