#pragma once
// Typed DDS readers and writers over the plain message structs (stlio/io/messages.hpp,
// stlio/dds/stlio_messages.hpp). The generated C types stay in this library's .cpp files:
// Message is one of io::ImuMessage, io::PointCloud2Message, io::OdometryMessage,
// LivoxDriver2Message, LivoxInterfacesMessage, ScanLabelsMessage, MapDeltaMessage,
// MapSnapshotMessage, StatusMessage.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "stlio/dds/participant.hpp"
#include "stlio/dds/topic_qos.hpp"

namespace stlio::dds {

template <class Message>
class Writer {
 public:
  Writer(const Participant& participant, const std::string& topic, const TopicQos& qos);
  ~Writer();
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  // Throws DdsError when the sample cannot be written (e.g. a RELIABLE write timed out).
  void write(const Message& message);
  uint32_t matchedReaders() const;
  // Readers matched now, and ever (each match counted once, also those gone since): a total
  // that grew tells of a new reader.
  struct Matches {
    uint32_t current = 0, total = 0;
  };
  Matches matches() const;
  const std::string& topic() const { return topic_; }

 private:
  std::string topic_;
  int32_t topic_handle_ = 0, writer_ = 0;
};

template <class Message>
class Reader {
 public:
  // Called on Cyclone's receive thread, once per valid sample, in arrival order: take the sample
  // and hand it on; never block there.
  using Callback = std::function<void(Message&&)>;
  // With a callback the reader delivers by listener; without, take() polls.
  Reader(const Participant& participant, const std::string& topic, const TopicQos& qos,
         Callback on_sample = {});
  ~Reader();  // waits for a running callback to return
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  std::vector<Message> take(size_t max_samples = 64);
  // Blocks up to timeout_ms for data; true when some is there.
  bool waitForData(int64_t timeout_ms);
  uint32_t matchedWriters() const;
  const std::string& topic() const { return topic_; }
  // Samples the middleware reported lost (e.g. BEST_EFFORT gaps it noticed) and rejected.
  uint64_t samplesLost() const;

 private:
  struct Listening;
  static std::vector<Message> takeFrom(int32_t reader, size_t max_samples);
  std::string topic_;
  int32_t topic_handle_ = 0, reader_ = 0, waitset_ = 0, read_condition_ = 0;
  std::unique_ptr<Listening> listening_;
};

}  // namespace stlio::dds
