#pragma once
// Run folders: where a program puts what it produced (README, "Run folders").

#include <string>

namespace visform::metrics {

// `requested` if given, else runs/<scenario>-<UTC yyyymmddThhmmss> under the
// current directory; created with its parents. Throws core::Error if it cannot be.
std::string makeRunFolder(const std::string& requested, const std::string& scenario_name);

// Renders the run folder's PNG plots with scripts/plot_run (python3 + matplotlib).
// Returns false (and says why on stderr) when plotting is not possible; the
// run's data files are complete either way.
bool plotRunFolder(const std::string& dir);

}  // namespace visform::metrics
