#pragma once
// Further subcommands (paper, bench, ...), kept apart from main.cpp so each can grow alone.
namespace CLI {
class App;
}
namespace boomsph {
void add_tool_subcommands(CLI::App& app, int& threads);
int run_tool_subcommands(CLI::App& app, int threads);
// `boomsph sweep` and `boomsph critical` (app/sweep.cpp)
void add_sweep_subcommands(CLI::App& app, int& threads);
/// The exit status when one of them was given, else -1.
int run_sweep_subcommands(int threads);
}  // namespace boomsph
