// pcdist — one command over the suite. Subcommands are registered in their own files.
#include <cstdio>

int main() {
  std::puts("pcdist: subcommands arrive with the metrics issue");
  return 0;
}
