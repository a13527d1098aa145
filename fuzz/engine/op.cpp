#include <sightline/fuzz/engine/op.hpp>

#include <sightline/predicates/error.hpp>

using nlohmann::json;

namespace sightline {

json Op::outcome(const KernelSpec& kernel, const double* c) const {
  json request = case_request(c);
  try {
    io::Args args(request);
    args.consume("op");
    json answer = eval(args, kernel);
    answer.erase("inexact_input");
    return answer;
  } catch (const Error& e) {
    return json{{"error", std::string(to_string(e.code()))}};
  }
}

}  // namespace sightline
