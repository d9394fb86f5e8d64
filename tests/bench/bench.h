#pragma once
// Each benchmark registers one subcommand of ala-bench and prints one JSON object on stdout.
#include <CLI/CLI.hpp>

namespace bench {
void registerRays(CLI::App& app);       // ala-bench rays SCENE
void registerFramework(CLI::App& app);  // ala-bench framework
void registerPm(CLI::App& app);         // ala-bench pm SCENE
void registerAla(CLI::App& app);        // ala-bench ala SCENE
}  // namespace bench
