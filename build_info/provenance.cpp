#include "pcdist/provenance.hpp"

#include <string>
#include <vector>

#include <omp.h>

#include "pcdist/build_info.hpp"

namespace pcdist {
namespace {

std::vector<std::string>& command_line() {
  static std::vector<std::string> args;
  return args;
}

}  // namespace

void record_command_line(int argc, const char* const* argv) {
  command_line().assign(argv, argv + argc);
}

nlohmann::json provenance(std::optional<std::uint64_t> seed) {
  return {{"revision", build_info::revision()},
          {"compiler", build_info::compiler()},
          {"build_type", build_info::build_type()},
          {"march", build_info::march()},
          {"cxx_flags", build_info::cxx_flags()},
          {"threads", omp_get_max_threads()},
          {"seed", seed ? nlohmann::json(*seed) : nlohmann::json(nullptr)},
          {"command", command_line()}};
}

}  // namespace pcdist
