#include <sightline/fuzz/engine/json_io.hpp>

#include <cctype>
#include <cmath>

#include <sightline/predicates/rounding.hpp>

using nlohmann::json;

namespace sightline::io {

namespace {

[[noreturn]] void bad(std::string_view what, const std::string& why) {
  throw Error(ErrorCode::bad_argument, std::string(what) + ": " + why);
}

bool all_digits(std::string_view s, bool hexdigits) {
  if (s.empty()) return false;
  for (char c : s)
    if (!(hexdigits ? std::isxdigit(static_cast<unsigned char>(c)) : std::isdigit(static_cast<unsigned char>(c)))) return false;
  return true;
}

std::string lower(std::string_view s) {
  std::string r(s);
  for (char& c : r) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return r;
}

// Exact value of [sign] digits [. digits] [e|p exponent] in base 10 or 16.
mpq_class parse_positional(std::string_view body, bool hex, std::string_view what, std::string_view text) {
  const char exp_char = hex ? 'p' : 'e';
  std::string_view mant = body, exp;
  if (const auto e = lower(body).find(exp_char); e != std::string::npos) {
    mant = body.substr(0, e);
    exp = body.substr(e + 1);
  }
  std::string_view int_part = mant, frac_part;
  if (const auto dot = mant.find('.'); dot != std::string_view::npos) {
    int_part = mant.substr(0, dot);
    frac_part = mant.substr(dot + 1);
  }
  if ((int_part.empty() && frac_part.empty()) || (!int_part.empty() && !all_digits(int_part, hex)) ||
      (!frac_part.empty() && !all_digits(frac_part, hex)))
    bad(what, "\"" + std::string(text) + "\" is not a number");
  long exponent = 0;
  if (!exp.empty() || lower(body).find(exp_char) != std::string::npos) {
    std::string_view digits = exp;
    bool negative = false;
    if (!digits.empty() && (digits[0] == '+' || digits[0] == '-')) {
      negative = digits[0] == '-';
      digits.remove_prefix(1);
    }
    if (!all_digits(digits, false) || digits.size() > 6) bad(what, "bad or too large exponent in \"" + std::string(text) + "\"");
    exponent = std::stol(std::string(digits));
    if (negative) exponent = -exponent;
  }
  const std::string all = std::string(int_part) + std::string(frac_part);
  mpz_class m(all.empty() ? std::string("0") : all, hex ? 16 : 10);
  // value = m * base^(-len(frac)) * (2 or 10)^exponent
  const long frac_scale = static_cast<long>(frac_part.size()) * (hex ? 4 : 1);  // in bits (hex) or decimal digits
  const long total = (hex ? exponent - frac_scale : exponent - frac_scale);
  if (total > 20000 || total < -20000) bad(what, "exponent out of range in \"" + std::string(text) + "\"");
  mpq_class q(m);
  mpz_class scale;
  if (hex) mpz_ui_pow_ui(scale.get_mpz_t(), 2, static_cast<unsigned long>(total < 0 ? -total : total));
  else mpz_ui_pow_ui(scale.get_mpz_t(), 10, static_cast<unsigned long>(total < 0 ? -total : total));
  if (total < 0) q /= mpq_class(scale);
  else q *= mpq_class(scale);
  q.canonicalize();
  return q;
}

}  // namespace

mpq_class parse_number_text(std::string_view text, std::string_view what) {
  std::string_view s = text;
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  if (s.empty()) bad(what, "empty number string");
  if (s.size() > 4096) bad(what, "number string longer than 4096 characters");
  const std::string l = lower(s);
  if (l.find("nan") != std::string::npos || l.find("inf") != std::string::npos)
    throw Error(ErrorCode::non_finite, std::string(what) + ": non-finite coordinate \"" + std::string(s) + "\"");
  bool negative = false;
  std::string_view body = s;
  if (body[0] == '+' || body[0] == '-') {
    negative = body[0] == '-';
    body.remove_prefix(1);
  }
  mpq_class q;
  if (const auto slash = body.find('/'); slash != std::string_view::npos) {
    const auto num = body.substr(0, slash), den = body.substr(slash + 1);
    if (!all_digits(num, false) || !all_digits(den, false)) bad(what, "\"" + std::string(s) + "\" is not a rational p/q");
    mpz_class n(std::string(num), 10), d(std::string(den), 10);
    if (d == 0) bad(what, "zero denominator in \"" + std::string(s) + "\"");
    q = mpq_class(n, d);
    q.canonicalize();
  } else if (l.size() > 2 && (l.rfind("0x", 0) == 0 || l.rfind("-0x", 0) == 0 || l.rfind("+0x", 0) == 0)) {
    q = parse_positional(body.substr(2), true, what, s);
  } else {
    q = parse_positional(body, false, what, s);
  }
  return negative ? mpq_class(-q) : q;
}

mpq_class parse_number(const json& v, std::string_view what) {
  if (v.is_number_integer() || v.is_number_unsigned()) {
    // A JSON number is read as the nearest double (int -> double rounds to nearest).
    const double d = v.is_number_unsigned() ? static_cast<double>(v.get<std::uint64_t>()) : static_cast<double>(v.get<std::int64_t>());
    return mpq_class(d);
  }
  if (v.is_number_float()) {
    const double d = v.get<double>();
    if (!std::isfinite(d)) throw Error(ErrorCode::non_finite, std::string(what) + ": non-finite coordinate");
    return mpq_class(d);
  }
  if (v.is_string()) return parse_number_text(v.get_ref<const std::string&>(), what);
  bad(what, std::string("expected a number or a number string, got ") + v.type_name());
}

const json& member(const json& object, std::string_view key) {
  const auto it = object.find(key);
  if (it == object.end()) bad(key, "missing argument");
  return *it;
}

std::vector<mpq_class> parse_coordinates(const json& v, std::size_t dim, std::string_view what) {
  if (!v.is_array()) bad(what, std::string("expected a point (an array of ") + std::to_string(dim) + " numbers), got " + v.type_name());
  if (v.size() != dim)
    throw Error(ErrorCode::wrong_arity, std::string(what) + ": expected " + std::to_string(dim) + " coordinates, got " +
                                            std::to_string(v.size()));
  std::vector<mpq_class> c;
  c.reserve(dim);
  for (std::size_t i = 0; i < dim; ++i) c.push_back(parse_number(v[i], what));
  return c;
}

std::vector<std::vector<mpq_class>> parse_points(const json& v, std::size_t count, std::size_t dim, std::string_view what) {
  if (!v.is_array()) bad(what, std::string("expected an array of ") + std::to_string(count) + " points, got " + v.type_name());
  if (v.size() != count)
    throw Error(ErrorCode::wrong_arity, std::string(what) + ": expected " + std::to_string(count) + " points, got " +
                                            std::to_string(v.size()));
  std::vector<std::vector<mpq_class>> pts;
  for (std::size_t i = 0; i < count; ++i)
    pts.push_back(parse_coordinates(v[i], dim, std::string(what) + "[" + std::to_string(i) + "]"));
  return pts;
}

json coordinate(const mpq_class& q) {
  bool inexact = true;
  double d = 0;
  try {
    d = round_to_double(q, &inexact);
  } catch (const Error&) {
    inexact = true;
  }
  if (!inexact) return d;
  return q.get_str();
}


}  // namespace sightline::io
