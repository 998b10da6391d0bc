#include "visform/cli/program.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

#include "visform/core/error.hpp"
#include "visform/core/scheduling.hpp"

namespace visform::cli {

namespace {

// CLI11's help with each default at the end of its option's description,
// "(default: 300)", instead of glued to the type ("FLOAT=300").
class Formatter : public CLI::Formatter {
 public:
  std::string make_option_opts(const CLI::Option* opt) const override {
    std::ostringstream out;
    if (!opt->get_option_text().empty()) return " " + opt->get_option_text();
    if (opt->get_type_size() != 0) {
      if (!opt->get_type_name().empty()) out << " " << get_label(opt->get_type_name());
      if (opt->get_expected_max() == CLI::detail::expected_max_vector_size)
        out << " ...";
      else if (opt->get_expected_min() > 1)
        out << " x " << opt->get_expected();
      if (opt->get_required()) out << " " << get_label("REQUIRED");
    }
    return out.str();
  }
  std::string make_option_desc(const CLI::Option* opt) const override {
    std::string desc = opt->get_description();
    // A flag's default is always "false", an unset text option's "": neither says anything.
    const std::string def = opt->get_default_str();
    if (opt->get_type_size() != 0 && !def.empty() && def != "[]" && !opt->get_required())
      desc += " (default: " + def + ")";
    return desc;
  }
};

// `text` as a number, or nullopt.
std::optional<double> number(const std::string& text) {
  if (text.empty()) return std::nullopt;
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size() || errno == ERANGE || !std::isfinite(v)) return std::nullopt;
  return v;
}

std::string shown(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

CLI::Validator numberCheck(std::function<bool(double)> ok, std::string want, std::string desc) {
  return CLI::Validator(
      [ok = std::move(ok), want = std::move(want)](std::string& text) -> std::string {
        const auto v = number(text);
        if (!v) return "'" + text + "' is not a number";
        if (!ok(*v)) return text + " is not " + want;
        return {};
      },
      std::move(desc));
}

}  // namespace

CLI::Validator positive() {
  return numberCheck([](double v) { return v > 0; }, "> 0", "POSITIVE");
}

CLI::Validator nonNegative() {
  return numberCheck([](double v) { return v >= 0; }, ">= 0", "NONNEGATIVE");
}

CLI::Validator inRange(double lo, double hi) {
  const std::string range = "[" + shown(lo) + ", " + shown(hi) + "]";
  return numberCheck([lo, hi](double v) { return v >= lo && v <= hi; }, "in " + range,
                     "in " + range);
}

std::string usageMessage(const CLI::ParseError& e) {
  const std::string what = oneLine(e.what());
  // "The following argument(s) was/were not expected: --a --b"
  if (const auto colon = what.find(" not expected: "); colon != std::string::npos)
    return what.substr(colon + 15) + ": unknown option";
  // "Could not convert: --seed = lucky"
  if (what.rfind("Could not convert: ", 0) == 0) {
    const std::string rest = what.substr(19);
    if (const auto eq = rest.find(" = "); eq != std::string::npos)
      return rest.substr(0, eq) + ": '" + rest.substr(eq + 3) + "' is not a valid value";
  }
  return what;
}

std::string oneLine(const std::string& text) {
  std::string out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\n' || c == '\r') {
      while (i + 1 < text.size() && (text[i + 1] == '\n' || text[i + 1] == '\r')) ++i;
      if (i + 1 < text.size() && !out.empty()) out += "; ";
    } else {
      out += c;
    }
  }
  return out;
}

Program::Program(std::string name, const std::string& description)
    : name_(std::move(name)), app_(description, name_) {
  app_.formatter(std::make_shared<Formatter>());
  app_.option_defaults()->always_capture_default();
}

int Program::run(int argc, char** argv, const std::function<int()>& body, int failure_code) {
  try {
    app_.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::cout << app_.help();
    return kExitOk;
  } catch (const CLI::CallForAllHelp&) {
    std::cout << app_.help("", CLI::AppFormatMode::All);
    return kExitOk;
  } catch (const CLI::ParseError& e) {
    std::cerr << name_ << ": " << usageMessage(e) << " (" << name_ << " --help lists the options)"
              << std::endl;
    return kExitUsage;
  }
  int rc = failure_code;
  try {
    rc = body();
  } catch (const core::InputError& e) {
    std::cerr << name_ << ": " << oneLine(e.what()) << std::endl;
    rc = kExitUsage;
  } catch (const std::exception& e) {
    std::cerr << name_ << ": error: " << oneLine(e.what()) << std::endl;
    rc = failure_code;
  }
  if (const std::string note = core::realtimeDemotionNote(); !note.empty())
    std::cerr << name_ << ": " << note << std::endl;
  return rc;
}

std::string Program::schedule(bool lockstep) const {
  if (!lockstep) return "normal";
  const std::string policy = core::useLockstepScheduling();
  if (policy != "batch") std::cerr << name_ << ": lockstep scheduling " << policy << std::endl;
  return policy;
}

}  // namespace visform::cli
