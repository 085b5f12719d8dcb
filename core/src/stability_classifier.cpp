#include "stlio/core/stability_classifier.hpp"

#include "scan_consensus.hpp"
#include "scan_surfaces.hpp"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <limits>
#include <stdexcept>
#include <utility>

namespace stlio {

StabilityClassifier::StabilityClassifier(const StabilityConfig& config)
    : config_(config), coarse_normal_(config.normal) {
  coarse_normal_.min_frames = config.coarse_min_frames;
  // With one earlier frame the time spread is a single step: a moving surface's fit then keeps
  // a residual of the order of that spread, so the time-residual gate would refuse every fast
  // object. The coarse level is only asked where the fine one is empty (coarse_max_fine_frames),
  // i.e. where no static structure was seen near the point.
  coarse_normal_.max_time_residual_share = std::numeric_limits<double>::infinity();
  consensus_ = std::make_unique<ScanConsensus>();
  surfaces_ = std::make_unique<ScanSurfaces>();
  if (config.neighbours < 1) throw std::invalid_argument("StabilityClassifier: neighbours < 1");
  if (!(config.search_radius > 0.0) || !(config.normal.max_distance > 0.0))
    throw std::invalid_argument("StabilityClassifier: search radii must be positive");
}

StabilityClassifier::~StabilityClassifier() = default;
StabilityClassifier::StabilityClassifier(StabilityClassifier&&) noexcept = default;
StabilityClassifier& StabilityClassifier::operator=(StabilityClassifier&&) noexcept = default;

void StabilityClassifier::reset(std::vector<Eigen::Vector3d> body_points,
                                const std::vector<double>& times) {
  if (body_points.size() != times.size())
    throw std::invalid_argument("StabilityClassifier: points and times differ in size");
  body_ = std::move(body_points);
  // Only what is read before a point's first fetch is reset: the rest of a cache (the moments
  // are 200 bytes a point) is overwritten by that fetch, so it need not be cleared every scan.
  cache_.resize(body_.size());
  for (size_t i = 0; i < times.size(); ++i) {
    PointCache& c = cache_[i];
    c.fetched = c.coarse = false;
    c.level = 0;
    c.surface_known = false;
    c.moments.query_time = times[i];
  }
  raw_.assign(body_.size(), Stability::kUnreliable);
  stability_ = raw_;
  if (config_.consensus_cell > 0) consensus_->build(body_, config_.consensus_cell);
  surfaces_built_ = false;
  d_abs_.assign(body_.size(), 0.f);
  searches_.assign(body_.size(), 0);
  fits_.assign(body_.size(), 0);
}

template <class Fetch, class Recheck>
void StabilityClassifier::classifyPoint(size_t i, const Eigen::Vector3d& world, const Fetch& fetch,
                                        const Recheck& recheck) {
  PointCache& c = cache_[i];
  if (c.fetched &&
      (world - c.last_query).squaredNorm() < config_.reuse_distance * config_.reuse_distance)
    return;  // a sub-millimetre move cannot change the answer in any way that matters
  if (fetch(c, world) && searches_[i] < UINT16_MAX) ++searches_[i];
  c.fetched = true;
  c.last_query = world;
  const SpatioTemporalNormalConfig& nc = c.coarse ? coarse_normal_ : config_.normal;
  SpatioTemporalNormal n = normalWithQuery(c.moments, world, nc);
  if (n.reliable && n.d_abs > config_.threshold) {
    if (const std::optional<NeighbourhoodMoments> recent = recheck(i, c, world)) {
      const SpatioTemporalNormal r = normalWithQuery(*recent, world, nc);
      if (r.reliable && r.d_abs <= config_.threshold) n = r;
    }
  }
  if (fits_[i] < UINT16_MAX) ++fits_[i];
  d_abs_[i] = static_cast<float>(n.d_abs);
  raw_[i] = !n.reliable                   ? Stability::kUnreliable
            : n.d_abs > config_.threshold ? Stability::kUnstable
                                          : Stability::kStable;
}

template <class Fetch, class Recheck>
void StabilityClassifier::classifyAll(const Eigen::Isometry3d& world_T_body, const Fetch& fetch,
                                      const Recheck& recheck) {
  tbb::parallel_for(tbb::blocked_range<size_t>(0, body_.size(), 128),
                    [&](const tbb::blocked_range<size_t>& range) {
                      for (size_t i = range.begin(); i < range.end(); ++i)
                        classifyPoint(i, world_T_body * body_[i], fetch, recheck);
                    });
  if (config_.consensus_cell > 0)
    consensus_->apply(raw_, config_.consensus_share, config_.consensus_min_points, stability_);
  else
    stability_ = raw_;
}

void StabilityClassifier::classify(const TemporalWindowMap& window,
                                   const Eigen::Isometry3d& world_T_body) {
  if (window.frameCount() == 0) {  // nothing to compare with: all unreliable, no work
    std::fill(raw_.begin(), raw_.end(), Stability::kUnreliable);
    stability_ = raw_;
    return;
  }
  tbb::enumerable_thread_specific<std::vector<Neighbour>> scratch;
  const double refetch2 = config_.refetch_distance * config_.refetch_distance;
  const double small = std::min(config_.search_radius, config_.normal.max_distance);
  const auto k = static_cast<size_t>(config_.neighbours);
  classifyAll(
      world_T_body,
      [&](PointCache& c, const Eigen::Vector3d& world) {
        if (c.fetched && (world - c.moments.origin).squaredNorm() <= refetch2) return false;
        std::vector<Neighbour>& nb = scratch.local();
        window.radiusNeighbours(world, small, k, nb);
        // Fewer than k inside the small ball: the k nearest may lie farther out, up to the gate.
        if (nb.size() < k && small < config_.normal.max_distance)
          window.radiusNeighbours(world, config_.normal.max_distance, k, nb);
        c.moments = gatherMoments(world, c.moments.query_time, nb, config_.normal);
        return true;
      },
      [](size_t, PointCache&, const Eigen::Vector3d&) {
        return std::optional<NeighbourhoodMoments>{};
      });
}

void StabilityClassifier::classify(const std::vector<const TemporalMomentGrid*>& levels,
                                   const Eigen::Isometry3d& world_T_body) {
  if (levels.empty() || levels.size() > kMaxLevels)
    throw std::invalid_argument("StabilityClassifier: 1 to 4 grid levels");
  if (levels.front()->frameCount() == 0) {
    std::fill(raw_.begin(), raw_.end(), Stability::kUnreliable);
    stability_ = raw_;
    return;
  }
  const SpatioTemporalNormalConfig& fine = config_.normal;
  if (config_.surface_tolerance > 0 && !surfaces_built_) {
    surfaces_->build(body_, levels.front()->config().cell_size);
    surfaces_built_ = true;
  }
  const Eigen::Matrix3d world_R_body = world_T_body.rotation();
  classifyAll(
      world_T_body,
      [&](PointCache& c, const Eigen::Vector3d& world) {
        std::array<GridCell, kMaxLevels> cells{};
        for (size_t l = 0; l < levels.size(); ++l) {
          const std::optional<GridCell> cell = levels[l]->cellOf(world);
          if (!cell) {  // non-finite or beyond the grid: no neighbourhood, so unreliable
            NeighbourhoodMoments none;
            none.query_time = c.moments.query_time;
            c.moments = none;
            c.cells = {};
            return true;
          }
          cells[l] = *cell;
        }
        if (c.fetched && cells == c.cells) return false;  // same blocks: only the query moved
        c.cells = cells;
        const double t = c.moments.query_time;
        for (size_t l = 0; l < levels.size(); ++l) {
          c.moments = levels[l]->moments(world, t, fine.time_scale);
          c.coarse = levels.size() > 1 && l + 1 == levels.size();
          c.level = static_cast<uint8_t>(l);
          const int min_frames = c.coarse ? config_.coarse_min_frames : fine.min_frames;
          if (c.moments.neighbours >= fine.min_neighbours && c.moments.frames >= min_frames) break;
          // The coarsest level only for space without history in the finer one (newly occupied:
          // what a fast object leaves); partial support stays unreliable, as the coarse cube would
          // mix the surface with whatever passed near it.
          if (l + 2 == levels.size() && c.moments.frames > config_.coarse_max_fine_frames) break;
        }
        return true;
      },
      [&](size_t i, PointCache& c,
          const Eigen::Vector3d& world) -> std::optional<NeighbourhoodMoments> {
        if (c.coarse) return std::nullopt;
        const double t = c.moments.query_time;
        if (config_.surface_tolerance > 0) {
          if (!c.surface_known) {
            c.surface = surfaces_->normalAt(body_[i], config_.surface_min_points,
                                            config_.surface_max_flatness);
            c.surface_known = true;
          }
          if (!c.surface) return std::nullopt;
          return levels[c.level]->momentsOnSurface(
              world, t, fine.time_scale, world_R_body * *c.surface, config_.surface_tolerance);
        }
        if (!(config_.recent_seconds > 0)) return std::nullopt;
        return levels[c.level]->moments(world, t, fine.time_scale, t - config_.recent_seconds);
      });
}

StabilityCounts StabilityClassifier::counts() const {
  StabilityCounts c;
  for (Stability s : stability_) {
    c.stable += s == Stability::kStable;
    c.unstable += s == Stability::kUnstable;
    c.unreliable += s == Stability::kUnreliable;
  }
  for (size_t i = 0; i < body_.size(); ++i) {
    c.searches += searches_[i];
    c.fits += fits_[i];
  }
  return c;
}

}  // namespace stlio
