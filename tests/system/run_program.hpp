#pragma once
// Runs a visform program as a user would and collects what it printed.

#include <string>

#include <nlohmann/json.hpp>

struct ProgramResult {
  int exit_code = -1;
  std::string output;  // stdout and stderr together
};

ProgramResult runProgram(const std::string& command_line);
std::string binPath(const std::string& program);    // <build>/bin/<program>
std::string sourcePath(const std::string& relative);  // <source>/<relative>
std::string freshTempDir(const std::string& tag);
nlohmann::json readJson(const std::string& path);
