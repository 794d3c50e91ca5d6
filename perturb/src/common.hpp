#pragma once
// Helpers shared by the perturbation sources (not installed).

#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "pcdist/cloud.hpp"
#include "pcdist/perturb/random.hpp"
#include "pcdist/perturb/resampling.hpp"

namespace pcdist::perturb::detail {

/// Throws std::invalid_argument "<function>: <what>" unless the condition holds.
void require(bool condition, std::string_view function, std::string_view what);
/// metrics::require_valid_cloud with the perturbation's name.
void require_cloud(const Cloud& cloud, std::string_view function);

Eigen::Vector3d centroid(const Cloud& cloud);
/// (min corner, max corner)
std::pair<Eigen::Vector3d, Eigen::Vector3d> bounding_box(const Cloud& cloud);

/// The first `count` entries of a seeded partial Fisher-Yates shuffle of 0..size-1.
std::vector<Eigen::Index> choose_without_replacement(Eigen::Index size, Eigen::Index count, Rng& rng);

/// The refill rule of resampling.hpp: rows flagged in `removed` are replaced by jittered copies of
/// uniformly chosen unflagged rows. Needs at least one survivor.
Cloud refill(const Cloud& cloud, const std::vector<std::uint8_t>& removed, double relative_jitter, Rng& rng,
             ResampleReport* report);

}  // namespace pcdist::perturb::detail
