// rosbag2's sqlite3 storage (.db3): tables topics(id, name, type, serialization_format, ...) and
// messages(id, topic_id, timestamp, data), read with the sqlite3 C library, read-only.
#include <sqlite3.h>

#include <map>
#include <set>

#include "ros2_storage.hpp"

namespace stlio::io {
namespace {

class Statement {
 public:
  Statement(sqlite3* db, const std::string& sql, const std::string& where) : where_(where) {
    if (sqlite3_prepare_v2(db, sql.c_str(), -1, &stmt_, nullptr) != SQLITE_OK)
      throw Ros2BagError(where + ": " + sqlite3_errmsg(db) + " (is it a rosbag2 .db3 file?)");
  }
  ~Statement() { sqlite3_finalize(stmt_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  bool step() {
    const int rc = sqlite3_step(stmt_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    throw Ros2BagError(where_ + ": " + sqlite3_errstr(rc));
  }
  int64_t integer(int col) { return sqlite3_column_int64(stmt_, col); }
  std::string text(int col) {
    const unsigned char* t = sqlite3_column_text(stmt_, col);
    return t ? reinterpret_cast<const char*>(t) : "";
  }
  const uint8_t* blob(int col, size_t& size) {
    const void* p = sqlite3_column_blob(stmt_, col);
    size = static_cast<size_t>(sqlite3_column_bytes(stmt_, col));
    return static_cast<const uint8_t*>(p);
  }

 private:
  sqlite3_stmt* stmt_ = nullptr;
  std::string where_;
};

class Db3File : public Ros2BagReader::Storage {
 public:
  explicit Db3File(const std::string& path) : path_(path) {
    if (sqlite3_open_v2(path.c_str(), &db_, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
      const std::string why = db_ ? sqlite3_errmsg(db_) : "out of memory";
      sqlite3_close(db_);
      throw Ros2BagError("cannot open '" + path + "': " + why);
    }
    try {
      Statement t(db_, "SELECT id, name, type, serialization_format FROM topics", path_);
      while (t.step()) {
        Ros2Topic topic;
        topic.name = t.text(1);
        topic.type = t.text(2);
        topic.serialization_format = t.text(3);
        topics_[t.integer(0)] = topic;
      }
      Statement c(db_, "SELECT topic_id, COUNT(*) FROM messages GROUP BY topic_id", path_);
      while (c.step()) {
        auto it = topics_.find(c.integer(0));
        if (it != topics_.end()) it->second.message_count = static_cast<uint64_t>(c.integer(1));
      }
    } catch (...) {
      sqlite3_close(db_);
      throw;
    }
  }
  ~Db3File() override { sqlite3_close(db_); }

  std::vector<Ros2Topic> topics() const override {
    std::vector<Ros2Topic> out;
    for (const auto& [id, t] : topics_) out.push_back(t);
    return out;
  }

  void read(const std::vector<std::string>& topics,
            const std::function<void(const Ros2Message&)>& fn) const override {
    const std::set<std::string> wanted(topics.begin(), topics.end());
    Statement m(db_, "SELECT topic_id, timestamp, data FROM messages ORDER BY timestamp, id",
                path_);
    while (m.step()) {
      auto t = topics_.find(m.integer(0));
      if (t == topics_.end())
        throw Ros2BagError(path_ + ": message of unknown topic id " + std::to_string(m.integer(0)));
      if (!wanted.empty() && wanted.count(t->second.name) == 0) continue;
      size_t size = 0;
      const uint8_t* data = m.blob(2, size);
      fn(Ros2Message{t->second.name, t->second.type, m.integer(1), data, size});
    }
  }

 private:
  std::string path_;
  sqlite3* db_ = nullptr;
  std::map<int64_t, Ros2Topic> topics_;
};

}  // namespace

std::unique_ptr<Ros2BagReader::Storage> openDb3(const std::string& path) {
  return std::make_unique<Db3File>(path);
}

}  // namespace stlio::io
