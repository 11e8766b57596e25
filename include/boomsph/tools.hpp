#pragma once
// Further subcommands (paper, bench, ...), kept apart from main.cpp so each can grow alone.
namespace CLI {
class App;
}
namespace boomsph {
void add_tool_subcommands(CLI::App& app, int& threads);
int run_tool_subcommands(CLI::App& app, int threads);
}  // namespace boomsph
