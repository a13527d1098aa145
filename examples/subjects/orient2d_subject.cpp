// A sightline subject in C++: answers orient2d eval requests with the naive double
// determinant, one answer line per request line (docs/subjects.md).
//
//   sightline fuzz --op orient2d --subject build/release/examples/orient2d_subject
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>

#include <nlohmann/json.hpp>

namespace {

// eval numbers are JSON numbers or strings: hex floats ("0x1.8p-1") are exact under strtod.
double number(const nlohmann::json& x) { return x.is_string() ? std::strtod(x.get_ref<const std::string&>().c_str(), nullptr) : x.get<double>(); }

}  // namespace

int main() {
  std::ios::sync_with_stdio(false);
  std::string line;
  while (std::getline(std::cin, line)) {
    const nlohmann::json request = nlohmann::json::parse(line, nullptr, false);
    if (request.is_discarded() || !request.contains("points") || request["points"].size() != 3) {
      std::cout << R"({"ok":false,"error":{"code":"bad_argument","message":"expected three points"}})" << "\n" << std::flush;
      continue;
    }
    const auto& p = request["points"];
    const double px = number(p[0][0]), py = number(p[0][1]), qx = number(p[1][0]), qy = number(p[1][1]);
    const double rx = number(p[2][0]), ry = number(p[2][1]);
    const double det = (qx - px) * (ry - py) - (qy - py) * (rx - px);
    std::cout << "{\"ok\":true,\"sign\":" << ((det > 0) - (det < 0)) << "}\n";
    // Flush when no more input is waiting, so a pipelined caller gets answers in batches.
    if (std::cin.rdbuf()->in_avail() == 0) std::cout << std::flush;
  }
}
