// MCAP (https://mcap.dev/spec): records <u8 opcode><u64 length><content>, little-endian, between
// two 8-byte magics. The data section is read record by record up to DataEnd; messages are in
// Message records, on their own or inside Chunk records (uncompressed, zstd or lz4 frames).
// Written here rather than taken from a library: there is no MCAP package in Debian 12.
#include <lz4frame.h>
#include <zstd.h>

#include <cstring>
#include <fstream>
#include <map>
#include <set>

#include "ros2_storage.hpp"

namespace stlio::io {
namespace {

constexpr uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};
constexpr uint64_t kMaxCompressionRatio = 1024;  // uncompressed / compressed, per chunk
enum Opcode : uint8_t {
  kHeader = 0x01, kFooter = 0x02, kSchema = 0x03, kChannel = 0x04, kMessage = 0x05,
  kChunk = 0x06, kDataEnd = 0x0F,
};

// Bounds-checked little-endian reads over one record's content.
class Cursor {
 public:
  Cursor(const uint8_t* data, size_t size, const std::string& where)
      : data_(data), size_(size), where_(where) {}
  template <class T>
  T number() {
    T v;
    std::memcpy(&v, take(sizeof v), sizeof v);  // MCAP is little-endian, as is every target here
    return v;
  }
  std::string string() {
    const uint32_t n = number<uint32_t>();
    const uint8_t* p = take(n);
    return std::string(reinterpret_cast<const char*>(p), n);
  }
  const uint8_t* take(size_t n) {
    if (n > size_ - pos_) throw Ros2BagError(where_ + ": record truncated");
    const uint8_t* p = data_ + pos_;
    pos_ += n;
    return p;
  }
  size_t remaining() const { return size_ - pos_; }

 private:
  const uint8_t* data_;
  size_t size_, pos_ = 0;
  std::string where_;
};

struct Channel {
  std::string topic, type, encoding;
};

class McapFile : public Ros2BagReader::Storage {
 public:
  explicit McapFile(const std::string& path) : path_(path) {
    scan([&](uint8_t op, Cursor& c) { index(op, c); });
  }

  std::vector<Ros2Topic> topics() const override {
    std::map<std::string, Ros2Topic> by_name;
    for (const auto& [id, ch] : channels_) {
      Ros2Topic& t = by_name[ch.topic];
      t.name = ch.topic;
      t.type = ch.type;
      t.serialization_format = ch.encoding;
      auto n = counts_.find(id);
      t.message_count += n == counts_.end() ? 0 : n->second;
    }
    std::vector<Ros2Topic> out;
    for (auto& [name, t] : by_name) out.push_back(t);
    return out;
  }

  void read(const std::vector<std::string>& topics,
            const std::function<void(const Ros2Message&)>& fn) const override {
    const std::set<std::string> wanted(topics.begin(), topics.end());
    scan([&](uint8_t op, Cursor& c) {
      if (op != kMessage) return;
      const uint16_t id = c.number<uint16_t>();
      c.number<uint32_t>();  // sequence
      const uint64_t log_time = c.number<uint64_t>();
      c.number<uint64_t>();  // publish time
      auto ch = channels_.find(id);
      if (ch == channels_.end())
        throw Ros2BagError(path_ + ": message on channel " + std::to_string(id) +
                           " before its Channel record");
      if (!wanted.empty() && wanted.count(ch->second.topic) == 0) return;
      const size_t n = c.remaining();
      fn(Ros2Message{ch->second.topic, ch->second.type, static_cast<int64_t>(log_time),
                     c.take(n), n});
    });
  }

 private:
  void index(uint8_t op, Cursor& c) {
    if (op == kSchema) {
      const uint16_t id = c.number<uint16_t>();
      schemas_[id] = c.string();  // name; encoding and data are not needed
    } else if (op == kChannel) {
      const uint16_t id = c.number<uint16_t>();
      const uint16_t schema = c.number<uint16_t>();
      Channel ch;
      ch.topic = c.string();
      ch.encoding = c.string();
      auto s = schemas_.find(schema);
      if (schema == 0) {
        channels_[id] = ch;  // schema 0: no schema, type unknown
        return;
      }
      if (s == schemas_.end())
        throw Ros2BagError(path_ + ": channel " + ch.topic + " names unknown schema " +
                           std::to_string(schema));
      ch.type = s->second;
      channels_[id] = ch;
    } else if (op == kMessage) {
      ++counts_[c.number<uint16_t>()];
    }
  }

