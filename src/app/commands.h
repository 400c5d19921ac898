// src/app/commands.h — the glint executable's subcommands. Each adds itself to the CLI11
// app and runs when selected; errors are thrown as glint::Error and reported by main().
#pragma once

#include <CLI/CLI.hpp>

namespace glint::app {

void add_normalmap_command(CLI::App& app);  // cmd_normalmap.cpp
void add_ndf_command(CLI::App& app);        // cmd_ndf.cpp
void add_compare_command(CLI::App& app);    // cmd_compare.cpp
void add_merge_command(CLI::App& app);      // cmd_merge.cpp
void add_render_command(CLI::App& app);     // cmd_render.cpp

// Thrown after a command saved its partial result because it was stopped by a signal
// (Ctrl-C's SIGINT, or SIGTERM/SIGHUP from a scheduler): main() exits with 128 + the
// signal's number (130 for Ctrl-C), as shells expect of an interrupted program.
struct Interrupted {
  int signal = 2;  // SIGINT
};

}  // namespace glint::app
