// TUM trajectories. std::from_chars / std::to_chars: locale-independent and round-trip exact.
#include "stlio/io/tum.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>

namespace stlio::io {
namespace {

bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == ','; }

// Splits a line into numbers; returns false (with the offending token) when one is not a number.
bool parseNumbers(const std::string& line, std::vector<double>& values, std::string& bad) {
  const char* p = line.data();
  const char* end = p + line.size();
  while (true) {
    while (p < end && isSpace(*p)) ++p;
    if (p >= end) return true;
    const char* token_end = p;
    while (token_end < end && !isSpace(*token_end)) ++token_end;
    double value = 0.0;
    // from_chars rejects a leading '+', which some writers emit.
    const char* start = (*p == '+') ? p + 1 : p;
    const auto result = std::from_chars(start, token_end, value);
    if (result.ec != std::errc() || result.ptr != token_end) {
      bad.assign(p, token_end);
      return false;
    }
    values.push_back(value);
    p = token_end;
  }
}

void appendNumber(std::string& out, double value, std::chars_format format) {
  char buffer[128];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value, format);
  out.append(buffer, result.ptr);
}

}  // namespace

std::vector<StampedPose> readTum(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open TUM trajectory '" + path + "'");
  std::vector<StampedPose> poses;
  std::string line;
  for (size_t number = 1; std::getline(in, line); ++number) {
    const size_t first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    std::vector<double> v;
    std::string bad;
    const std::string where = path + ":" + std::to_string(number) + ": ";
    if (!parseNumbers(line, v, bad)) {
      throw std::runtime_error(where + "'" + bad +
                               "' is not a number (expected `t x y z qx qy qz qw`)");
    }
    if (v.size() != 8) {
      throw std::runtime_error(where + "expected 8 numbers `t x y z qx qy qz qw`, found " +
                               std::to_string(v.size()));
    }
    for (double value : v) {
      if (!std::isfinite(value)) throw std::runtime_error(where + "non-finite number in pose");
    }
    StampedPose pose;
    pose.time = v[0];
    pose.position = {v[1], v[2], v[3]};
    pose.orientation = Eigen::Quaterniond(v[7], v[4], v[5], v[6]);
    poses.push_back(pose);
  }
  if (in.bad()) throw std::runtime_error("error while reading TUM trajectory '" + path + "'");
  return poses;
}

void writeTum(const std::string& path, const std::vector<StampedPose>& poses) {
  TumWriter out(path);
  for (const StampedPose& pose : poses) out.append(pose);
  out.close();
}

TumWriter::TumWriter(const std::string& path)
    : path_(path), out_(path, std::ios::binary | std::ios::trunc) {
  if (!out_) throw std::runtime_error("cannot create TUM trajectory '" + path + "'");
}

void TumWriter::append(const StampedPose& pose) {
  if (!out_.is_open()) throw std::runtime_error("TUM trajectory '" + path_ + "' is closed");
  // Shortest representation that parses back to the same double; time in fixed notation so
  // that plain readers (and eyes) see seconds.
  line_.clear();
  appendNumber(line_, pose.time, std::chars_format::fixed);
  const Eigen::Quaterniond& q = pose.orientation;
  for (double value :
       {pose.position.x(), pose.position.y(), pose.position.z(), q.x(), q.y(), q.z(), q.w()}) {
    line_ += ' ';
    appendNumber(line_, value, std::chars_format::general);
  }
  line_ += '\n';
  out_.write(line_.data(), static_cast<std::streamsize>(line_.size()));
  if (!out_) throw std::runtime_error("error while writing TUM trajectory '" + path_ + "'");
}

void TumWriter::flush() {
  out_.flush();
  if (!out_) throw std::runtime_error("error while writing TUM trajectory '" + path_ + "'");
}

void TumWriter::close() {
  if (!out_.is_open()) return;
  out_.close();
  if (!out_) throw std::runtime_error("error while writing TUM trajectory '" + path_ + "'");
}

}  // namespace stlio::io
