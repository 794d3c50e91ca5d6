#include "pcdist/perturb/perturbation.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

#include "pcdist/perturb/dropout.hpp"
#include "pcdist/perturb/jitter.hpp"
#include "pcdist/perturb/outliers.hpp"
#include "pcdist/perturb/range_noise.hpp"
#include "pcdist/perturb/ring_dropout.hpp"
#include "pcdist/perturb/rotation.hpp"
#include "pcdist/perturb/scaling.hpp"
#include "pcdist/perturb/translation.hpp"

namespace pcdist::perturb {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

}  // namespace

const std::vector<PerturbationInfo>& perturbations() {
  static const std::vector<PerturbationInfo> table = {
      {"jitter", "sigma [m]", 0.1, kInf, false, kInf, false, "N(0, level^2) on every coordinate"},
      {"rotation", "angle [deg]", 360.0, kInf, false, 180.0, false,
       "rotation by level degrees about the vertical axis through the patch centroid"},
      {"rotation_origin", "angle [deg]", 360.0, kInf, false, 180.0, false,
       "rotation by level degrees about the vertical axis through the sensor origin"},
      {"translation", "distance [m]", 1.0, kInf, false, kInf, false,
       "shift by level metres in a direction uniform on the sphere (one per seed)"},
      {"scaling", "relative change", 0.5, kInf, false, kInf, false, "scaling about the centroid by 1 + level"},
      {"dropout", "fraction of points", 0.9, 1.0, false, kInf, false,
       "remove that fraction of points, refill with jittered survivor copies"},
      {"outliers", "fraction of points", 0.5, 1.0, true, kInf, false,
       "replace that fraction of points by uniform points in the bounding box"},
      {"ring_dropout", "fraction of rings", 0.75, 1.0, false, kInf, true,
       "remove that fraction of the rings (random), refill with jittered survivor copies"},
      {"range_noise", "sigma [m]", 0.1, kInf, false, kInf, false, "N(0, level^2) on each point's range from the sensor"},
  };
  return table;
}

const PerturbationInfo& perturbation_info(std::string_view name) {
  std::vector<std::string> names;
  for (const auto& info : perturbations()) {
    if (info.name == name) return info;
    names.push_back(info.name);
  }
  throw std::invalid_argument(fmt::format("unknown perturbation '{}' (known: {})", name, fmt::join(names, ", ")));
}

Cloud apply_perturbation(std::string_view name, const Cloud& cloud, double level, std::uint64_t seed,
                         const std::vector<int>& rings) {
  const PerturbationInfo& info = perturbation_info(name);
  const bool below_limit = info.level_limit_inclusive ? level <= info.level_limit : level < info.level_limit;
  if (!(std::isfinite(level) && level >= 0.0 && below_limit)) {
    throw std::invalid_argument(fmt::format("perturbation {}: level {} out of range (0 <= level {} {})", name, level,
                                            info.level_limit_inclusive ? "<=" : "<", info.level_limit));
  }
  if (name == "jitter") return jitter(cloud, {.sigma = level, .seed = seed});
  if (name == "rotation") return rotate(cloud, {.degrees = level, .pivot = Pivot::centroid});
  if (name == "rotation_origin") return rotate(cloud, {.degrees = level, .pivot = Pivot::origin});
  if (name == "translation") return translate(cloud, {.distance = level, .seed = seed});
  if (name == "scaling") return scale(cloud, {.factor = 1.0 + level});
  if (name == "dropout") return dropout(cloud, {.rate = level, .seed = seed});
  if (name == "outliers") return inject_outliers(cloud, {.fraction = level, .seed = seed});
  if (name == "ring_dropout") {
    if (rings.size() != static_cast<std::size_t>(cloud.rows())) {
      throw std::invalid_argument(
          fmt::format("perturbation ring_dropout needs one ring id per point ({} ids for {} points)", rings.size(),
                      cloud.rows()));
    }
    return ring_dropout(cloud, rings, {.fraction = level, .seed = seed});
  }
  if (name == "range_noise") return range_noise(cloud, {.sigma = level, .seed = seed});
  throw std::logic_error("apply_perturbation: registered but not dispatched: " + std::string(name));
}

}  // namespace pcdist::perturb
