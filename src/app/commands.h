// src/app/commands.h — the glint executable's subcommands. Each adds itself to the CLI11
// app and runs when selected; errors are thrown as glint::Error and reported by main().
#pragma once

#include <CLI/CLI.hpp>

namespace glint::app {

void add_normalmap_command(CLI::App& app);  // cmd_normalmap.cpp
void add_ndf_command(CLI::App& app);        // cmd_ndf.cpp

}  // namespace glint::app
