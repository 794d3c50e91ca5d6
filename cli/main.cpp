// pcdist — one command over the suite: `pcdist <subcommand> ...`, `pcdist --help`; exit codes in app.hpp.
// This executable links no LibTorch. `pcdist upsample` (but `upsample baseline`, which is Torch-free and
// served here) is the LibTorch half, a separate executable installed beside this one (kUpsampleExecutable,
// upsample_main.cpp): it is run in this process's place with the same arguments, so its flags, help,
// output and exit codes are those of `pcdist upsample`. A build without LibTorch has no such executable:
// its `upsample` holds only `baseline`, and the learned subcommands exit 2 saying so.

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <optional>
#include <string_view>
#include <system_error>

#include <fmt/format.h>

#include "app.hpp"
#include "commands.hpp"
#include "usage_error.hpp"

namespace {

constexpr const char* kUpsampleExecutable = "pcdist-upsample";

/// kUpsampleExecutable in this executable's own folder, when it is there and executable.
std::optional<std::filesystem::path> upsample_executable() {
  std::error_code ec;
  const auto self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) return std::nullopt;
  const auto sibling = self.parent_path() / kUpsampleExecutable;
  if (::access(sibling.c_str(), X_OK) != 0) return std::nullopt;
  return sibling;
}

bool is_learned_subcommand(std::string_view word) {
  const auto& names = pcdist::cli::kLearnedUpsampleSubcommands;
  return std::find(names.begin(), names.end(), word) != names.end();
}

}  // namespace

int main(int argc, char** argv) {
  const bool upsample = argc >= 2 && std::string_view(argv[1]) == "upsample";
  const bool baseline = upsample && argc >= 3 && std::string_view(argv[2]) == "baseline";
  const auto learned = upsample_executable();
  if (upsample && !baseline && learned) {
    ::execv(learned->c_str(), argv);  // returns only on failure
    fmt::print(stderr, "pcdist upsample: internal error: cannot run {}: {}\n", learned->string(), std::strerror(errno));
    return pcdist::cli::kExitInternalError;
  }
  if (upsample && argc >= 3 && is_learned_subcommand(argv[2])) {
    fmt::print(stderr, "pcdist upsample: `upsample {}` needs LibTorch: this pcdist was built without LibTorch (no {} "
               "beside it); `upsample baseline` is available\n", argv[2], kUpsampleExecutable);
    return pcdist::cli::kExitBadInput;
  }

  auto app = pcdist::cli::make_root_app();
  pcdist::cli::add_distance_command(*app);
  pcdist::cli::add_metrics_command(*app);
  pcdist::cli::add_info_command(*app);
  pcdist::cli::add_decimate_command(*app);
  pcdist::cli::add_convert_command(*app);
  pcdist::cli::add_patches_command(*app);
  pcdist::cli::add_partition_command(*app);
  pcdist::cli::add_simulate_command(*app);
  pcdist::cli::add_render_command(*app);
  pcdist::cli::add_scanstats_command(*app);
  pcdist::cli::add_sensitivity_command(*app);
  // `upsample baseline` runs here; the rest of `upsample` in kUpsampleExecutable, which `--help` lists
  app->add_subcommand("upsample", learned ? pcdist::cli::kUpsampleDescription
                                          : "Non-learned ring upsampling (built without LibTorch: only `baseline`)")
      ->require_subcommand(1);
  pcdist::cli::add_upsample_baseline_command(*app);
  pcdist::cli::add_evaluate_command(*app);
  pcdist::cli::add_calibrate_command(*app);
  pcdist::cli::add_merge_command(*app);
  pcdist::cli::add_version_command(*app);
  return pcdist::cli::run_app(*app, argc, argv);
}
