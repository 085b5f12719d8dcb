#include <catch2/catch.hpp>

#include <string>

#include "stlio/yaml/strict_map.hpp"

using stlio::yaml::StrictMap;
using stlio::yaml::YamlError;

namespace {

StrictMap mapOf(const std::string& text, const std::string& path = "f.yaml") {
  return StrictMap(YAML::Load(text), path);
}

// The message of the YamlError that fn throws; fails the test when it throws none.
template <class Fn>
std::string errorOf(Fn fn) {
  try {
    fn();
  } catch (const YamlError& e) {
    return e.what();
  }
  FAIL("no YamlError");
  return "";
}

}  // namespace

TEST_CASE("an unread key is an error naming its path and the keys read there") {
  StrictMap m = mapOf("sensor: {rate: 10, rnage: 5}");
  StrictMap s = m.child("sensor");
  CHECK(s.get<double>("rate", 0) == 10);
  s.get<double>("range", 1);
  CHECK(errorOf([&] { s.finish(); }) ==
        "f.yaml.sensor.rnage: unknown key (known here: range, rate)");
  CHECK_NOTHROW(m.finish());  // `sensor` itself was read

  StrictMap top = mapOf("mapp: 1", "");  // the top level of a document has no path prefix
  CHECK(errorOf([&] { top.finish(); }) == "mapp: unknown key (known here: )");
  CHECK_THAT(errorOf([] { mapOf("[1, 2]", ""); }), Catch::Contains("top level: expected a map"));
  CHECK_THAT(errorOf([] { mapOf("x: {a: [1]}").child("x").child("a"); }),
             Catch::Contains("f.yaml.x.a: expected a map of keys"));
}

TEST_CASE("range checks name the key, the bound and the value") {
  StrictMap m = mapOf("a: -1\nb: 0\nc: -0.5\nd: .inf\ne: 7\nf: 0");
  CHECK_THAT(errorOf([&] { m.positive("a", 1); }),
             Catch::Contains("f.yaml.a: must be > 0 (got -1)"));
  CHECK_THAT(errorOf([&] { m.positive("b", 1); }),
             Catch::Contains("f.yaml.b: must be > 0 (got 0)"));
  CHECK(m.nonNegative("b", 1) == 0);
  CHECK_THAT(errorOf([&] { m.nonNegative("c", 1); }),
             Catch::Contains("f.yaml.c: must be >= 0 (got -0.5)"));
  CHECK_THAT(errorOf([&] { m.positive("d", 1); }), Catch::Contains("f.yaml.d: must be finite"));
  CHECK_THAT(errorOf([&] { m.nonNegative("d", 1); }), Catch::Contains("f.yaml.d: must be finite"));
  CHECK(m.integer("e", 0, 1, 7) == 7);
  CHECK_THAT(errorOf([&] { m.integer("e", 0, 1, 6); }),
             Catch::Contains("f.yaml.e: must be an integer in [1, 6] (got 7)"));
  CHECK_THAT(errorOf([&] { m.integer("f", 3, 1, 6); }), Catch::Contains("(got 0)"));
  CHECK(m.positive("absent", 2.5) == 2.5);  // the fallback is checked like a value would be
  CHECK_THAT(errorOf([&] { m.positive("absent", 0); }),
             Catch::Contains("f.yaml.absent: must be > 0"));
}

TEST_CASE("a value of the wrong type is an error quoting it") {
  StrictMap m = mapOf("voxel: abc\nlist: [1, 2]\niters: 2.5");
  CHECK_THAT(errorOf([&] { m.get<double>("voxel", 1); }),
             Catch::Contains("f.yaml.voxel: cannot read 'abc' as the expected type"));
  CHECK_THAT(errorOf([&] { m.positive("voxel", 1); }),
             Catch::Contains("cannot read 'abc' as the expected type"));
  CHECK_THAT(errorOf([&] { m.integer("iters", 1, 0, 9); }),
             Catch::Contains("f.yaml.iters: cannot read '2.5'"));
  CHECK_THAT(errorOf([&] { m.text("list", ""); }),
             Catch::Contains("f.yaml.list: expected a string"));
  CHECK(m.text("voxel", "") == "abc");
}

