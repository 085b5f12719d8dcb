#include "stlio/dds/endpoint.hpp"

#include <array>
#include <atomic>
#include <thread>

#include "stlio/dds/dds_error.hpp"
#include "wire.hpp"

namespace stlio::dds {
namespace {

// A Cyclone return code below zero becomes a DdsError naming what failed.
dds_entity_t checked(dds_entity_t rc, const std::string& what) {
  if (rc < 0) throw DdsError(what + ": " + dds_strretcode(rc));
  return rc;
}

class QosHandle {
 public:
  explicit QosHandle(const TopicQos& q) : qos_(dds_create_qos()) {
    dds_qset_reliability(qos_, q.reliable ? DDS_RELIABILITY_RELIABLE : DDS_RELIABILITY_BEST_EFFORT,
                         DDS_MSECS(q.max_blocking_ms));
    dds_qset_durability(
        qos_, q.transient_local ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
    dds_qset_history(qos_, q.keep_all ? DDS_HISTORY_KEEP_ALL : DDS_HISTORY_KEEP_LAST, q.depth);
  }
  ~QosHandle() { dds_delete_qos(qos_); }
  QosHandle(const QosHandle&) = delete;
  QosHandle& operator=(const QosHandle&) = delete;
  const dds_qos_t* get() const { return qos_; }

 private:
  dds_qos_t* qos_;
};

template <class Message>
dds_entity_t createTopic(const Participant& participant, const std::string& name) {
  return checked(dds_create_topic(participant.handle(), Wire<Message>::descriptor(), name.c_str(),
                                  nullptr, nullptr),
                 "cannot create topic '" + name + "'");
}

}  // namespace

// --- Writer
template <class Message>
Writer<Message>::Writer(const Participant& participant, const std::string& topic,
                        const TopicQos& qos)
    : topic_(topic) {
  topic_handle_ = createTopic<Message>(participant, topic);
  const QosHandle q(qos);
  writer_ = dds_create_writer(participant.handle(), topic_handle_, q.get(), nullptr);
  if (writer_ < 0) {
    dds_delete(topic_handle_);
    checked(writer_, "cannot create a writer on '" + topic + "'");
  }
}

template <class Message>
Writer<Message>::~Writer() {
  dds_delete(writer_);
  dds_delete(topic_handle_);
}

template <class Message>
void Writer<Message>::write(const Message& message) {
  const dds_return_t rc =
      Wire<Message>::withSample(message, [&](const void* s) { return dds_write(writer_, s); });
  if (rc < 0) throw DdsError("cannot write on '" + topic_ + "': " + dds_strretcode(rc));
}

template <class Message>
uint32_t Writer<Message>::matchedReaders() const {
  dds_publication_matched_status_t status{};
  if (dds_get_publication_matched_status(writer_, &status) < 0) return 0;
  return status.current_count;
}

template <class Message>
typename Writer<Message>::Matches Writer<Message>::matches() const {
  dds_publication_matched_status_t status{};
  if (dds_get_publication_matched_status(writer_, &status) < 0) return {};
  return {status.current_count, status.total_count};
}

// --- Reader
template <class Message>
struct Reader<Message>::Listening {
  Callback callback;
  // Set (release) before the reader exists and read (acquire) by every callback: the order that
  // Cyclone's own locks guarantee, made visible to ThreadSanitizer.
  std::atomic<bool> armed{false};
  // Callbacks running: each one's end (release) is seen by the destructor (acquire) before the
  // callback's state goes. Cyclone's dds_delete already waits for them; this makes it visible.
  std::atomic<int> running{0};
  std::atomic<uint64_t> failures{0};  // callbacks ended by an exception
  dds_listener_t* listener = nullptr;
  ~Listening() {
    if (listener) dds_delete_listener(listener);
  }
};

template <class Message>
Reader<Message>::Reader(const Participant& participant, const std::string& topic,
                        const TopicQos& qos, Callback on_sample)
    : topic_(topic) {
  topic_handle_ = createTopic<Message>(participant, topic);
  const QosHandle q(qos);
  dds_listener_t* listener = nullptr;
  if (on_sample) {
    listening_ = std::make_unique<Listening>();
    listening_->callback = std::move(on_sample);
    listener = listening_->listener = dds_create_listener(listening_.get());
    // The reader handle comes as the argument: data may arrive before reader_ is assigned.
    dds_lset_data_available(listener, [](dds_entity_t reader, void* arg) {
      auto* l = static_cast<Listening*>(arg);
      if (!l->armed.load(std::memory_order_acquire)) return;
      l->running.fetch_add(1, std::memory_order_acquire);
      // Nothing may unwind into Cyclone's C frames: a failing sample (no memory) is counted.
      try {
        for (;;) {
          std::vector<Message> batch = takeFrom(reader, 16);
          if (batch.empty()) break;
          for (Message& m : batch) l->callback(std::move(m));
        }
      } catch (...) {
        l->failures.fetch_add(1, std::memory_order_relaxed);
      }
      l->running.fetch_sub(1, std::memory_order_release);
    });
    listening_->armed.store(true, std::memory_order_release);
  }
  try {
    reader_ = checked(dds_create_reader(participant.handle(), topic_handle_, q.get(), listener),
                      "cannot create a reader on '" + topic + "'");
    waitset_ = checked(dds_create_waitset(participant.handle()), "cannot create a waitset");
    read_condition_ = checked(dds_create_readcondition(reader_, DDS_ANY_STATE), "read condition");
    checked(dds_waitset_attach(waitset_, read_condition_, 0), "cannot attach to the waitset");
  } catch (...) {
    // No destructor runs for a half-built reader: its callback must not outlive listening_.
    if (waitset_ > 0) dds_delete(waitset_);
    if (reader_ > 0) dds_delete(reader_);  // waits for a running callback
    dds_delete(topic_handle_);
    throw;
  }
}

template <class Message>
Reader<Message>::~Reader() {
  dds_delete(waitset_);
  dds_delete(read_condition_);
  dds_delete(reader_);  // returns once a running listener callback has finished
  while (listening_ && listening_->running.load(std::memory_order_acquire) != 0)
    std::this_thread::yield();
  dds_delete(topic_handle_);
}

template <class Message>
std::vector<Message> Reader<Message>::take(size_t max_samples) {
  return takeFrom(reader_, max_samples);
}

template <class Message>
std::vector<Message> Reader<Message>::takeFrom(int32_t reader, size_t max_samples) {
  std::vector<Message> out;
  constexpr size_t kBatch = 16;
  std::array<void*, kBatch> samples{};
  std::array<dds_sample_info_t, kBatch> infos{};
  while (out.size() < max_samples) {
    samples.fill(nullptr);  // null buffers: Cyclone lends its own
    const size_t want = std::min(kBatch, max_samples - out.size());
    const dds_return_t n = dds_take(reader, samples.data(), infos.data(), want, want);
    if (n <= 0) break;
    // The loan goes back whatever happens while the samples are copied out.
    struct Loan {
      int32_t reader;
      void** buffers;
      int32_t count;
      ~Loan() { dds_return_loan(reader, buffers, count); }
    } loan{reader, samples.data(), n};
    for (dds_return_t i = 0; i < n; ++i) {
      if (infos[i].valid_data)
        out.push_back(Wire<Message>::fromDds(
            *static_cast<const typename Wire<Message>::Sample*>(samples[i])));
    }
    if (static_cast<size_t>(n) < want) break;
  }
  return out;
}

template <class Message>
bool Reader<Message>::waitForData(int64_t timeout_ms) {
  const dds_return_t n = dds_waitset_wait(waitset_, nullptr, 0, DDS_MSECS(timeout_ms));
  return n > 0;
}

template <class Message>
uint32_t Reader<Message>::matchedWriters() const {
  dds_subscription_matched_status_t status{};
  if (dds_get_subscription_matched_status(reader_, &status) < 0) return 0;
  return status.current_count;
}

template <class Message>
uint64_t Reader<Message>::samplesLost() const {
  dds_sample_lost_status_t lost{};
  dds_sample_rejected_status_t rejected{};
  uint64_t total = 0;
  if (dds_get_sample_lost_status(reader_, &lost) == 0) total += lost.total_count;
  if (dds_get_sample_rejected_status(reader_, &rejected) == 0) total += rejected.total_count;
  return total;
}

#define STLIO_ENDPOINTS(Message)  \
  template class Writer<Message>; \
  template class Reader<Message>;
STLIO_ENDPOINTS(io::ImuMessage)
STLIO_ENDPOINTS(io::PointCloud2Message)
STLIO_ENDPOINTS(io::OdometryMessage)
STLIO_ENDPOINTS(LivoxDriver2Message)
STLIO_ENDPOINTS(LivoxInterfacesMessage)
STLIO_ENDPOINTS(ScanLabelsMessage)
STLIO_ENDPOINTS(MapDeltaMessage)
STLIO_ENDPOINTS(MapSnapshotMessage)
STLIO_ENDPOINTS(StatusMessage)
#undef STLIO_ENDPOINTS

}  // namespace stlio::dds
