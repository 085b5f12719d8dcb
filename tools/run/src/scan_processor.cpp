#include "stlio/run/scan_processor.hpp"

#include <stdexcept>
#include <utility>

namespace stlio::run {

ScanProcessor::ScanProcessor(const LioConfig& config, Source source, std::optional<PoseTrack> poses)
    : source_(source), track_(std::move(poses)) {
  if (source == Source::kGivenPoses && !track_)
    throw std::invalid_argument("ScanProcessor: given poses without a track");
  if (source == Source::kEstimator)
    lio_ = std::make_unique<Lio>(config);
  else
    posed_ = std::make_unique<PosedMapping>(config);
}

void ScanProcessor::addImu(const ImuSample& sample) {
  if (lio_) lio_->addImu(sample);
}

void ScanProcessor::addScan(Scan scan) {
  if (source_ == Source::kEstimator)
    lio_->addScan(std::move(scan));
  else if (source_ == Source::kGivenPoses)
    ready_.push_back(posed_->process(scan, *track_));
  else
    throw std::logic_error("ScanProcessor: a frame source takes addFrame()");
}

void ScanProcessor::addFrame(const Scan& scan, const Eigen::Isometry3d& world_T_body) {
  if (source_ != Source::kFramePoses)
    throw std::logic_error("ScanProcessor: addFrame() needs a frame source");
  ready_.push_back(posed_->process(scan, PoseTrack({{scan.end_time, world_T_body}})));
}

std::vector<ScanResult> ScanProcessor::takeReady() {
  if (lio_)
    while (lio_->ready()) ready_.push_back(lio_->processNext());
  return std::exchange(ready_, {});
}

std::vector<ScanResult> ScanProcessor::flush() {
  std::vector<ScanResult> out = takeReady();
  if (lio_)
    for (ScanResult& r : lio_->flush()) out.push_back(std::move(r));
  return out;
}

const StaticMap& ScanProcessor::staticMap() const {
  return lio_ ? lio_->staticMap() : posed_->staticMap();
}

LioMemory ScanProcessor::memory() const { return lio_ ? lio_->memory() : posed_->memory(); }

}  // namespace stlio::run