TEST_CASE("a null value counts as absent, yet as a known key") {
  StrictMap m = mapOf("a:\nb: ~\nc:\nd:\ne: ~\nf:\ng: ~\nh:\nsub:");
  CHECK_FALSE(m.has("a"));
  CHECK(m.get<double>("a", 3.0) == 3.0);
  CHECK(m.text("b", "x") == "x");
  CHECK(m.positive("c", 2.0) == 2.0);
  CHECK(m.integer("d", 4, 0, 9) == 4);
  CHECK(m.numbers("e", 3).empty());
  CHECK(m.vec3("f", Eigen::Vector3d(1, 2, 3)) == Eigen::Vector3d(1, 2, 3));
  CHECK(m.points2("g").empty());
  int calls = 0;
  m.forEach("h", [&](StrictMap&) { ++calls; });
  CHECK(calls == 0);
  StrictMap sub = m.child("sub");
  CHECK(sub.get<int>("x", 5) == 5);
  CHECK_NOTHROW(sub.finish());
  CHECK_NOTHROW(m.finish());  // has() and every reader marked its key, null or not
}

TEST_CASE("fixed-size lists reject the wrong number of elements") {
  StrictMap m = mapOf(
      "p: [1, 2, 3]\nq: [1, 2]\npts: [[0, 0], [1, 2, 3]]\nt: [1, 2]\nn: [1, .nan, 3]\nok: [4, 5]");
  CHECK_THAT(errorOf([&] { m.vec2("p", {}); }), Catch::Contains("f.yaml.p: expected [x, y]"));
  CHECK_THAT(errorOf([&] { m.vec3("q", {}); }), Catch::Contains("f.yaml.q: expected [x, y, z]"));
  CHECK_THAT(errorOf([&] { m.points2("pts"); }),
             Catch::Contains("f.yaml.pts: every point must be [x, y]"));
  CHECK_THAT(errorOf([&] { m.numbers("t", 3); }),
             Catch::Contains("f.yaml.t: expected a list of 3 numbers (got 2)"));
  CHECK_THAT(errorOf([&] { m.numbers("n", 3); }),
             Catch::Contains("f.yaml.n: every number must be finite"));
  CHECK(m.vec2("ok", {}) == Eigen::Vector2d(4, 5));
  CHECK(m.numbers("ok", 2) == std::vector<double>{4, 5});
  CHECK(m.vec2("absent", Eigen::Vector2d(7, 8)) == Eigen::Vector2d(7, 8));
}

TEST_CASE("forEach visits every map of a list and names each item in errors") {
  StrictMap m = mapOf("boxes: [{size: 1}, {size: 2}, {size: 3, colour: red}]\nnot_list: 4");
  double sum = 0;
  const std::string unknown =
      errorOf([&] { m.forEach("boxes", [&](StrictMap& b) { sum += b.positive("size", 1); }); });
  CHECK(sum == 6);  // the third item is read before it is finished
  CHECK(unknown == "f.yaml.boxes[2].colour: unknown key (known here: size)");

  StrictMap bad = mapOf("boxes: [{size: 1}, {size: -2}]");
  CHECK_THAT(errorOf([&] { bad.forEach("boxes", [](StrictMap& b) { b.positive("size", 1); }); }),
             Catch::Contains("f.yaml.boxes[1].size: must be > 0"));
  std::string where;
  bad.forEach("boxes", [&](StrictMap& b) {
    where = b.where("size");
    b.raw("size");
  });
  CHECK(where == "f.yaml.boxes[1].size");
  CHECK_THAT(errorOf([&] { m.forEach("not_list", [](StrictMap&) {}); }),
             Catch::Contains("f.yaml.not_list: expected a list"));
  CHECK_THAT(errorOf([] { mapOf("l: [3]").forEach("l", [](StrictMap&) {}); }),
             Catch::Contains("f.yaml.l[0]: expected a map of keys"));
}

TEST_CASE("a key that is not a plain name is an error, not a crash") {
  // Found by fuzz_run_config: a complex key (`? {a: 1}`) threw yaml-cpp's own conversion error.
  StrictMap m = mapOf("preprocess:\n  ? {min_range: 1.0}\n  : 2\n");
  StrictMap p = m.child("preprocess");
  CHECK(errorOf([&] { p.finish(); }) ==
        "f.yaml.preprocess: a key at line 2, column 5 is not a plain name");  // at its {
}
