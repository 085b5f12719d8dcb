// The MCAP writer (https://mcap.dev/spec): little-endian records <u8 op><u64 length><content>.
#include <cstring>
#include <fstream>

#include "stlio/io/ros2_bag.hpp"

namespace stlio::io {
namespace {

constexpr uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};

class Record {
 public:
  template <class T>
  Record& number(T v) {
    const auto* p = reinterpret_cast<const uint8_t*>(&v);  // little-endian targets only
    bytes_.insert(bytes_.end(), p, p + sizeof v);
    return *this;
  }
  Record& string(const std::string& s) {
    number(static_cast<uint32_t>(s.size()));
    bytes_.insert(bytes_.end(), s.begin(), s.end());
    return *this;
  }
  Record& raw(const uint8_t* data, size_t size) {
    bytes_.insert(bytes_.end(), data, data + size);
    return *this;
  }
  const std::vector<uint8_t>& bytes() const { return bytes_; }

 private:
  std::vector<uint8_t> bytes_;
};

}  // namespace

struct McapWriter::Impl {
  std::string path;
  std::ofstream out;
  uint16_t next_id = 1;
  uint32_t sequence = 0;
  bool closed = false;

  void emit(uint8_t op, const Record& r) {
    out.put(static_cast<char>(op));
    const uint64_t n = r.bytes().size();
    out.write(reinterpret_cast<const char*>(&n), 8);
    out.write(reinterpret_cast<const char*>(r.bytes().data()), static_cast<std::streamsize>(n));
  }
};

McapWriter::McapWriter(const std::string& path) : impl_(std::make_unique<Impl>()) {
  impl_->path = path;
  impl_->out.open(path, std::ios::binary | std::ios::trunc);
  if (!impl_->out) throw Ros2BagError("cannot create '" + path + "'");
  impl_->out.write(reinterpret_cast<const char*>(kMagic), 8);
  impl_->emit(0x01, Record().string("ros2").string("stlio"));  // Header: profile, library
}

McapWriter::~McapWriter() {
  try {
    close();
  } catch (const Ros2BagError&) {
    // Destructors do not throw; close() reports the error to callers who ask.
  }
}

uint16_t McapWriter::addChannel(const std::string& topic, const std::string& type,
                                const std::string& definition) {
  const uint16_t id = impl_->next_id++;
  Record schema;
  schema.number(id).string(type).string("ros2msg");
  schema.number(static_cast<uint32_t>(definition.size()))
      .raw(reinterpret_cast<const uint8_t*>(definition.data()), definition.size());
  impl_->emit(0x03, schema);
  Record channel;
  channel.number(id).number(id).string(topic).string("cdr").number(uint32_t{0});  // no metadata
  impl_->emit(0x04, channel);
  return id;
}

void McapWriter::write(uint16_t channel, int64_t log_time_ns, const std::vector<uint8_t>& cdr) {
  Record m;
  m.number(channel).number(impl_->sequence++);
  m.number(static_cast<uint64_t>(log_time_ns)).number(static_cast<uint64_t>(log_time_ns));
  m.raw(cdr.data(), cdr.size());
  impl_->emit(0x05, m);
}

void McapWriter::close() {
  if (impl_->closed) return;
  impl_->closed = true;
  impl_->emit(0x0F, Record().number(uint32_t{0}));  // DataEnd: no CRC
  impl_->emit(0x02, Record().number(uint64_t{0}).number(uint64_t{0}).number(uint32_t{0}));
  impl_->out.write(reinterpret_cast<const char*>(kMagic), 8);
  impl_->out.close();
  if (!impl_->out) throw Ros2BagError("error while writing '" + impl_->path + "'");
}

}  // namespace stlio::io
