// pcdist-upsample — the LibTorch half of `pcdist upsample` (train, run, export, eval, bench; and
// baseline, so that its help lists every subcommand). `pcdist upsample ...` runs it in its own place with
// the same arguments (main.cpp), so argv[1] is "upsample"; run by hand, `pcdist-upsample train ...` works
// too. Exit codes as every pcdist command (app.hpp).

#include <string_view>
#include <vector>

#include "app.hpp"
#include "commands.hpp"

int main(int argc, char** argv) {
  static char upsample[] = "upsample";
  std::vector<char*> args(argv, argv + argc);
  const bool from_pcdist = argc >= 2 && std::string_view(argv[1]) == upsample;
  if (!from_pcdist && argc >= 1) args.insert(args.begin() + 1, upsample);  // run by hand
  args.push_back(nullptr);
  auto app = pcdist::cli::make_root_app();
  pcdist::cli::add_upsample_command(*app);
  pcdist::cli::add_upsample_baseline_command(*app);
  return pcdist::cli::run_app(*app, static_cast<int>(args.size()) - 1, args.data());
}
