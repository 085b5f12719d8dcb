#include "stlio/eval/label_files.hpp"

#include <Eigen/Core>
#include <cmath>
#include <cstdio>
#include <optional>
#include <unordered_map>
#include <vector>

#include "stlio/io/bag.hpp"
#include "stlio/io/cloud_layout.hpp"

namespace stlio::eval {
namespace {

std::string stampText(int64_t ns) {
  char buf[48];
  const int64_t sec = ns / 1000000000;
  const int64_t frac = ns % 1000000000;
  std::snprintf(buf, sizeof buf, "%s%lld.%09lld", ns < 0 ? "-" : "",
                static_cast<long long>(std::llabs(sec)), static_cast<long long>(std::llabs(frac)));
  return buf;
}

std::string scanName(const std::string& file, int64_t stamp_ns) {
  return "stamp " + stampText(stamp_ns) + " s of " + file;
}

// The labels (and ids, xyz) of one ground-truth scan, compact: the GT bag is held in memory.
struct GtScan {
  std::vector<uint8_t> labels;
  std::vector<uint16_t> object_ids;
  std::vector<Eigen::Vector3f> xyz;
};

// The evaluator reads clouds through io's CloudLayout, as the decoder does. Its errors are
// rethrown naming the scan (bag and header stamp) and the fields found: a DecodeError alone would
// not say which of a bag's thousands of scans is bad.
std::string withFields(const std::string& name, const io::PointCloud2Message& cloud) {
  return name + " (fields: " + io::describeFields(cloud) + ")";
}

io::CloudLayout layoutOf(const io::PointCloud2Message& cloud, const std::string& name) {
  try {
    return io::CloudLayout(cloud);
  } catch (const io::DecodeError& e) {
    throw LabelError(withFields(name, cloud) + ": " + e.what());
  }
}

// Labels and object ids are integers by contract: a float field means a wrong cloud.
io::FieldAccess integerField(const io::CloudLayout& layout, const io::PointCloud2Message& cloud,
                             const std::string& field, const std::string& name) {
  const std::optional<io::FieldAccess> access = layout.field(field);
  if (!access) throw LabelError(withFields(name, cloud) + " has no field `" + field + "`");
  if (!access->isInteger()) {
    throw LabelError(name + ": field `" + field +
                     "` must be an integer type (fields: " + io::describeFields(cloud) + ")");
  }
  return *access;
}

std::vector<Eigen::Vector3f> readXyz(const io::CloudLayout& layout) {
  // CloudLayout guarantees x, y and z.
  const io::FieldAccess x = *layout.field("x");
  const io::FieldAccess y = *layout.field("y");
  const io::FieldAccess z = *layout.field("z");
  std::vector<Eigen::Vector3f> out(layout.pointCount());
  for (size_t i = 0; i < out.size(); ++i) {
    const uint8_t* p = layout.point(i);
    out[i] = Eigen::Vector3f(x.asFloat(p), y.asFloat(p), z.asFloat(p));
  }
  return out;
}

std::vector<uint8_t> readLabels(const io::CloudLayout& layout, const io::PointCloud2Message& cloud,
                                const std::string& name) {
  const io::FieldAccess field = integerField(layout, cloud, "label", name);
  std::vector<uint8_t> out(layout.pointCount());
  for (size_t i = 0; i < out.size(); ++i) {
    const int64_t v = field.asInt64(layout.point(i));
    if (v < 0 || v > 255) {
      throw LabelError(name + ", point " + std::to_string(i) + ": label " + std::to_string(v));
    }
    out[i] = static_cast<uint8_t>(v);
  }
  return out;
}

// Optional: empty when the cloud has no object_id field.
std::vector<uint16_t> readObjectIds(const io::CloudLayout& layout,
                                    const io::PointCloud2Message& cloud, const std::string& name) {
  if (!layout.has("object_id")) return {};
  const io::FieldAccess field = integerField(layout, cloud, "object_id", name);
  std::vector<uint16_t> out(layout.pointCount());
  for (size_t i = 0; i < out.size(); ++i) {
    const int64_t v = field.asInt64(layout.point(i));
    out[i] = v < 0 || v > 65535 ? 0 : static_cast<uint16_t>(v);
  }
  return out;
}

void requireTopic(const io::BagReader& bag, const std::string& file, const std::string& topic) {
  std::string found;
  for (const io::BagTopic& t : bag.topics()) {
    if (t.name == topic) return;
    found += (found.empty() ? "" : ", ") + t.name + " (" + t.datatype + ")";
  }
  throw LabelError(file + " has no topic " + topic +
                   "; topics: " + (found.empty() ? "none" : found));
}

bool sameXyz(const Eigen::Vector3f& a, const Eigen::Vector3f& b, double tolerance) {
  for (int k = 0; k < 3; ++k) {
    const bool fa = std::isfinite(a[k]);
    const bool fb = std::isfinite(b[k]);
    if (fa != fb) return false;
    if (fa && std::abs(static_cast<double>(a[k]) - b[k]) > tolerance) return false;
  }
  return true;
}

struct StampRange {
  int64_t first = 0;
  int64_t last = 0;
  size_t count = 0;
  void add(int64_t s) {
    first = count == 0 ? s : std::min(first, s);
    last = count == 0 ? s : std::max(last, s);
    ++count;
  }
  std::string text() const {
    return count == 0 ? "no scans"
                      : std::to_string(count) + " scans, stamps " + stampText(first) + " .. " +
                            stampText(last) + " s";
  }
};

}  // namespace

LabelFileMetrics evaluateLabelFiles(const std::string& output_bag, const std::string& gt_bag,
                                    const LabelFileOptions& options) {
  LabelFileMetrics result;
  std::unordered_map<int64_t, GtScan> gt_scans;
  StampRange gt_range;
  {
    const io::BagReader bag(gt_bag);
    requireTopic(bag, gt_bag, options.gt_topic);
    io::BagHandlers handlers;
    handlers.cloud = [&](const std::string&, int64_t, const io::PointCloud2Message& cloud) {
      const std::string name = scanName(gt_bag, cloud.header.stamp_ns);
      const io::CloudLayout layout = layoutOf(cloud, name);
      GtScan scan{readLabels(layout, cloud, name), readObjectIds(layout, cloud, name),
                  readXyz(layout)};
      result.object_ids = result.object_ids || !scan.object_ids.empty();
      if (!gt_scans.emplace(cloud.header.stamp_ns, std::move(scan)).second) {
        throw LabelError(name + ": two ground-truth scans with this stamp");
      }
      gt_range.add(cloud.header.stamp_ns);
    };
    bag.read({options.gt_topic}, handlers);
  }
  result.gt_scans = gt_scans.size();

  LabelAccumulator acc;
  StampRange out_range;
  std::unordered_map<int64_t, bool> seen;
  {
    const io::BagReader bag(output_bag);
    requireTopic(bag, output_bag, options.output_topic);
    io::BagHandlers handlers;
    handlers.cloud = [&](const std::string&, int64_t, const io::PointCloud2Message& cloud) {
      const int64_t stamp = cloud.header.stamp_ns;
      const std::string name = scanName(output_bag, stamp);
      out_range.add(stamp);
      if (!seen.emplace(stamp, true).second) {
        throw LabelError(name + ": two output scans with this stamp");
      }
      const auto it = gt_scans.find(stamp);
      if (it == gt_scans.end()) {
        ++result.output_only_scans;
        return;
      }
      const io::CloudLayout layout = layoutOf(cloud, name);
      const std::vector<uint8_t> labels = readLabels(layout, cloud, name);
      const GtScan& gt = it->second;
      if (labels.size() != gt.labels.size()) {
        throw LabelError(name + ": " + std::to_string(labels.size()) +
                         " points in the output but " + std::to_string(gt.labels.size()) +
                         " in the ground truth " + gt_bag);
      }
      acc.addScan(name, gt.labels, labels, gt.object_ids);
      const std::vector<Eigen::Vector3f> xyz = readXyz(layout);
      for (size_t i = 0; i < xyz.size(); ++i) {
        result.xyz_mismatch_points += sameXyz(xyz[i], gt.xyz[i], options.xyz_tolerance) ? 0 : 1;
      }
      gt_scans.erase(it);
    };
    bag.read({options.output_topic}, handlers);
  }
  result.output_scans = out_range.count;
  result.gt_only_scans = gt_scans.size();
  result.labels = acc.result();
  if (result.labels.scans == 0) {
    throw LabelError("no scan of " + output_bag + " " + options.output_topic + " (" +
                     out_range.text() + ") has the header stamp of a scan of " + gt_bag + " " +
                     options.gt_topic + " (" + gt_range.text() + ")");
  }
  return result;
}

}  // namespace stlio::eval
