#include "visform/core/atomic_file.hpp"

#include <filesystem>
#include <fstream>
#include <system_error>

#include "visform/core/error.hpp"

namespace visform::core {

void writeFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& body) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp);
    if (!f) throw Error("cannot write " + tmp);
    f.precision(9);
    body(f);
    f.close();
    if (!f) throw Error("write failed: " + tmp);
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw Error("cannot write " + path + ": " + ec.message());
}

}  // namespace visform::core
