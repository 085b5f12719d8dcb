// DBSCAN.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdint>
#include <random>
#include <stdexcept>
#include <vector>

#include "stlio/core/dbscan.hpp"

#include "static_mapping_test_helpers.hpp"

using namespace stlio;
using namespace stlio::static_mapping_test;
using Eigen::Vector3d;

namespace {

// n points within `spread` of `centre` (a compact blob).
std::vector<Vector3d> blob(const Vector3d& centre, int n, double spread, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-spread, spread);
  std::vector<Vector3d> out;
  for (int i = 0; i < n; ++i) out.push_back(centre + Vector3d(u(rng), u(rng), u(rng)));
  return out;
}

// DBSCAN by brute force with the documented numbering: clusters are the connected components of
// core points, numbered by their first core point in the input; a border point joins the
// lowest-numbered cluster with a core point within eps (the first cluster to reach it, since
// clusters grow whole one after the other).
std::vector<int32_t> referenceDbscan(const std::vector<Vector3d>& p, double eps, int min_points) {
  const size_t n = p.size();
  const auto finite = [&](size_t i) { return p[i].allFinite(); };
  const auto near = [&](size_t i, size_t j) { return (p[i] - p[j]).squaredNorm() <= eps * eps; };
  std::vector<bool> core(n, false);
  for (size_t i = 0; i < n; ++i) {
    if (!finite(i)) continue;
    int count = 0;
    for (size_t j = 0; j < n; ++j) count += finite(j) && near(i, j);
    core[i] = count >= min_points;
  }
  std::vector<int32_t> id(n, -1);
  int32_t next = 0;
  for (size_t s = 0; s < n; ++s) {
    if (!core[s] || id[s] >= 0) continue;
    std::vector<size_t> stack{s};
    id[s] = next;
    while (!stack.empty()) {
      const size_t i = stack.back();
      stack.pop_back();
      for (size_t j = 0; j < n; ++j)
        if (core[j] && id[j] < 0 && near(i, j)) {
          id[j] = next;
          stack.push_back(j);
        }
    }
    ++next;
  }
  std::vector<int32_t> out(id);
  for (size_t i = 0; i < n; ++i) {
    if (core[i] || !finite(i)) continue;
    for (size_t j = 0; j < n; ++j)
      if (core[j] && near(i, j) && (out[i] < 0 || id[j] < out[i])) out[i] = id[j];
  }
  return out;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// DBSCAN

TEST_CASE("dbscan: two separated blobs are two clusters and a far point is noise") {
  std::mt19937 rng(7);
  std::vector<Vector3d> a = blob(Vector3d(0, 0, 0), 30, 0.3, rng);
  std::vector<Vector3d> b = blob(Vector3d(10, 0, 0), 30, 0.3, rng);
  std::vector<Vector3d> pts = a;
  pts.insert(pts.end(), b.begin(), b.end());
  pts.push_back(Vector3d(50, 50, 50));
  const Clustering c = dbscan(pts, DbscanConfig{1.0, 3});
  REQUIRE(c.cluster.size() == pts.size());
  CHECK(c.count == 2);
  for (size_t i = 0; i < 30; ++i) CHECK(c.cluster[i] == 0);
  for (size_t i = 30; i < 60; ++i) CHECK(c.cluster[i] == 1);
  CHECK(c.cluster[60] == -1);
}

TEST_CASE("dbscan: clusters are numbered in the order of their first core point") {
  std::mt19937 rng(8);
  const std::vector<Vector3d> a = blob(Vector3d(0, 0, 0), 20, 0.3, rng);
  const std::vector<Vector3d> b = blob(Vector3d(-8, 3, 1), 20, 0.3, rng);
  // A lone point first: it is noise and must not take number 0. Then b's points, then a's,
  // interleaved with a's first core point after b's first.
  std::vector<Vector3d> pts{Vector3d(100, 0, 0)};
  for (int i = 0; i < 20; ++i) {
    pts.push_back(b[i]);
    pts.push_back(a[i]);
  }
  const Clustering c = dbscan(pts, DbscanConfig{1.0, 3});
  CHECK(c.count == 2);
  CHECK(c.cluster[0] == -1);
  for (size_t i = 1; i < pts.size(); i += 2) CHECK(c.cluster[i] == 0);  // b
  for (size_t i = 2; i < pts.size(); i += 2) CHECK(c.cluster[i] == 1);  // a
  const Clustering again = dbscan(pts, DbscanConfig{1.0, 3});
  CHECK(again.cluster == c.cluster);
}

TEST_CASE(
    "dbscan: a border point joins the first cluster that reaches it and does not merge them") {
  // min_points 4: the point at x = 0 has itself, -0.9 and 0.9 within eps 1: not core, so the two
  // groups stay apart, and it belongs to whichever comes first in the input.
  const std::vector<Vector3d> left{{-1.3, 0, 0}, {-1.2, 0, 0}, {-1.1, 0, 0}, {-0.9, 0, 0}};
  const std::vector<Vector3d> right{{0.9, 0, 0}, {1.1, 0, 0}, {1.2, 0, 0}, {1.3, 0, 0}};
  const Vector3d border(0, 0, 0);
  SECTION("left first, border point first of all") {
    std::vector<Vector3d> pts{border};
    pts.insert(pts.end(), left.begin(), left.end());
    pts.insert(pts.end(), right.begin(), right.end());
    const Clustering c = dbscan(pts, DbscanConfig{1.0, 4});
    CHECK(c.count == 2);
    CHECK(c.cluster[0] == 0);
    for (size_t i = 1; i <= 4; ++i) CHECK(c.cluster[i] == 0);
    for (size_t i = 5; i <= 8; ++i) CHECK(c.cluster[i] == 1);
  }
  SECTION("right first, border point last") {
    std::vector<Vector3d> pts(right);
    pts.insert(pts.end(), left.begin(), left.end());
    pts.push_back(border);
    const Clustering c = dbscan(pts, DbscanConfig{1.0, 4});
    CHECK(c.count == 2);
    for (size_t i = 0; i < 4; ++i) CHECK(c.cluster[i] == 0);
    for (size_t i = 4; i < 8; ++i) CHECK(c.cluster[i] == 1);
    CHECK(c.cluster[8] == 0);
  }
}

TEST_CASE("dbscan: non-finite points are noise and do not disturb the others") {
  std::mt19937 rng(9);
  std::vector<Vector3d> pts = blob(Vector3d(1, 1, 1), 10, 0.2, rng);
  pts.insert(pts.begin() + 3, Vector3d(kNaN, 1, 1));
  pts.insert(pts.begin() + 6, Vector3d(1, kInf, 1));
  pts.push_back(Vector3d(-kInf, -kInf, -kInf));
  const Clustering c = dbscan(pts, DbscanConfig{1.0, 3});  // the blob's diagonal is 0.7
  CHECK(c.count == 1);
  for (size_t i = 0; i < pts.size(); ++i) CHECK(c.cluster[i] == (pts[i].allFinite() ? 0 : -1));
  const Clustering only_bad = dbscan({Vector3d(kNaN, kNaN, kNaN), Vector3d(kNaN, 0, 0)}, {1.0, 1});
  CHECK(only_bad.count == 0);
  CHECK(only_bad.cluster == std::vector<int32_t>{-1, -1});
}

TEST_CASE("dbscan: matches a brute-force DBSCAN on clumpy random points, across cell borders") {
  std::mt19937 rng(10);
  std::uniform_real_distribution<double> centre(-6.0, 6.0);
  std::uniform_int_distribution<int> size(1, 12);
  for (int trial = 0; trial < 5; ++trial) {
    std::vector<Vector3d> pts;
    for (int b = 0; b < 40; ++b) {
      const std::vector<Vector3d> more =
          blob(Vector3d(centre(rng), centre(rng), centre(rng) * 0.2), size(rng), 0.6, rng);
      pts.insert(pts.end(), more.begin(), more.end());
    }
    std::shuffle(pts.begin(), pts.end(), rng);
    for (const DbscanConfig config :
         {DbscanConfig{0.5, 4}, DbscanConfig{0.8, 3}, DbscanConfig{0.3, 1}}) {
      const std::vector<int32_t> expected = referenceDbscan(pts, config.eps, config.min_points);
      const Clustering c = dbscan(pts, config);
      CHECK(c.cluster == expected);
      CHECK(c.count == 1 + *std::max_element(expected.begin(), expected.end()));
    }
  }
}

TEST_CASE("dbscan: rejects a non-positive eps or min_points") {
  const std::vector<Vector3d> pts{Vector3d::Zero()};
  CHECK_THROWS_AS(dbscan(pts, DbscanConfig{0.0, 3}), std::invalid_argument);
  CHECK_THROWS_AS(dbscan(pts, DbscanConfig{-1.0, 3}), std::invalid_argument);
  CHECK_THROWS_AS(dbscan(pts, DbscanConfig{kNaN, 3}), std::invalid_argument);
  CHECK_THROWS_AS(dbscan(pts, DbscanConfig{1.0, 0}), std::invalid_argument);
  CHECK_THROWS_AS(dbscan(pts, DbscanConfig{1.0, -2}), std::invalid_argument);
  CHECK_NOTHROW(dbscan({}, DbscanConfig{1.0, 1}));
}
