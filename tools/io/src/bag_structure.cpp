#include "bag_structure.hpp"

#include <bzlib.h>
#include <roslz4/lz4s.h>

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <optional>
#include <set>
#include <vector>

#include "stlio/io/bag.hpp"

namespace stlio::io {
namespace {

// rosbag reads the version line with sscanf("#ROS%s V%d.%d"), so "#ROSBAG V2.0" is not the only
// first line it takes as version 2.0: the records start after whatever line it accepts.
constexpr size_t kMaxVersionLine = 4096;
constexpr uint8_t kChunkOp = 0x05;
constexpr uint8_t kIndexDataOp = 0x04;
constexpr uint32_t kIndexEntrySize = 12;  // sec, nsec, offset into the chunk
// A record header holds a few fields; a connection's holds its message definition, some kB.
constexpr uint32_t kMaxHeader = 16u << 20;
// rosbag writes chunks of about 768 kB; a larger size field is corruption (it would allocate it).
constexpr uint32_t kMaxChunk = 1u << 30;

uint32_t le32(const uint8_t* p) {
  return static_cast<uint32_t>(p[0]) | static_cast<uint32_t>(p[1]) << 8 |
         static_cast<uint32_t>(p[2]) << 16 | static_cast<uint32_t>(p[3]) << 24;
}

struct Fields {
  uint8_t op = 0;
  bool has_op = false;
  std::string compression;
  std::optional<uint32_t> size, count;  // a chunk's uncompressed size; an index's entry count
  // Where rosbag seeks to: the file header's index, a chunk info's chunk.
  std::optional<uint64_t> index_pos, chunk_pos;
};

uint64_t le64(const uint8_t* p) { return le32(p) | static_cast<uint64_t>(le32(p + 4)) << 32; }

// The fields of one record header; throws on a field running past the header. `where()` names
// the record: built only for an error, as a bag has millions of records.
template <class Where>
Fields parseFields(const uint8_t* h, uint32_t size, const Where& where) {
  Fields f;
  uint32_t pos = 0;
  while (pos < size) {
    if (size - pos < 4) throw BagError(where() + ": a header field's length is cut off");
    const uint32_t len = le32(h + pos);
    pos += 4;
    if (len > size - pos)
      throw BagError(where() + ": a header field of " + std::to_string(len) +
                     " bytes runs past its header (" + std::to_string(size - pos) + " left)");
    const auto* field = reinterpret_cast<const char*>(h + pos);
    const void* eq = std::memchr(field, '=', len);
    if (!eq) throw BagError(where() + ": a header field without '='");
    const size_t name_len = static_cast<const char*>(eq) - field;
    const std::string name(field, name_len);
    if (name == "op" && len - name_len - 1 == 1) {
      f.op = h[pos + name_len + 1];
      f.has_op = true;
    } else if (name == "compression") {
      f.compression.assign(field + name_len + 1, len - name_len - 1);
    } else if ((name == "size" || name == "count") && len - name_len - 1 == 4) {
      (name == "size" ? f.size : f.count) = le32(h + pos + name_len + 1);
    } else if ((name == "index_pos" || name == "chunk_pos") && len - name_len - 1 == 8) {
      (name == "index_pos" ? f.index_pos : f.chunk_pos) = le64(h + pos + name_len + 1);
    }
    pos += len;
  }
  return f;
}

// Records framed in `data` (an uncompressed chunk's inside); their start offsets into `starts`.
template <class Where>
void checkRecords(const uint8_t* data, uint64_t size, const Where& where,
                  std::set<uint64_t>& starts) {
  uint64_t pos = 0;
  while (pos < size) {
    starts.insert(pos);
    const uint64_t start = pos;
    const auto at = [&] { return where() + ", chunk byte " + std::to_string(start); };
    if (size - pos < 4) throw BagError(at() + ": a record is cut off");
    const uint32_t header = le32(data + pos);
    if (header > size - pos - 4) throw BagError(at() + ": a record header runs past the chunk");
    parseFields(data + pos + 4, header, at);
    pos += 4 + header;
    if (size - pos < 4) throw BagError(at() + ": a record's data length is cut off");
    const uint32_t len = le32(data + pos);
    if (len > size - pos - 4) throw BagError(at() + ": a record's data runs past the chunk");
    pos += 4 + static_cast<uint64_t>(len);
  }
}

// A compressed chunk's inside, decompressed as rosbag does (libbz2, roslz4) into its stated
// size; false for a compression this check does not know (rosbag reports it).
template <typename Where>
bool decompressChunk(const std::string& compression, std::vector<uint8_t>& data, uint32_t size,
                     const Where& where, std::vector<uint8_t>& out) {
  if (size > kMaxChunk)
    throw BagError(where() + ": a chunk of " + std::to_string(size) + " bytes is implausibly large");
  out.resize(size);
  unsigned int out_size = size;
  int status = 0;
  if (compression == "bz2") {
    status = BZ2_bzBuffToBuffDecompress(reinterpret_cast<char*>(out.data()), &out_size,
                                        reinterpret_cast<char*>(data.data()),
                                        static_cast<unsigned int>(data.size()), 0, 0);
    if (status != BZ_OK) throw BagError(where() + ": a bz2 chunk does not decompress");
  } else if (compression == "lz4") {
    status = roslz4_buffToBuffDecompress(reinterpret_cast<char*>(data.data()),
                                         static_cast<unsigned int>(data.size()),
                                         reinterpret_cast<char*>(out.data()), &out_size);
    if (status != ROSLZ4_OK) throw BagError(where() + ": an lz4 chunk does not decompress");
  } else {
    return false;
  }
  if (out_size != size)
    throw BagError(where() + ": a chunk decompresses to " + std::to_string(out_size) +
                   " bytes, its header says " + std::to_string(size));
  return true;
}

}  // namespace


void checkBagFraming(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return;  // rosbag names the cause
  in.seekg(0, std::ios::end);
  const auto file_size = static_cast<uint64_t>(in.tellg());
  in.seekg(0);
  std::string line;
  if (!std::getline(in, line) || in.eof() || line.size() > kMaxVersionLine) return;
  std::vector<char> name(line.size() + 1);
  int major = 0, minor = 0;
  if (std::sscanf(line.c_str(), "#ROS%s V%d.%d", name.data(), &major, &minor) != 3 ||
      major * 100 + minor != 200)
    return;  // not a version 2.0 bag: rosbag's own error (or its 1.2 reader)
  uint64_t pos = line.size() + 1;
  std::vector<uint8_t> buf;
  // The chunk that index data records refer to (they follow it): rosbag reads a message at an
  // index entry's offset into the chunk without checking it.
  std::optional<uint32_t> chunk_size;
  std::set<uint64_t> chunk_starts;  // record offsets inside the chunk, when known
  bool chunk_known = false;         // its records are checked (none, bz2, lz4)
  std::string chunk_compression;
  std::vector<uint8_t> inside;  // a compressed chunk, decompressed
  std::set<uint64_t> record_starts, chunk_records, seek_targets, chunk_targets;
  while (pos < file_size) {
    record_starts.insert(pos);
    const uint64_t start = pos;
    const auto where = [&] { return "bag '" + path + "', byte " + std::to_string(start); };
    uint8_t len4[4];
    if (file_size - pos < 4 || !in.read(reinterpret_cast<char*>(len4), 4))
      throw BagError(where() + ": a record is cut off");
    const uint32_t header = le32(len4);
    if (header > kMaxHeader || header > file_size - pos - 4)
      throw BagError(where() + ": a record header of " + std::to_string(header) +
                     " bytes runs past the file or is implausibly large");
    buf.resize(header);
    if (!in.read(reinterpret_cast<char*>(buf.data()), header))
      throw BagError(where() + ": cannot read a record header");
    const Fields f = parseFields(buf.data(), header, where);
    if (f.index_pos) seek_targets.insert(*f.index_pos);
    if (f.chunk_pos) chunk_targets.insert(*f.chunk_pos);
    if (f.has_op && f.op == kChunkOp) chunk_records.insert(pos);
    pos += 4 + header;
    if (file_size - pos < 4 || !in.read(reinterpret_cast<char*>(len4), 4))
      throw BagError(where() + ": a record's data length is cut off");
    const uint32_t len = le32(len4);
    pos += 4;
    if (len > file_size - pos)
      throw BagError(where() + ": a record's data of " + std::to_string(len) +
                     " bytes runs past the file");
    if (f.has_op && f.op == kChunkOp) {
      if (!f.size) throw BagError(where() + ": a chunk without its size");
      chunk_size = f.size;
      chunk_starts.clear();
      chunk_compression = f.compression;
      chunk_known = false;
    }
    if (f.has_op && (f.op == kIndexDataOp || f.op == kChunkOp)) {
      buf.resize(len);
      if (!in.read(reinterpret_cast<char*>(buf.data()), len))
        throw BagError(where() + ": cannot read a record's data");
      if (f.op == kChunkOp && chunk_compression == "none") {
        if (len != *chunk_size)
          throw BagError(where() + ": an uncompressed chunk's size disagrees");
        checkRecords(buf.data(), len, where, chunk_starts);
        chunk_known = true;
      } else if (f.op == kChunkOp) {
        chunk_known = decompressChunk(chunk_compression, buf, *chunk_size, where, inside);
        if (chunk_known) checkRecords(inside.data(), *chunk_size, where, chunk_starts);
      } else {
        if (!f.count || static_cast<uint64_t>(*f.count) * kIndexEntrySize != len)
          throw BagError(where() + ": an index's entry count disagrees with its length");
        for (uint32_t k = 0; k < *f.count; ++k) {
          const uint32_t offset = le32(buf.data() + k * kIndexEntrySize + 8);
          if (!chunk_size || offset >= *chunk_size ||
              (chunk_known && chunk_starts.count(offset) == 0))
            throw BagError(where() + ": an index entry points to chunk offset " +
                           std::to_string(offset) + ", where no record starts");
        }
      }
    } else {
      in.seekg(static_cast<std::streamoff>(pos + len));
    }
    pos += len;
  }
  // rosbag seeks to these and parses what it finds there as a record header.
  for (uint64_t target : seek_targets) {
    if (target != file_size && record_starts.count(target) == 0)
      throw BagError("bag '" + path + "': the index position " + std::to_string(target) +
                     " is not the start of a record");
  }
  for (uint64_t target : chunk_targets) {
    if (chunk_records.count(target) == 0)
      throw BagError("bag '" + path + "': a chunk position " + std::to_string(target) +
                     " is not the start of a chunk");
  }
}

}  // namespace stlio::io
