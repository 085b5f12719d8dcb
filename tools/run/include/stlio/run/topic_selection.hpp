#pragma once
// Which topics of a bag the runner reads: the configured or command-line ones, or else the only
// topic of each kind. Ambiguity and absence are errors that list the candidates, so the user
// knows what to pass.
#include <stdexcept>
#include <string>
#include <vector>

#include "stlio/io/bag.hpp"

namespace stlio::run {

class TopicError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class CloudKind { kPointCloud2, kLivoxCustom };

struct SelectedTopics {
  std::string imu;
  std::string points;
  std::string points_datatype;  // as in the bag, e.g. livox_ros_driver2/CustomMsg
  CloudKind points_kind = CloudKind::kPointCloud2;
  uint64_t imu_messages = 0;
  uint64_t points_messages = 0;
};

bool isImuType(const std::string& datatype);
bool isCloudType(const std::string& datatype);  // PointCloud2 or either Livox CustomMsg

// `imu_topic` / `points_topic`: the requested names, empty for auto-detection. Throws TopicError
// for: a requested topic the bag lacks or of the wrong type, no candidate, several candidates.
// imu_required false (given poses): a bag without an IMU topic gives an empty `imu`.
SelectedTopics selectTopics(const std::vector<io::BagTopic>& topics, const std::string& imu_topic,
                            const std::string& points_topic, bool imu_required = true);

}  // namespace stlio::run
