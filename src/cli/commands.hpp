// SPDX-License-Identifier: MIT
#pragma once

#include <CLI/CLI.hpp>

namespace stirdem::cli {

// Each subcommand registers its options on the app and returns the exit status when run.
void add_run_command(CLI::App& app, int& exit_status);
void add_check_command(CLI::App& app, int& exit_status);
void add_convert_command(CLI::App& app, int& exit_status);
void add_lab_command(CLI::App& app, int& exit_status);
void add_compare_command(CLI::App& app, int& exit_status);
void add_keys_command(CLI::App& app, int& exit_status);

}  // namespace stirdem::cli
