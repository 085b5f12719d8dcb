#pragma once
// Everything one stlio-eval run found, and its two renderings: a table for people and one line of
// JSON for scripts.
#include <optional>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "stlio/eval/label_files.hpp"
#include "stlio/eval/map_metrics.hpp"
#include "stlio/eval/trajectory_metrics.hpp"

namespace stlio::eval {

enum class SectionStatus { kSkipped, kOk, kError };

struct Section {
  SectionStatus status = SectionStatus::kSkipped;
  std::string message;                                      // why skipped, or the error
  std::vector<std::pair<std::string, std::string>> inputs;  // role -> path
};

struct EvaluationReport {
  Section trajectory_section;
  std::optional<TrajectoryMetrics> trajectory;
  Section labels_section;
  std::optional<LabelFileMetrics> labels;
  Section map_section;
  std::optional<MapMetrics> map;
  std::vector<std::string> warnings;  // in the JSON; stlio-eval prints them on stderr
};

// One line, no newline. NaN figures are null; per-pose arrays are left out.
std::string toJsonLine(const EvaluationReport& report);
void printTable(std::ostream& out, const EvaluationReport& report);

}  // namespace stlio::eval
