#pragma once
// Run folders: where a program puts what it produced, and the one rule that
// names them (docs/run-folder.md). deploy/lib/visform_swarm/run.py follows
// the same rule (default_run_dir); tests/unit/metrics/test_run_folder.cpp
// checks that both name the same folders.

#include <chrono>
#include <string>

namespace visform::metrics {

using UtcTime = std::chrono::system_clock::time_point;

// "<scenario>-<yyyymmddThhmmssZ>" (UTC, to the second). Every byte of the
// scenario name outside [A-Za-z0-9._-] becomes '_' (a name is never a path),
// and an empty name is "run".
std::string runFolderName(const std::string& scenario, UtcTime when);

// <root>/<runFolderName>, or the first of <root>/<runFolderName>-2, -3, ...
// that does not exist yet. Creates nothing.
std::string defaultRunFolder(const std::string& scenario, UtcTime when,
                             const std::string& root = "runs");

// `requested` if given (created with its parents if missing, used as it is
// if it exists), else the default run folder of `scenario` now under the
// current directory, claimed atomically (two programs started in the same
// second get two folders). Throws core::Error if it cannot be created.
std::string makeRunFolder(const std::string& requested, const std::string& scenario);

// Renders the run folder's PNG plots with scripts/plot_run (python3 + matplotlib).
// Returns false (and says why on stderr) when plotting is not possible; the
// run's data files are complete either way.
bool plotRunFolder(const std::string& dir);

}  // namespace visform::metrics
