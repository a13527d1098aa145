#include <sightline/fuzz/engine/eval.hpp>

#include <istream>
#include <ostream>
#include <string>

#include <sightline/fuzz/engine/kernel_spec.hpp>
#include <sightline/fuzz/engine/op.hpp>
#include <sightline/predicates/error.hpp>

namespace sightline {

namespace {

using nlohmann::json;

json error_answer(std::string_view code, const std::string& message) {
  return {{"ok", false}, {"error", {{"code", code}, {"message", message}}}};
}

json kernels_answer() {
  json list = json::array();
  for (const auto& k : kernel_catalogue())
    list.push_back({{"name", k.name},
                    {"predicates", std::string(to_string(k.predicates))},
                    {"constructions", k.exact_constructions ? "exact" : "rounded"},
                    {"numbers", k.numbers},
                    {"role", k.role}});
  return {{"kernels", list}};
}

json ops_answer() {
  json list = json::array();
  list.push_back({{"name", "kernels"}, {"summary", "lists the kernels with their precision tags"}});
  list.push_back({{"name", "ops"}, {"summary", "lists the ops"}});
  for (const auto& op : ops()) list.push_back({{"name", op->name()}, {"summary", op->summary()}});
  return {{"ops", list}};
}

}  // namespace

json eval_line(std::string_view line) {
  json id;
  try {
    json request;
    try {
      request = json::parse(line);
    } catch (const json::exception& e) {  // parse errors and number overflow
      return error_answer("invalid_json", std::string("the line is not valid JSON: ") + e.what());
    }
    if (!request.is_object()) return error_answer("invalid_json", std::string("expected a JSON object, got ") + request.type_name());
    if (const auto it = request.find("id"); it != request.end()) {
      if (!(it->is_string() || it->is_number() || it->is_null()))
        return error_answer("bad_argument", "id: expected a string or a number");
      id = *it;
    }
    auto with_id = [&](json answer) {
      if (!id.is_null()) answer["id"] = id;
      return answer;
    };
    const auto op_it = request.find("op");
    if (op_it == request.end() || !op_it->is_string()) return with_id(error_answer("bad_argument", "op: missing or not a string"));
    const std::string op_name = op_it->get<std::string>();
    std::string kernel_name = "exact";
    if (const auto k = request.find("kernel"); k != request.end()) {
      if (!k->is_string()) return with_id(error_answer("bad_argument", "kernel: expected a string"));
      kernel_name = k->get<std::string>();
    }
    json answer;
    if (op_name == "kernels") {
      answer = kernels_answer();
    } else if (op_name == "ops") {
      answer = ops_answer();
    } else {
      const Op& op = find_op(op_name);
      const KernelSpec kernel = parse_kernel(kernel_name);
      answer = op.eval(request, kernel);
      answer["kernel"] = kernel.name();
    }
    json ok = {{"ok", true}};
    ok.update(answer);
    return with_id(ok);
  } catch (const Error& e) {
    json a = error_answer(to_string(e.code()), e.what());
    if (!id.is_null()) a["id"] = id;
    return a;
  } catch (const json::exception& e) {
    json a = error_answer("bad_argument", e.what());
    if (!id.is_null()) a["id"] = id;
    return a;
  } catch (const std::exception& e) {
    json a = error_answer(to_string(ErrorCode::internal), e.what());  // no input should cause it
    if (!id.is_null()) a["id"] = id;
    return a;
  }
}

int eval_stream(std::istream& in, std::ostream& out) {
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    json answer = eval_line(line);
    // Invalid UTF-8 in an echoed string must not make the dump throw.
    out << answer.dump(-1, ' ', false, json::error_handler_t::replace) << '\n';
    out.flush();
  }
  return 0;
}

}  // namespace sightline