  // Calls fn for every record of the data section, chunks opened, in file order.
  template <class Fn>
  void scan(const Fn& fn) const {
    std::ifstream in(path_, std::ios::binary);
    if (!in) throw Ros2BagError("cannot open '" + path_ + "'");
    uint8_t magic[8];
    if (!in.read(reinterpret_cast<char*>(magic), 8) || std::memcmp(magic, kMagic, 8) != 0)
      throw Ros2BagError(path_ + ": not an MCAP file (no magic)");
    in.seekg(0, std::ios::end);
    const uint64_t file_size = static_cast<uint64_t>(in.tellg());
    in.seekg(8);
    std::vector<uint8_t> content, chunk;
    for (;;) {
      uint8_t op = 0;
      uint64_t length = 0;
      if (!in.read(reinterpret_cast<char*>(&op), 1) ||
          !in.read(reinterpret_cast<char*>(&length), 8))
        throw Ros2BagError(path_ + ": ends without DataEnd/Footer (truncated?)");
      if (op == kDataEnd || op == kFooter) return;
      // A corrupt length must not make us allocate the impossible: no record is longer than
      // the rest of the file, nor than 1 GiB (rosbag2 chunks are a few MB).
      const uint64_t left = file_size - static_cast<uint64_t>(in.tellg());
      if (length > left)
        throw Ros2BagError(path_ + ": truncated record (opcode " + std::to_string(op) + ", " +
                           std::to_string(length) + " bytes claimed, " + std::to_string(left) +
                           " left)");
      if (length > (uint64_t{1} << 30)) throw Ros2BagError(path_ + ": record length too large");
      content.resize(length);
      if (!in.read(reinterpret_cast<char*>(content.data()), static_cast<std::streamsize>(length)))
        throw Ros2BagError(path_ + ": truncated record (opcode " + std::to_string(op) + ")");
      Cursor c(content.data(), content.size(), path_);
      if (op != kChunk) {
        fn(op, c);
        continue;
      }
      const std::vector<uint8_t>& records = openChunk(c, chunk);
      Cursor r(records.data(), records.size(), path_ + " chunk");
      while (r.remaining() > 0) {
        const uint8_t inner_op = r.number<uint8_t>();
        const uint64_t inner_length = r.number<uint64_t>();
        if (inner_length > r.remaining()) throw Ros2BagError(path_ + ": chunk record truncated");
        Cursor inner(r.take(inner_length), inner_length, path_);
        fn(inner_op, inner);
      }
    }
  }

  // The records of a Chunk, decompressed into `buffer` (or in place when uncompressed).
  const std::vector<uint8_t>& openChunk(Cursor& c, std::vector<uint8_t>& buffer) const {
    c.number<uint64_t>();  // message start time
    c.number<uint64_t>();  // message end time
    const uint64_t uncompressed = c.number<uint64_t>();
    c.number<uint32_t>();  // CRC of the uncompressed records (not checked: zstd / lz4 check theirs)
    const std::string compression = c.string();
    const uint64_t size = c.number<uint64_t>();
    const uint8_t* src = c.take(size);
    // Neither zstd nor lz4 gets near 1024:1 on recorded messages; a corrupt size claiming more
    // must not make us allocate it.
    if (uncompressed > (uint64_t{1} << 30) ||
        (!compression.empty() && uncompressed > size * kMaxCompressionRatio))
      throw Ros2BagError(path_ + ": chunk claims " + std::to_string(uncompressed) +
                         " bytes from " + std::to_string(size) + " " + compression + " bytes");
    buffer.resize(uncompressed);
    if (compression.empty()) {
      if (size != uncompressed) throw Ros2BagError(path_ + ": chunk sizes disagree");
      if (size > 0) std::memcpy(buffer.data(), src, size);  // an empty vector's data() is null
    } else if (compression == "zstd") {
      const size_t n = ZSTD_decompress(buffer.data(), buffer.size(), src, size);
      if (ZSTD_isError(n) || n != uncompressed)
        throw Ros2BagError(path_ + ": zstd chunk: " +
                           (ZSTD_isError(n) ? ZSTD_getErrorName(n) : "wrong size"));
    } else if (compression == "lz4") {
      decompressLz4(src, size, buffer);
    } else {
      throw Ros2BagError(path_ + ": chunk compression '" + compression +
                         "' is not supported (none, zstd, lz4)");
    }
    return buffer;
  }

  void decompressLz4(const uint8_t* src, size_t size, std::vector<uint8_t>& out) const {
    LZ4F_dctx* ctx = nullptr;
    if (LZ4F_isError(LZ4F_createDecompressionContext(&ctx, LZ4F_VERSION)))
      throw Ros2BagError("lz4: cannot create a context");
    size_t in_pos = 0, out_pos = 0;
    size_t rc = 1;
    while (rc != 0 && in_pos < size) {
      size_t in_n = size - in_pos, out_n = out.size() - out_pos;
      rc = LZ4F_decompress(ctx, out.data() + out_pos, &out_n, src + in_pos, &in_n, nullptr);
      if (LZ4F_isError(rc)) {
        LZ4F_freeDecompressionContext(ctx);
        throw Ros2BagError(path_ + ": lz4 chunk: " + LZ4F_getErrorName(rc));
      }
      in_pos += in_n;
      out_pos += out_n;
      if (in_n == 0 && out_n == 0) break;
    }
    LZ4F_freeDecompressionContext(ctx);
    if (out_pos != out.size()) throw Ros2BagError(path_ + ": lz4 chunk: wrong size");
  }

  std::string path_;
  std::map<uint16_t, std::string> schemas_;
  std::map<uint16_t, Channel> channels_;
  std::map<uint16_t, uint64_t> counts_;
};

}  // namespace

std::unique_ptr<Ros2BagReader::Storage> openMcap(const std::string& path) {
  return std::make_unique<McapFile>(path);
}

}  // namespace stlio::io
