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

json eval_line(std::string_view line, const EvalOptions& options) {
  json id;
  auto with_id = [&](json answer) {
    if (!id.is_null()) answer["id"] = id;
    return answer;
  };
  try {
    if (line.size() > kMaxRequestBytes)
      throw Error(ErrorCode::limit_exceeded, "request: " + std::to_string(line.size()) + " bytes, at most " + std::to_string(kMaxRequestBytes));
    json request;
    try {
      request = io::parse_strict(line);
    } catch (const json::exception& e) {  // parse errors and number overflow
      return error_answer("invalid_json", std::string("the line is not valid JSON: ") + e.what());
    } catch (const Error& e) {  // a duplicate key: the line is JSON, so the request's id can be named
      const json lenient = json::parse(line, nullptr, false);
      if (lenient.is_object())
        if (const auto it = lenient.find("id"); it != lenient.end() && (it->is_string() || it->is_number())) id = *it;
      throw Error(e.code(), std::string(e.what()) + (id.is_null() ? std::string() : " (request id " + id.dump() + ")"));
    }
    if (!request.is_object()) return error_answer("invalid_json", std::string("expected a JSON object, got ") + request.type_name());
    if (const auto it = request.find("id"); it != request.end()) {
      if (!(it->is_string() || it->is_number() || it->is_null()))
        return error_answer("bad_argument", "id: expected a string or a number");
      id = *it;
    }
    io::Args args(request, {}, &options.files);
    args.consume("id");
    const json& op_value = args.input("op");
    if (!op_value.is_string()) throw Error(ErrorCode::bad_argument, "op: not a string");
    const std::string op_name = op_value.get<std::string>();
    json answer;
    if (op_name == "kernels" || op_name == "ops") {  // no kernel, no parameters
      args.finish();
      answer = op_name == "kernels" ? kernels_answer() : ops_answer();
    } else {
      std::string kernel_name = "exact";
      if (const json* k = args.optional_input("kernel")) {
        if (!k->is_string()) throw Error(ErrorCode::bad_argument, "kernel: expected a string");
        kernel_name = k->get<std::string>();
      }
      const Op& op = find_op(op_name);
      const KernelSpec kernel = parse_kernel(kernel_name);
      if (!op.supports_kernel(kernel)) throw_unsupported_kernel(op.name(), kernel);
      answer = op.eval(args, kernel);
      args.finish();
      answer["kernel"] = kernel.name();
    }
    answer["params"] = args.params();
    json ok = {{"ok", true}};
    ok.update(answer);
    return with_id(ok);
  } catch (const Error& e) {
    return with_id(error_answer(to_string(e.code()), e.what()));
  } catch (const json::exception& e) {
    return with_id(error_answer("bad_argument", e.what()));
  } catch (const std::exception& e) {
    return with_id(error_answer(to_string(ErrorCode::internal), e.what()));
  }
}

int eval_stream(std::istream& in, std::ostream& out, const EvalOptions& options) {
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    json answer = eval_line(line, options);
    // Invalid UTF-8 in an echoed string must not make the dump throw.
    out << answer.dump(-1, ' ', false, json::error_handler_t::replace) << '\n';
    out.flush();
  }
  return 0;
}

}  // namespace sightline
