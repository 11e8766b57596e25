#include "boomsph/tools.hpp"

#include <CLI/CLI.hpp>

namespace boomsph {
void add_tool_subcommands(CLI::App&, int&) {}
int run_tool_subcommands(CLI::App&, int) { return 2; }
}  // namespace boomsph
