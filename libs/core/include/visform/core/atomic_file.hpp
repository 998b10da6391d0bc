#pragma once
// Whole files or none: a run folder's files are read while the run goes on
// (status.json, by the launcher and plot tools) and after any fault, a
// SIGKILL mid-write included; a file written in place could be left cut
// mid-line under its real name.

#include <functional>
#include <ostream>
#include <string>

namespace visform::core {

// Writes `path` by way of `path.tmp` and a rename (atomic on one file
// system). body writes the content; the stream has precision 9. Throws
// core::Error naming the file when it cannot be written.
void writeFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& body);

}  // namespace visform::core
