// Label metrics read from bags written with stlio_io's BagWriter.
#include <catch2/catch.hpp>

#include "eval_test_files.hpp"
#include "stlio/eval/label_files.hpp"
#include "stlio/io/bag.hpp"

using stlio::eval::test::LabelledPoint;

namespace {

constexpr int64_t kT0 = 1700000000LL * 1000000000LL;
constexpr int64_t kScan = 100000000;  // 100 ms

// Scan k: GT labels gt[i], output labels out[i], points at x = i.
struct ScanSpec {
  std::vector<uint8_t> gt;
  std::vector<uint8_t> out;
  std::vector<uint16_t> ids;
};

void writeBags(const std::string& out_bag, const std::string& gt_bag,
               const std::vector<ScanSpec>& scans, size_t drop_points_in_scan = 99) {
  stlio::io::BagWriter out(out_bag);
  stlio::io::BagWriter gt(gt_bag);
  for (size_t k = 0; k < scans.size(); ++k) {
    const int64_t stamp = kT0 + static_cast<int64_t>(k) * kScan;
    std::vector<LabelledPoint> gt_pts;
    std::vector<LabelledPoint> out_pts;
    for (size_t i = 0; i < scans[k].gt.size(); ++i) {
      const float x = static_cast<float>(i);
      gt_pts.push_back(
          {x, 1.f, 2.f, scans[k].gt[i], scans[k].ids.empty() ? uint16_t{0} : scans[k].ids[i]});
      out_pts.push_back({x, 1.f, 2.f, scans[k].out[i], 0});
    }
    if (k == drop_points_in_scan) out_pts.pop_back();
    // The receive time differs from the header stamp: matching must use the header.
    gt.write("/gt/labels", stamp + 5000000, stlio::eval::test::gtLabelCloud(stamp, gt_pts));
    out.write("/stlio/labels", stamp + 70000000,
              stlio::eval::test::outputLabelCloud(stamp, out_pts));
  }
}

}  // namespace

TEST_CASE("label bags give exact SA, DA, HA with FILTERED excluded") {
  const auto dir = stlio::eval::test::freshDir("label_files_exact");
  const std::string out_bag = (dir / "outputs.bag").string();
  const std::string gt_bag = (dir / "gt_labels.bag").string();
  // Scan 0: 6 static (outputs S S S U D F) and 2 no-return (F, S); scan 1: 4 dynamic of object 1
  // (D D U S) and 2 static (S D).
  //   static evaluated: 5 + 2 = 7, kept (not DYNAMIC) 4 + 1 = 5      -> SA = 5/7
  //   dynamic evaluated: 4, caught 2                                  -> DA = 1/2
  //   excluded: output F on a static point + both GT no-returns = 3 of 14 points
  writeBags(out_bag, gt_bag,
            {{{0, 0, 0, 0, 0, 0, 3, 3}, {0, 0, 0, 2, 1, 3, 3, 0}, {}},
             {{1, 1, 1, 1, 0, 0}, {1, 1, 2, 0, 0, 1}, {1, 1, 1, 1, 0, 0}}});
  const auto r = stlio::eval::evaluateLabelFiles(out_bag, gt_bag);
  CHECK(r.gt_scans == 2);
  CHECK(r.output_scans == 2);
  CHECK(r.gt_only_scans == 0);
  CHECK(r.output_only_scans == 0);
  CHECK(r.xyz_mismatch_points == 0);
  CHECK(r.object_ids);
  const auto& m = r.labels;
  CHECK(m.scans == 2);
  CHECK(m.points == 14);
  CHECK(m.excluded == 3);
  CHECK(m.evaluated == 11);
  CHECK(m.gt_static == 7);
  CHECK(m.static_kept == 5);
  CHECK(m.gt_dynamic == 4);
  CHECK(m.dynamic_caught == 2);
  CHECK(m.sa == Approx(5.0 / 7.0));
  CHECK(m.da == Approx(0.5));
  CHECK(m.ha == Approx(2.0 * (5.0 / 7.0) * 0.5 / (5.0 / 7.0 + 0.5)));
  CHECK(m.unreliable == 2);
  CHECK(m.excluded_share == Approx(3.0 / 14.0));
  REQUIRE(m.objects.count(1) == 1);
  CHECK(m.objects.at(1).points == 4);
  CHECK(m.objects.at(1).caught == 2);
}

