// Reading the CLI's JSON outputs in tests: one document, or one document per line (JSONL).
#pragma once
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace uav::testkit {

/// The JSON document in `path` (throws nlohmann::json::parse_error when it is not JSON).
inline nlohmann::json read_json(const std::string& path) {
  std::ifstream f(path);
  return nlohmann::json::parse(f);
}

/// One JSON document per line of `path` (frames.jsonl).
inline std::vector<nlohmann::json> read_lines(const std::string& path) {
  std::vector<nlohmann::json> out;
  std::ifstream f(path);
  for (std::string line; std::getline(f, line);) out.push_back(nlohmann::json::parse(line));
  return out;
}

}  // namespace uav::testkit
