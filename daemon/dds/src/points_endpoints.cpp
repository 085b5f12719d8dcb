#include "stlio/dds/points_endpoints.hpp"

#include <stdexcept>

#include "stlio/dds/dds_error.hpp"

namespace stlio::dds {
namespace {

template <class Tagged>
std::vector<io::LivoxCustomMessage> untag(std::vector<Tagged>&& tagged) {
  std::vector<io::LivoxCustomMessage> out;
  out.reserve(tagged.size());
  for (Tagged& m : tagged) out.push_back(std::move(m));
  return out;
}

}  // namespace

PointsType parsePointsType(const std::string& text) {
  if (text == "pointcloud2") return PointsType::kPointCloud2;
  if (text == "livox_ros_driver2") return PointsType::kLivoxDriver2;
  if (text == "livox_interfaces") return PointsType::kLivoxInterfaces;
  throw std::invalid_argument("'" + text +
                              "' is not a points type (pointcloud2, livox_ros_driver2, "
                              "livox_interfaces)");
}

const char* toString(PointsType type) {
  switch (type) {
    case PointsType::kPointCloud2:
      return "pointcloud2";
    case PointsType::kLivoxDriver2:
      return "livox_ros_driver2";
    case PointsType::kLivoxInterfaces:
      return "livox_interfaces";
  }
  return "?";
}

PointsReader::PointsReader(const Participant& participant, const std::string& topic,
                           const TopicQos& qos, PointsType type, CloudCallback on_cloud,
                           LivoxCallback on_livox) {
  switch (type) {
    case PointsType::kPointCloud2:
      cloud_ = std::make_unique<Reader<io::PointCloud2Message>>(participant, topic, qos,
                                                                std::move(on_cloud));
      break;
    case PointsType::kLivoxDriver2: {
      Reader<LivoxDriver2Message>::Callback cb;
      if (on_livox) cb = [f = std::move(on_livox)](LivoxDriver2Message&& m) { f(std::move(m)); };
      driver2_ = std::make_unique<Reader<LivoxDriver2Message>>(participant, topic, qos, cb);
      break;
    }
    case PointsType::kLivoxInterfaces: {
      Reader<LivoxInterfacesMessage>::Callback cb;
      if (on_livox) cb = [f = std::move(on_livox)](LivoxInterfacesMessage&& m) { f(std::move(m)); };
      interfaces_ = std::make_unique<Reader<LivoxInterfacesMessage>>(participant, topic, qos, cb);
      break;
    }
  }
}

PointsReader::~PointsReader() = default;

std::vector<io::PointCloud2Message> PointsReader::takeClouds() {
  return cloud_ ? cloud_->take() : std::vector<io::PointCloud2Message>{};
}

std::vector<io::LivoxCustomMessage> PointsReader::takeLivox() {
  if (driver2_) return untag(driver2_->take());
  if (interfaces_) return untag(interfaces_->take());
  return {};
}

uint32_t PointsReader::matchedWriters() const {
  if (cloud_) return cloud_->matchedWriters();
  if (driver2_) return driver2_->matchedWriters();
  return interfaces_->matchedWriters();
}

PointsWriter::PointsWriter(const Participant& participant, const std::string& topic,
                           const TopicQos& qos, PointsType type)
    : type_(type) {
  switch (type) {
    case PointsType::kPointCloud2:
      cloud_ = std::make_unique<Writer<io::PointCloud2Message>>(participant, topic, qos);
      break;
    case PointsType::kLivoxDriver2:
      driver2_ = std::make_unique<Writer<LivoxDriver2Message>>(participant, topic, qos);
      break;
    case PointsType::kLivoxInterfaces:
      interfaces_ = std::make_unique<Writer<LivoxInterfacesMessage>>(participant, topic, qos);
      break;
  }
}

PointsWriter::~PointsWriter() = default;

void PointsWriter::write(const io::PointCloud2Message& cloud) {
  if (!cloud_)
    throw DdsError(std::string("a PointCloud2 cannot go on a ") + toString(type_) + " topic");
  cloud_->write(cloud);
}

void PointsWriter::write(const io::LivoxCustomMessage& cloud) {
  // The tagged types add nothing to the layout: a copy-free view would need a cast; one copy of
  // a Livox scan (~50k points x 19 bytes) is cheap next to its serialisation.
  if (driver2_) {
    LivoxDriver2Message m;
    static_cast<io::LivoxCustomMessage&>(m) = cloud;
    driver2_->write(m);
  } else if (interfaces_) {
    LivoxInterfacesMessage m;
    static_cast<io::LivoxCustomMessage&>(m) = cloud;
    interfaces_->write(m);
  } else {
    throw DdsError("a Livox CustomMsg cannot go on a pointcloud2 topic");
  }
}

uint32_t PointsWriter::matchedReaders() const {
  if (cloud_) return cloud_->matchedReaders();
  if (driver2_) return driver2_->matchedReaders();
  return interfaces_->matchedReaders();
}

}  // namespace stlio::dds
