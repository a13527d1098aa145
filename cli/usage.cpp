#include "usage.hpp"

#include <algorithm>
#include <iostream>

#include <sightline/predicates/error.hpp>

namespace sightline {

namespace {

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

// "eval, kernels, fuzz, report or render".
std::string word_list(const std::vector<std::string>& names) {
  std::string s;
  for (std::size_t i = 0; i < names.size(); ++i) s += (i == 0 ? "" : (i + 1 == names.size() ? " or " : ", ")) + names[i];
  return s;
}

std::vector<std::string> subcommand_names(const CLI::App& app) {
  std::vector<std::string> names;
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) names.push_back(sub->get_name());
  return names;
}

std::vector<std::string> option_names(const CLI::App& app) {
  std::vector<std::string> names;
  for (const CLI::Option* o : app.get_options())
    for (const auto& n : o->get_lnames()) names.push_back("--" + n);
  return names;
}

// The chain of subcommands the command line selected, outermost first ("fuzz", "merge").
std::vector<const CLI::App*> selected_chain(const CLI::App& app) {
  std::vector<const CLI::App*> chain;
  const CLI::App* at = &app;
  for (;;) {
    const auto subs = at->get_subcommands();
    if (subs.empty()) break;
    at = subs.front();
    chain.push_back(at);
  }
  return chain;
}

std::string command_path(const std::vector<const CLI::App*>& chain) {
  std::string s = "sightline";
  for (const CLI::App* a : chain) s += " " + a->get_name();
  return s;
}

// An argument that no subcommand or option took, named with what was expected instead.
std::string unexpected_argument(const CLI::App& where, const std::string& path, const std::string& arg, bool top_level) {
  const bool is_option = arg.size() > 1 && arg[0] == '-';
  if (!is_option && top_level) {
    const auto names = subcommand_names(where);
    const std::string guess = closest_name(arg, names);
    return "unknown subcommand \"" + arg + "\"" + (guess.empty() ? "" : " (did you mean " + guess + "?)") + "; the subcommands are " +
           word_list(names);
  }
  if (is_option) {
    const std::string name = arg.substr(0, arg.find('='));
    const std::string guess = closest_name(name, option_names(where));
    return path + ": unknown option \"" + name + "\"" + (guess.empty() ? "" : " (did you mean " + guess + "?)") + "; " + path +
           " --help lists the options";
  }
  return path + ": unexpected argument \"" + arg + "\"; " + path + " --help shows the usage";
}

bool is_help_or_version(const CLI::ParseError& e) {
  const std::string n = e.get_name();
  return n == "CallForHelp" || n == "CallForAllHelp" || n == "CallForVersion";
}

}  // namespace

std::string closest_name(const std::string& word, const std::vector<std::string>& names) {
  std::string best;
  std::size_t best_d = 3;
  for (const auto& n : names) {
    const std::size_t d = edit_distance(word, n);
    if (d < best_d && 2 * d < std::max(word.size(), n.size())) best = n, best_d = d;
  }
  return best;
}

std::string readable_number(std::uint64_t v) {
  int exponent = 0;
  std::uint64_t rest = v;
  while (rest >= 10 && rest % 10 == 0) rest /= 10, ++exponent;
  if (rest == 1 && exponent >= 6) return "10^" + std::to_string(exponent);
  return std::to_string(v);
}

CLI::Validator whole_number(std::uint64_t min, std::uint64_t max) {
  const std::string range = "a whole number from " + readable_number(min) + " to " + readable_number(max);
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        const bool digits = !text.empty() && text.size() <= 20 && std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; });
        std::uint64_t v = 0;
        bool fits = digits;
        for (char c : text) {
          if (!fits) break;
          const std::uint64_t d = static_cast<std::uint64_t>(c - '0');
          if (v > (UINT64_MAX - d) / 10) fits = false;
          else v = v * 10 + d;
        }
        if (!fits || v < min || v > max) return "\"" + text + "\" is not " + range;
        return {};
      },
      "[" + readable_number(min) + ", " + readable_number(max) + "]");
}

std::string usage_message(const CLI::App& app, const CLI::ParseError& e) {
  if (is_help_or_version(e)) return {};
  const auto chain = selected_chain(app);
  const std::string path = command_path(chain);
  // Arguments nobody took come first: a missing mesh or subcommand is usually caused by
  // a misspelt one ("rendr x.off", "render --bogus x.off").
  for (std::size_t depth = chain.size() + 1; depth-- > 0;) {
    const CLI::App& where = depth == 0 ? app : *chain[depth - 1];
    const auto left = where.remaining(false);
    if (!left.empty()) {
      std::vector<const CLI::App*> prefix(chain.begin(), chain.begin() + static_cast<std::ptrdiff_t>(depth));
      return unexpected_argument(where, command_path(prefix), left.front(), depth == 0);
    }
  }
  const std::string what = e.what();
  if (e.get_name() == "ArgumentMismatch" && what.rfind("--", 0) == 0 && what.find(" required ") != std::string::npos)
    return path + ": " + what.substr(0, what.find(':')) + " needs a value (" + path + " --help shows the usage)";
  if (chain.empty() && what.find("subcommand") != std::string::npos)
    return "a subcommand is required: " + word_list(subcommand_names(app)) + " (sightline --help describes them)";
  return path + ": " + what + " (" + path + " --help shows the usage)";
}

int usage_error(const CLI::App& app, const CLI::ParseError& e) {
  if (is_help_or_version(e)) return app.exit(e);
  std::cerr << "sightline: error (" << to_string(ErrorCode::bad_argument) << "): " << usage_message(app, e) << "\n";
  return 2;
}

}  // namespace sightline