TEST_CASE("a point-count mismatch is an error naming the scan") {
  const auto dir = stlio::eval::test::freshDir("label_files_count");
  const std::string out_bag = (dir / "outputs.bag").string();
  const std::string gt_bag = (dir / "gt_labels.bag").string();
  writeBags(out_bag, gt_bag, {{{0, 0, 1}, {0, 0, 1}, {}}, {{0, 0, 1}, {0, 0, 1}, {}}}, 1);
  CHECK_THROWS_WITH(stlio::eval::evaluateLabelFiles(out_bag, gt_bag),
                    Catch::Contains("stamp 1700000000.100000000 s") &&
                        Catch::Contains("2 points in the output but 3 in the ground truth"));
}

TEST_CASE("scans without a common stamp and missing topics are clear errors") {
  const auto dir = stlio::eval::test::freshDir("label_files_nomatch");
  const std::string out_bag = (dir / "outputs.bag").string();
  const std::string gt_bag = (dir / "gt_labels.bag").string();
  {
    stlio::io::BagWriter out(out_bag);
    stlio::io::BagWriter gt(gt_bag);
    gt.write("/gt/labels", kT0, stlio::eval::test::gtLabelCloud(kT0, {{0, 0, 0, 0, 0}}));
    out.write("/stlio/labels", kT0,
              stlio::eval::test::outputLabelCloud(kT0 + 1, {{0, 0, 0, 0, 0}}));  // 1 ns off
  }
  CHECK_THROWS_WITH(stlio::eval::evaluateLabelFiles(out_bag, gt_bag),
                    Catch::Contains("1700000000.000000001") && Catch::Contains("no scan of"));
  // Swapped files: the GT bag has no /stlio/labels.
  CHECK_THROWS_WITH(stlio::eval::evaluateLabelFiles(gt_bag, gt_bag),
                    Catch::Contains("has no topic /stlio/labels") &&
                        Catch::Contains("/gt/labels (sensor_msgs/PointCloud2)"));
}

TEST_CASE("an unusable label cloud is an error naming the bag, the scan and the fields") {
  const auto dir = stlio::eval::test::freshDir("label_files_fields");
  const std::string out_bag = (dir / "outputs.bag").string();
  const std::string gt_bag = (dir / "gt_labels.bag").string();
  // Writes `gt` as the only ground-truth scan (the ground truth is read first) and returns the
  // evaluator's message.
  const auto messageFor = [&](const stlio::io::PointCloud2Message& gt) {
    {
      stlio::io::BagWriter out(out_bag);
      stlio::io::BagWriter gt_writer(gt_bag);
      gt_writer.write("/gt/labels", kT0, gt);
      out.write("/stlio/labels", kT0, stlio::eval::test::outputLabelCloud(kT0, {{0, 0, 0, 0, 0}}));
    }
    try {
      stlio::eval::evaluateLabelFiles(out_bag, gt_bag);
    } catch (const stlio::eval::LabelError& e) {
      return std::string(e.what());
    }
    FAIL("expected a LabelError");
    return std::string();
  };
  const std::string scan = "stamp 1700000000.000000000 s of " + gt_bag;
  stlio::io::PointCloud2Message cloud = stlio::eval::test::gtLabelCloud(kT0, {{0, 0, 0, 0, 0}});

  SECTION("no label field") {
    cloud.fields[3].name = "class";
    CHECK_THAT(messageFor(cloud),
               Catch::Contains(scan) && Catch::Contains("no field `label`") &&
                   Catch::Contains("x:float32@0 y:float32@4 z:float32@8 class:uint8@12"));
  }
  SECTION("a float label field") {
    cloud.fields[3].datatype = static_cast<uint8_t>(stlio::io::PointFieldType::kFloat32);
    cloud.fields[4].offset = 16;  // after the now 4-byte label
    cloud.point_step = 18;
    cloud.row_step = 18;
    cloud.data.resize(18);
    CHECK_THAT(messageFor(cloud), Catch::Contains(scan) &&
                                      Catch::Contains("field `label` must be an integer type") &&
                                      Catch::Contains("label:float32@12"));
  }
  SECTION("a layout io::CloudLayout refuses") {
    cloud.data.resize(10);
    CHECK_THAT(messageFor(cloud), Catch::Contains(scan) && Catch::Contains("label:uint8@12") &&
                                      Catch::Contains("data size 10 bytes") &&
                                      Catch::Contains("(truncated cloud)"));
  }
}
