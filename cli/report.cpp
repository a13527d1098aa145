#include "report.hpp"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <memory>
#include <optional>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <thread>
#include <utility>

#include <sightline/fuzz/engine/campaign.hpp>
#include <sightline/fuzz/engine/kernel_spec.hpp>
#include <sightline/fuzz/engine/stats.hpp>
#include <sightline/fuzz/engine/subject.hpp>
#include <sightline/fuzz/engine/svg.hpp>
#include <sightline/fuzz/orientation_map.hpp>
#include <sightline/fuzz/tags.hpp>
#include <sightline/geom/kernel/kernels.hpp>
#include <sightline/predicates/error.hpp>

#include "coverage_tables.hpp"
#include "fuzz_command.hpp"
#include "heat_map.hpp"
#include "png.hpp"
#include "table.hpp"
#include "zbuffer_image.hpp"

namespace sightline {

namespace {

using nlohmann::json;

// The kernels every op is measured in. The slow ones get their own, smaller share of the
// budget so that they do not limit how many cases the fast ones see.
const char* kFastKernels = "float,double,filtered,cgal-epick";
const char* kSlowKernels = "mpfr:24,mpfr:53,exact,cgal-epeck";
const int kSweepBits[] = {8, 12, 16, 20, 24, 28, 32, 36, 40, 44, 48, 53, 56, 60, 64};

std::string html_escape(const std::string& s) { return svg::escape(s); }

std::string shell_quote(const std::string& s) {
  std::string r = "'";
  for (char c : s) r += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return r + "'";
}

std::string rate_cell(std::uint64_t k, std::uint64_t n) {
  if (n == 0) return "<td class=\"na\">—</td>";
  const Interval iv = wilson95(k, n);
  const char* cls = k == 0 ? "zero" : (iv.rate < 0.001 ? "low" : (iv.rate < 0.05 ? "mid" : "high"));
  return std::string("<td class=\"") + cls + "\" title=\"" + std::to_string(k) + " of " + std::to_string(n) + "\">" +
         percent(iv.rate) + "<small> [" + percent(iv.low) + ", " + percent(iv.high) + "]</small></td>";
}

std::string tag_meaning(const std::string& id) {
  for (const auto& t : tags::all)
    if (t.id == id) return std::string(t.meaning);
  return {};
}

// --- Orientation maps ------------------------------------------------------------------------

struct MapPanel {
  std::string kernel;
  std::string step;
  int wrong = 0;
  std::string png_base64;
};

std::uint32_t sign_colour(Sign s) {
  return s == Sign::positive ? 0x2f6fd0u : (s == Sign::negative ? 0xf0b429u : 0x202020u);
}

template <class K>
MapPanel map_panel(const K& k, double step, const std::string& step_text) {
  const OrientationMap m = orientation_map(k, step);
  const OrientationMap exact = orientation_map(ExactKernel{}, step);
  RgbImage img(2 * OrientationMap::size, 2 * OrientationMap::size);
  for (int y = 0; y < OrientationMap::size; ++y)
    for (int x = 0; x < OrientationMap::size; ++x) {
      const std::uint32_t c = sign_colour(m.at(x, y));
      // Row 0 at the bottom, as in the paper's pictures.
      for (int dy = 0; dy < 2; ++dy)
        for (int dx = 0; dx < 2; ++dx) img.set(2 * x + dx, 2 * (OrientationMap::size - 1 - y) + dy, c);
    }
  return {k.name(), step_text, count_differences(m, exact), base64(encode_png(img))};
}

// --- Precision sweep chart ---------------------------------------------------------------------

std::string sweep_chart(const CampaignResult& r) {
  const int w = 520, h = 240, left = 48, bottom = 30, top = 12, right = 110;
  double max_rate = 0;
  for (std::size_t k = 0; k < r.kernel_names.size(); ++k)
    for (std::size_t f = 0; f < r.family_names.size(); ++f) {
      const auto& c = r.counts[k][f];
      if (c.cases) max_rate = std::max(max_rate, static_cast<double>(c.failing) / static_cast<double>(c.cases));
    }
  if (max_rate <= 0) max_rate = 1e-3;
  const double xmin = kSweepBits[0], xmax = 64;
  auto X = [&](double b) { return left + (b - xmin) / (xmax - xmin) * (w - left - right); };
  auto Y = [&](double v) { return h - bottom - v / max_rate * (h - bottom - top); };
  std::string s = svg::open(w, h) + svg::rect(0, 0, w, h, "#fff", "#ddd");
  s += svg::line(left, h - bottom, w - right, h - bottom, "#444", 1) + svg::line(left, top, left, h - bottom, "#444", 1);
  for (int b : {8, 16, 24, 32, 40, 48, 53, 64}) {
    s += svg::line(X(b), h - bottom, X(b), h - bottom + 4, "#444", 1);
    s += svg::text(X(b), h - bottom + 16, std::to_string(b), 10, "#444", "middle");
  }
  s += svg::text((left + w - right) / 2.0, h - 2, "mantissa bits (mpfr:N)", 10, "#444", "middle");
  for (int i = 0; i <= 4; ++i) {
    const double v = max_rate * i / 4;
    s += svg::line(left - 4, Y(v), left, Y(v), "#444", 1) + svg::text(left - 6, Y(v) + 3, percent(v), 9, "#444", "end");
  }
  const char* colours[] = {"#1f6feb", "#d1242f", "#2da44e", "#8250df"};
  for (std::size_t f = 0; f < r.family_names.size(); ++f) {
    std::string pts;
    for (std::size_t k = 0; k < r.kernel_names.size(); ++k) {
      const auto& c = r.counts[k][f];
      if (!c.cases) continue;
      const int bits = parse_kernel(r.kernel_names[k]).bits;
      const double rate = static_cast<double>(c.failing) / static_cast<double>(c.cases);
      pts += svg::num(X(bits)) + "," + svg::num(Y(rate)) + " ";
      s += svg::circle(X(bits), Y(rate), 2.5, colours[f % 4]);
    }
    s += svg::polyline(pts, colours[f % 4], 1.5);
    s += svg::rect(w - right + 10, top + 8 + 16.0 * f, 10, 10, colours[f % 4]);
    s += svg::text(w - right + 24, top + 17 + 16.0 * f, r.family_names[f], 10);
  }
  return s + svg::close();
}

// The smallest N from which no case failed, per family.
std::string sweep_threshold_text(const CampaignResult& r) {
  std::string out;
  for (std::size_t f = 0; f < r.family_names.size(); ++f) {
    int threshold = -1;
    for (std::size_t k = r.kernel_names.size(); k-- > 0;) {
      if (r.counts[k][f].failing != 0) break;
      threshold = parse_kernel(r.kernel_names[k]).bits;
    }
    out += r.family_names[f] + ": " +
           (threshold < 0 ? std::string("failures at every N up to 64") : "no failure from N = " + std::to_string(threshold)) + ". ";
  }
  return out;
}

// --- Filter statistics -------------------------------------------------------------------------

struct FilterStats {
  std::string family;
  std::uint64_t calls = 0, expansion = 0, gmp = 0;
};

std::vector<FilterStats> orient2d_filter_stats(std::uint64_t seed) {
  std::vector<FilterStats> out;
  const Op& op = find_op("orient2d");
  const auto families = op.families();
  std::vector<double> c(op.case_size());
  for (std::size_t f = 0; f < families.size(); ++f) {
    const filtered::Stats before = filtered::stats;
    const std::uint64_t n = 20000;
    for (std::uint64_t i = 0; i < n; ++i) {
      Rng rng = Rng::for_case(seed, 77, i);
      op.generate(f, rng, c.data());
      (void)filtered::orient2d(c[0], c[1], c[2], c[3], c[4], c[5]);
    }
    out.push_back({families[f], n, filtered::stats.expansion_fallbacks - before.expansion_fallbacks,
                   filtered::stats.gmp_fallbacks - before.gmp_fallbacks});
  }
  return out;
}

// --- The page ------------------------------------------------------------------------------------

const char* kStyle = R"(
body{font-family:system-ui,sans-serif;margin:24px auto;max-width:1180px;color:#1f2328;line-height:1.45}
h1{margin-bottom:4px}h2{border-bottom:1px solid #ddd;padding-bottom:4px;margin-top:36px}
table{border-collapse:collapse;margin:8px 0 16px;font-size:13px}th,td{border:1px solid #ddd;padding:3px 7px;text-align:right}
th{background:#f6f8fa}td.k,th.k{text-align:left}td small{color:#666}
td.zero{background:#eefbf0}td.low{background:#fff8e1}td.mid{background:#ffe9cc}td.high{background:#ffd7d5}td.na{color:#aaa}
.cx{border:1px solid #ddd;border-radius:6px;padding:10px;margin:10px 0;display:flex;gap:14px;align-items:flex-start}
.cx>svg{flex:none}.cx>div{min-width:0}
.cx pre{white-space:pre-wrap;word-break:break-all;font-size:12px;background:#f6f8fa;padding:6px;margin:4px 0}
.meta{color:#555;font-size:13px}.maps{display:flex;gap:18px;flex-wrap:wrap}.maps figure{margin:0}
figcaption{font-size:13px;text-align:center}code{font-size:12px}
.heat{margin:12px 0}.heat figcaption{text-align:left;max-width:820px}
)";

// Checks that every picture rendered; the browser test reads the attribute it sets.
const char* kRenderCheck = R"(<script>
window.addEventListener('load', function () {
  var bad = [];
  document.querySelectorAll('svg').forEach(function (s, i) { var b = s.getBoundingClientRect(); if (!(b.width > 0 && b.height > 0)) bad.push('svg' + i); });
  document.querySelectorAll('img').forEach(function (im, i) { if (!(im.complete && im.naturalWidth > 0)) bad.push('img' + i); });
  document.body.setAttribute('data-rendered', bad.length ? 'failed:' + bad.join(',') : 'ok');
  document.body.setAttribute('data-pictures', String(document.querySelectorAll('svg,img').length));
});
</script>)";

std::string counts_table(const CampaignResult& r) {
  std::string s = "<table><tr><th class=\"k\">kernel</th><th class=\"k\">inputs</th><th>cases</th><th>any failure</th>";
  for (const auto& t : r.tag_names) s += "<th title=\"" + html_escape(tag_meaning(t)) + "\">" + t + "</th>";
  s += "</tr>";
  for (std::size_t k = 0; k < r.kernel_names.size(); ++k)
    for (std::size_t f = 0; f < r.family_names.size(); ++f) {
      const auto& c = r.counts[k][f];
      s += "<tr><td class=\"k\">" + r.kernel_names[k] + "</td><td class=\"k\">" + r.family_names[f] + "</td><td>" +
           std::to_string(c.cases) + "</td>" + rate_cell(c.failing, c.cases);
      for (std::size_t t = 0; t < r.tag_names.size(); ++t) s += rate_cell(c.tags[t], c.cases);
      s += "</tr>";
    }
  return s + "</table>";
}

std::string counterexamples_html(const Op& op, const CampaignResult& r) {
  if (r.minimal.empty()) return "<p>No failure was found, so there is no counterexample.</p>";
  std::string s;
  for (const auto& m : r.minimal) {
    const KernelSpec kernel = parse_kernel(r.kernel_names[m.kernel]);
    json request = op.case_request(m.input.data());
    request["kernel"] = kernel.name();
    const json outcome = op.outcome(kernel, m.input.data());
    const json exact = op.outcome(op.reference(kernel), m.input.data());
    s += "<div class=\"cx\">";
    const std::string pic = op.picture(m.input.data(), kernel, 260, 170);
    if (!pic.empty()) s += pic;
    s += "<div><b>" + r.tag_names[m.tag] + "</b> under <b>" + kernel.name() + "</b> (" + r.family_names[m.family] +
         " input; " + html_escape(tag_meaning(r.tag_names[m.tag])) + ")";
    s += "<pre>" + html_escape(request.dump()) + "</pre>";
    s += "<div>answer " + html_escape(outcome.dump()) + ", exact " + html_escape(exact.dump()) + "</div>";
    s += "<div>reproduce: <pre>echo " + html_escape(shell_quote(request.dump())) + " | sightline eval</pre></div>";
    s += "</div></div>";
  }
  return s;
}

// docs/failure-modes.md: each tag, what it means, where it shows (measured in this run),
// its minimal counterexample and how to avoid it.
template <class Results>
std::string failure_catalogue(const Results& results, const ReportOptions& o, double seconds) {
  std::ostringstream md;
  md << "# Failure modes\n\n"
     << "<!-- generated by `" << (o.command_line.empty() ? "sightline report" : o.command_line) << "`; do not edit -->\n\n"
     << "The catalogue of precision failures that sightline measures. Each tag is a stable identifier used by the tests, "
        "`sightline fuzz`, `sightline report` and these docs. Rates below were measured by the command above (budget "
     << o.budget_seconds << " s, seed " << o.seed << ", " << std::fixed << std::setprecision(0) << seconds
     << " s), on float-representable inputs, against the exact answer; intervals are 95 % Wilson intervals. "
        "Regenerate with `sightline report --budget 120 --markdown docs/failure-modes.md`.\n\n";
  for (const auto& t : tags::all) {
    std::string meaning(t.meaning);
    meaning[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(meaning[0])));
    md << "## `" << t.id << "`\n\n" << meaning << ".\n\n";
    std::string rows, examples;
    for (const auto& res : results) {
      const auto& r = res.main;
      const auto ti = std::find(r.tag_names.begin(), r.tag_names.end(), std::string(t.id));
      if (ti == r.tag_names.end()) continue;
      const std::size_t tag = static_cast<std::size_t>(ti - r.tag_names.begin());
      for (std::size_t k = 0; k < r.kernel_names.size(); ++k) {
        std::string cells;
        bool any = false;
        for (std::size_t f = 0; f < r.family_names.size(); ++f) {
          const auto& c = r.counts[k][f];
          const Interval iv = wilson95(c.tags[tag], c.cases);
          any = any || c.tags[tag] > 0;
          cells += (cells.empty() ? " " : "; ") + r.family_names[f] + " " + percent(iv.rate) + " [" + percent(iv.low) + ", " +
                   percent(iv.high) + "]";
        }
        cells += " |";
        if (any) rows += "| " + r.op + " | " + r.kernel_names[k] + " |" + cells + "\n";
      }
      for (const auto& m : r.minimal) {
        if (m.tag != tag) continue;
        json request = res.op->case_request(m.input.data());
        request["kernel"] = r.kernel_names[m.kernel];
        examples += "- " + r.op + " under `" + r.kernel_names[m.kernel] + "` answers `" +
                    res.op->outcome(parse_kernel(r.kernel_names[m.kernel]), m.input.data()).dump() + "`, exactly `" +
                    res.op->outcome(res.op->reference(parse_kernel(r.kernel_names[m.kernel])), m.input.data()).dump() +
                    "`:\n\n  ```sh\n  echo '" + request.dump() + "' | sightline eval\n  ```\n";
      }
    }
    if (rows.empty()) {
      md << "Not seen in this run by any kernel.\n\n";
    } else {
      md << "Where it showed (ops and kernels with at least one case):\n\n| op | kernel | rate per input family, 95% interval |";
      md << "\n|---|---|---|";
      md << "\n" << rows << "\nKernels not listed showed none. Minimal counterexamples (shrunk, hex-float, bit-exact):\n\n"
         << examples << "\n";
    }
    md << "How to avoid it: " << t.avoid << ".\n\n";
  }
  // The rows of zeros the tag sections leave out: per op, the kernels that showed no tag on
  // any family (the exact kernels, and where it runs, implicit).
  md << "## Kernels with no failure\n\n"
        "Per op, the kernels of this run that showed no case of any tag on any input family, with the cases they ran. "
        "A kernel missing here for an op showed a tag above, or does not run that op (`implicit` runs the ops that "
        "support it: docs/kernels.md).\n\n| op | kernels with no case of any tag (cases) |\n|---|---|\n";
  for (const auto& res : results) {
    const auto& r = res.main;
    std::string cells;
    for (std::size_t k = 0; k < r.kernel_names.size(); ++k) {
      std::uint64_t cases = 0, failing = 0;
      for (const auto& c : r.counts[k]) cases += c.cases, failing += c.failing;
      if (cases > 0 && failing == 0) cells += (cells.empty() ? "" : ", ") + r.kernel_names[k] + " (" + std::to_string(cases) + ")";
    }
    md << "| " << r.op << " | " << (cells.empty() ? "none" : cells) << " |\n";
  }
  md << "\n";
  return md.str();
}

}  // namespace

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

struct OpResult {
  const Op* op;
  CampaignResult main;   // the fast and the slow kernels
  CampaignResult sweep;  // mpfr:N over kSweepBits
};

// A built peer subject (peers/, docs/peers.md): a library answering eval requests.
struct PeerProgram {
  std::string name, program, version;
  std::vector<std::string> ops;
};

// The peers of one op, run as subjects on the first cases of the kernels' campaign.
struct LibraryResult {
  const Op* op;
  std::vector<PeerProgram> peers;
  std::optional<CampaignResult> result;
  std::string note;  // why there is no result
};

// What `program --version` prints (its first line), or "" when it prints nothing.
std::string program_version(const std::string& program) {
  std::string out;
  if (FILE* f = ::popen((shell_quote(program) + " --version 2>/dev/null").c_str(), "r")) {
    char buf[256];
    if (std::fgets(buf, sizeof buf, f)) out = buf;
    ::pclose(f);
  }
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  return out;
}

std::vector<PeerProgram> read_peers(const std::string& manifest) {
  std::vector<PeerProgram> peers;
  if (manifest.empty()) return peers;
  std::ifstream in(manifest);
  std::string line;
  while (std::getline(in, line)) {
    const auto a = line.find('|'), b = line.find('|', a == std::string::npos ? a : a + 1);
    if (a == std::string::npos || b == std::string::npos) continue;
    PeerProgram p{line.substr(0, a), line.substr(b + 1), {}, {}};
    std::stringstream ops(line.substr(a + 1, b - a - 1));
    for (std::string op; std::getline(ops, op, ',');) p.ops.push_back(op);
    if (!std::filesystem::exists(p.program)) continue;
    p.version = program_version(p.program);
    peers.push_back(std::move(p));
  }
  return peers;
}

// Everything the page and the summary show.
struct ReportData {
  unsigned jobs = 1;
  std::vector<OpResult> results;
  std::vector<LibraryResult> libraries;
  std::vector<MapPanel> maps;
  std::vector<FilterStats> filter_stats;
  double seconds = 0;
};

void check_options(const ReportOptions& o) {
  if (!std::isfinite(o.budget_seconds) || o.budget_seconds <= 0 || o.budget_seconds > 7 * 24 * 3600)
    throw Error(ErrorCode::bad_argument, "--budget must be a number of seconds greater than 0 (and at most a week)");
}

// One campaign of the report: `seconds` of the budget, one failure kept per (kernel, tag).
CampaignResult report_campaign(const Op& op, const std::string& kernels, double seconds, std::vector<std::size_t> families,
                               const std::string& label, const ReportOptions& o, unsigned jobs, Clock::time_point start) {
  CampaignConfig cfg;
  cfg.op = &op;
  cfg.kernels = parse_kernel_list(kernels);
  cfg.families = std::move(families);
  cfg.cases = 200000000;  // the budget decides
  cfg.seed = o.seed;
  cfg.jobs = jobs;
  cfg.time_budget_seconds = seconds;
  cfg.keep_failures = 1;
  cfg.stop = &stop_requested();
  ProgressBar bar(label);
  cfg.progress = [&](std::uint64_t, std::uint64_t) {
    const double t = seconds_since(start);
    bar.update(static_cast<std::uint64_t>(std::min(t, o.budget_seconds) * 1000), static_cast<std::uint64_t>(o.budget_seconds * 1000));
  };
  CampaignResult r = run_campaign(cfg);
  bar.finish();
  return r;
}

// An op's share of the budget: 45 % to the fast kernels, 25 % to the slow ones, 30 % to
// the precision sweep (on the op's non-random families, where precision matters).
// The implicit kernel joins the fast ones on the ops that answer it (Op::supports_kernel):
// its row is the catalogue's evidence that it equals exact.
OpResult measure_op(const Op& op, double per_op, const ReportOptions& o, unsigned jobs, Clock::time_point start) {
  std::string fast = kFastKernels;
  if (op.supports_kernel(parse_kernel("implicit"))) fast += ",implicit";
  OpResult res{&op, report_campaign(op, fast, per_op * 0.45, {}, "report " + op.name(), o, jobs, start), {}};
  res.main.add_kernel_rows(report_campaign(op, kSlowKernels, per_op * 0.25, {}, "report " + op.name(), o, jobs, start));
  std::string sweep_kernels;
  for (int b : kSweepBits) {
    if (!sweep_kernels.empty()) sweep_kernels.push_back(',');
    sweep_kernels.append("mpfr:").append(std::to_string(b));
  }
  std::vector<std::size_t> sweep_families;
  for (std::size_t f = 1; f < op.families().size(); ++f) sweep_families.push_back(f);
  res.sweep = report_campaign(op, sweep_kernels, per_op * 0.30, sweep_families, "sweep " + op.name(), o, jobs, start);
  return res;
}

// Whether the op can judge an external subject's answer (ops written as specs can; the
// others' judge_answer is an internal error).
bool judges_answers(const Op& op) {
  std::vector<double> c(op.case_size(), 0.0);
  try {
    op.judge_answer(c.data(), json{{"error", "internal"}}, json{{"error", "degenerate"}});
    return true;
  } catch (const Error& e) {
    return e.code() != ErrorCode::internal;
  }
}

// The op's peers on the first `cases` cases of the kernels' campaign (same seed, same case
// indices), within `seconds`. An op whose judge cannot take external answers yet (not a
// spec) is noted, not measured.
void measure_library(LibraryResult& lib, std::uint64_t cases, double seconds, const ReportOptions& o, Clock::time_point start) {
  std::vector<std::unique_ptr<Subject>> subjects;
  CampaignConfig cfg;
  cfg.op = lib.op;
  for (const auto& p : lib.peers) {
    SubjectOptions so;
    so.command = shell_quote(p.program);
    so.name = p.name;
    subjects.push_back(std::make_unique<Subject>(so));
    cfg.subjects.push_back(subjects.back().get());
  }
  cfg.cases = std::max<std::uint64_t>(cases, 1);
  cfg.seed = o.seed;
  cfg.time_budget_seconds = seconds;
  cfg.keep_failures = 1;
  cfg.stop = &stop_requested();
  ProgressBar bar("libraries " + lib.op->name());
  cfg.progress = [&](std::uint64_t, std::uint64_t) {
    const double t = seconds_since(start);
    bar.update(static_cast<std::uint64_t>(std::min(t, o.budget_seconds) * 1000), static_cast<std::uint64_t>(o.budget_seconds * 1000));
  };
  try {
    lib.result = run_campaign(cfg);
  } catch (const Error& e) {
    lib.note = e.code() == ErrorCode::internal ? "not measured yet: the op's judge does not take external answers (it is not a spec yet)"
                                               : std::string("not measured: ") + e.what();
  }
  bar.finish();
}

ReportData measure(const ReportOptions& o) {
  const auto start = Clock::now();
  ReportData d;
  d.jobs = o.jobs == 0 ? std::max(1u, std::thread::hardware_concurrency()) : o.jobs;
  const auto& all_ops = ops();
  const std::vector<PeerProgram> peers = read_peers(o.peers_manifest);
  for (const auto& op : all_ops) {
    LibraryResult lib{op.get(), {}, std::nullopt, {}};
    for (const auto& p : peers)
      if (std::find(p.ops.begin(), p.ops.end(), op->name()) != p.ops.end()) lib.peers.push_back(p);
    if (!lib.peers.empty()) d.libraries.push_back(std::move(lib));
  }
  // The libraries get a tenth of the budget, shared by the ops they answer whose judge takes
  // external answers (the others are listed as not measured).
  std::size_t measurable = 0;
  for (auto& lib : d.libraries) {
    if (judges_answers(*lib.op)) ++measurable;
    else lib.note = "not measured yet: the op's judge does not take external answers (it is not a spec yet)";
  }
  const double library_share = measurable == 0 ? 0.0 : 0.1;
  const double per_op = o.budget_seconds * 0.92 * (1 - library_share) / static_cast<double>(all_ops.size());
  for (const auto& op : all_ops) {
    d.results.push_back(measure_op(*op, per_op, o, d.jobs, start));
    if (stop_requested().load()) break;
  }
  for (auto& lib : d.libraries) {
    const auto it = std::find_if(d.results.begin(), d.results.end(), [&](const OpResult& r) { return r.op == lib.op; });
    if (it == d.results.end() || stop_requested().load()) break;
    if (lib.note.empty())
      measure_library(lib, it->main.cases_run, o.budget_seconds * 0.92 * library_share / static_cast<double>(measurable), o, start);
  }
  d.maps = {map_panel(FloatKernel{}, 0x1p-24, "2^-24"), map_panel(DoubleKernel{}, 0x1p-53, "2^-53"),
            map_panel(FilteredKernel{}, 0x1p-53, "2^-53")};
  d.filter_stats = orient2d_filter_stats(o.seed);
  d.seconds = seconds_since(start);
  return d;
}

void print_summary(std::ostream& out, const ReportData& d, const ReportOptions& o) {
  out << "sightline report: " << d.results.size() << " ops, budget " << o.budget_seconds << " s, " << std::fixed << std::setprecision(1)
      << d.seconds << " s\n";
  out << "rate of failing cases (any tag) per kernel and input family, 95% interval\n";
  for (const auto& res : d.results) {
    const auto& r = res.main;
    out << "\n" << r.op << "\n";
    out << std::left << std::setw(14) << "  kernel";
    for (const auto& f : r.family_names) out << std::setw(36) << f;
    out << "\n";
    for (std::size_t k = 0; k < r.kernel_names.size(); ++k) {
      out << "  " << std::setw(12) << r.kernel_names[k];
      for (std::size_t f = 0; f < r.family_names.size(); ++f) {
        const auto& c = r.counts[k][f];
        const Interval iv = wilson95(c.failing, c.cases);
        std::ostringstream cell;
        cell << percent(iv.rate) << " [" << percent(iv.low) << ", " << percent(iv.high) << "] n=" << c.cases;
        out << std::setw(36) << cell.str();
      }
      out << "\n";
    }
  }
  for (const auto& lib : d.libraries) {
    out << "\nlibraries on " << lib.op->name() << ":";
    for (const auto& p : lib.peers) out << " " << p.name << " (" << p.version << ")";
    out << "\n";
    if (!lib.result) {
      out << "  " << lib.note << "\n";
      continue;
    }
    for (std::size_t k = 0; k < lib.result->kernel_names.size(); ++k) {
      std::uint64_t n = 0, failing = 0;
      for (const auto& c : lib.result->counts[k]) n += c.cases, failing += c.failing;
      const Interval iv = wilson95(failing, n);
      out << "  " << std::left << std::setw(16) << lib.result->kernel_names[k] << percent(iv.rate) << " [" << percent(iv.low) << ", "
          << percent(iv.high) << "] failing, n=" << n << "\n";
    }
  }
  out << std::right;
  for (const auto& m : d.maps) out << "orientation map " << m.kernel << " (step " << m.step << "): " << m.wrong << " of 65536 cells wrong\n";
}

std::string page_header(const ReportData& d, const ReportOptions& o) {
  std::ostringstream h;
  const std::time_t now = std::time(nullptr);
  char date[64];
  std::strftime(date, sizeof date, "%Y-%m-%d %H:%M UTC", std::gmtime(&now));
  h << "<!DOCTYPE html><html lang=\"en\"><head><meta charset=\"utf-8\"><title>sightline report</title><style>" << kStyle
    << "</style></head><body>";
  h << "<h1>sightline: precision failure modes</h1><p class=\"meta\">Generated " << date << " by <code>"
    << html_escape(o.command_line.empty() ? "sightline report" : o.command_line) << "</code>; budget " << o.budget_seconds << " s, "
    << d.jobs << " jobs, seed " << o.seed << ", " << std::fixed << std::setprecision(1) << d.seconds << " s in all.</p>";
  return h.str();
}

// The picture the page opens with.
std::string heat_map_section(const ReportData& d) {
  std::vector<const CampaignResult*> mains;
  for (const auto& res : d.results) mains.push_back(&res.main);
  return "<figure id=\"heat-map\" class=\"heat\">" + failure_heat_map(mains) +
         "<figcaption>The rate of failing cases (any failure tag, all input families) of each op under each kernel. "
         "Green: no case failed; hatched: not run.</figcaption></figure>";
}

std::string introduction() {
  return "<p>Every op is run on the same float-representable inputs under each kernel and compared with the exact answer "
         "(the <code>filtered</code> kernel, itself checked against <code>exact</code>). Rates are of failing cases, with 95% "
         "Wilson intervals; hover a cell for the counts. Each op has its own input families (named in its tables); for the "
         "predicates they are <b>random</b> (uniform coordinates), <b>degenerate</b> (exactly collinear, coplanar, orthogonal or "
         "equidistant) and <b>near-degenerate</b> (those moved by 1 to 4 float ulps), all but random scaled by 2<sup>s</sup>, s in "
         "[-60, 60]. Ops that construct geometry (clipping, rays, BSP trees) are compared with the <code>exact</code> kernel.</p>";
}

// Each op has its own input families: a header row per op names them.
std::string summary_section(const ReportData& d) {
  std::ostringstream h;
  h << "<h2>Summary</h2><table>";
  for (const auto& res : d.results) {
    const auto& r = res.main;
    h << "<tr><th class=\"k\">op</th><th class=\"k\">kernel</th>";
    for (const auto& f : r.family_names) h << "<th>" << f << "</th>";
    h << "</tr>";
    for (std::size_t k = 0; k < r.kernel_names.size(); ++k) {
      h << "<tr><td class=\"k\"><a href=\"#op-" << r.op << "\">" << r.op << "</a></td><td class=\"k\">" << r.kernel_names[k] << "</td>";
      for (std::size_t f = 0; f < r.family_names.size(); ++f) h << rate_cell(r.counts[k][f].failing, r.counts[k][f].cases);
      h << "</tr>";
    }
  }
  h << "</table>";
  return h.str();
}

std::string op_sections(const ReportData& d) {
  std::ostringstream h;
  std::string section;
  for (const auto& res : d.results) {
    if (res.op->section() != section) {
      section = res.op->section();
      h << "<h2>" << html_escape(section) << "</h2>";
    }
    h << "<h3 id=\"op-" << res.op->name() << "\">" << res.op->name() << "</h3><p>" << html_escape(res.op->summary()) << "</p>";
    h << counts_table(res.main);
    h << "<h4>Minimal counterexamples</h4>" << counterexamples_html(*res.op, res.main);
    h << "<h4>Precision sweep</h4><p>Failing cases on degenerate inputs against the mantissa width N of <code>mpfr:N</code> "
         "(inputs are rounded to N bits too, so below 24 bits the geometry itself moves). "
      << html_escape(sweep_threshold_text(res.sweep)) << "</p>" << sweep_chart(res.sweep);
  }
  return h.str();
}

std::string orientation_maps_section(const ReportData& d) {
  std::ostringstream h;
  h << "<h2>Orientation maps</h2><p>The sign of orient2d(p, q, r) for q = (12, 12), r = (24, 24) and p = (0.5 + X·step, "
       "0.5 + Y·step), X, Y in 0..255 (Kettner, Mehlhorn, Pion, Schirra, Yap 2008): blue left, yellow right, black on the "
       "line. Exactly, the diagonal y = x splits the grid.</p><div class=\"maps\">";
  for (const auto& m : d.maps)
    h << "<figure><img width=\"512\" height=\"512\" alt=\"orientation map " << m.kernel << "\" src=\"data:image/png;base64,"
      << m.png_base64 << "\"><figcaption><b>" << m.kernel << "</b>, step " << m.step << ": " << m.wrong
      << " of 65,536 cells wrong</figcaption></figure>";
  h << "</div>";
  return h.str();
}

std::string filter_section(const ReportData& d) {
  std::ostringstream h;
  h << "<h2>The filter at work</h2><p>How often the <code>filtered</code> kernel's floating-point filter could not decide "
       "orient2d and fell back to exact arithmetic (20,000 cases per family):</p><table><tr><th class=\"k\">inputs</th>"
       "<th>stack expansions</th><th>GMP</th></tr>";
  for (const auto& fs : d.filter_stats)
    h << "<tr><td class=\"k\">" << fs.family << "</td><td>" << percent(static_cast<double>(fs.expansion) / fs.calls) << "</td><td>"
      << percent(static_cast<double>(fs.gmp) / fs.calls) << "</td></tr>";
  h << "</table>";
  return h.str();
}

std::string failure_modes_section() {
  std::ostringstream h;
  h << "<h2>Failure modes</h2><table><tr><th class=\"k\">tag</th><th class=\"k\">meaning</th><th class=\"k\">how to avoid it</th></tr>";
  for (const auto& t : tags::all)
    h << "<tr><td class=\"k\"><code>" << t.id << "</code></td><td class=\"k\">" << html_escape(std::string(t.meaning))
      << "</td><td class=\"k\">" << html_escape(std::string(t.avoid)) << "</td></tr>";
  h << "</table>";
  return h.str();
}

// The markdown of `sightline coverage` as HTML: "### " headings, "|" table rows (the
// "|---|" rule dropped, the first row as headers), other lines as paragraphs, `code` spans.
std::string markdown_tables_html(const std::string& md) {
  auto inline_html = [](const std::string& text) {
    std::string out, e = html_escape(text);
    bool open = false;
    for (char c : e) {
      if (c == '`') {
        out += open ? "</code>" : "<code>";
        open = !open;
      } else {
        out += c;
      }
    }
    return open ? out + "</code>" : out;
  };
  std::ostringstream h;
  std::istringstream lines(md);
  std::string line;
  bool in_table = false, header = false;
  while (std::getline(lines, line)) {
    const bool row = !line.empty() && line[0] == '|';
    if (in_table && !row) h << "</table>", in_table = false;
    if (row) {
      if (line.find("---") != std::string::npos && line.find_first_not_of("|-: ") == std::string::npos) continue;
      if (!in_table) h << "<table>", in_table = true, header = true;
      h << "<tr>";
      std::size_t start = 1;
      for (std::size_t bar; (bar = line.find('|', start)) != std::string::npos; start = bar + 1) {
        std::string cell = line.substr(start, bar - start);
        cell.erase(0, cell.find_first_not_of(' '));
        cell.erase(cell.find_last_not_of(' ') + 1);
        h << (header ? "<th class=\"k\">" : "<td class=\"k\">") << inline_html(cell) << (header ? "</th>" : "</td>");
      }
      h << "</tr>";
      header = false;
    } else if (line.rfind("### ", 0) == 0) {
      h << "<h3>" << inline_html(line.substr(4)) << "</h3>";
    } else if (!line.empty()) {
      h << "<p>" << inline_html(line) << "</p>";
    }
  }
  if (in_table) h << "</table>";
  return h.str();
}

// The sampling schemes measured against exact coverage (docs/coverage.md), with as many
// cases as the budget affords (the full tables: sightline coverage).
std::string coverage_section(const ReportOptions& o) {
  CoverageTableOptions c;
  c.edges = static_cast<std::uint64_t>(std::clamp(o.budget_seconds * 8, 40.0, 4000.0));
  c.fans = static_cast<std::uint64_t>(std::clamp(o.budget_seconds * 4, 20.0, 2000.0));
  c.seed = o.seed;
  return "<h2 id=\"coverage-schemes\">Coverage schemes</h2>" + markdown_tables_html(coverage_tables(c));
}

// Z-fighting per encoding (docs/depth.md): two planes about 100 units away, tilted against
// each other by 10^-4 per unit so that they cross along the picture's vertical midline, drawn
// through each encoding (in unorm24, w in float32: unorm cannot hold distances) with near 0.1
// and far 1000, coverage by filtered, the depth exact before the format rounds it (the
// storage error that the encoding and format decide); magenta where the winner differs
// from the exact first hit through the pixel centre.
std::string zfighting_section() {
  const int w = 96, h = 64;
  const raster_camera::Frame frame = raster_camera::frame({0, 0, 0}, {0, 0, -1}, {0, 1, 0}, 30, w, h);
  auto plane = [](double slope) {
    std::vector<std::array<double, 3>> t;
    for (const auto& [x, y] : {std::pair{-60.0, -60.0}, std::pair{60.0, -60.0}, std::pair{0.0, 80.0}}) t.push_back({x, y, -100 - slope * x});
    return t;
  };
  const std::vector<std::vector<std::array<double, 3>>> polygons = {plane(1e-4), plane(-1e-4)};
  std::ostringstream hs;
  hs << "<h2 id=\"z-fighting\">Z-fighting per encoding</h2><p>Two planes 100 units away crossing along the vertical midline at a "
        "relative angle of 2&middot;10<sup>-4</sup>, drawn through each encoding's depth test (format unorm24; <code>w</code> in float32) "
        "with near 0.1 and far 1000, the depth computed exactly and rounded into the format (storage error only) and filtered coverage: blue and orange are the two planes, magenta the "
        "pixels whose winner differs from the exact first hit through the pixel centre (<code>sightline render --zbuffer E:F "
        "--zfight-map</code> draws the same for a mesh; docs/depth.md).</p><div>";
  for (std::size_t e = 0; e < depth_encoding_names.size(); ++e) {
    const auto encoding = static_cast<DepthEncoding>(e);
    const DepthFormat format = encoding == DepthEncoding::w ? DepthFormat::float32 : DepthFormat::unorm24;
    const ZbufferPicture p = zbuffer_picture(polygons, frame, encoding, format, mpq_class(1, 10), mpq_class(1000), parse_kernel("filtered"), true, true);
    RgbImage image(w, h);
    std::size_t differing = 0;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const std::size_t i = static_cast<std::size_t>(y) * w + static_cast<std::size_t>(x);
        const bool wrong = (*p.exact)[i] != p.ids[i];
        differing += wrong;
        image.set(x, y, wrong ? 0xff00ffu : p.ids[i] == 0 ? 0x4a7fd0u : p.ids[i] == 1 ? 0xe0903au : 0xffffffu);
      }
    hs << "<figure style=\"display:inline-block;margin:4px\"><img alt=\"" << depth_encoding_names[e] << "\" width=\"192\" src=\"data:image/png;base64,"
       << base64(encode_png(image)) << "\"><figcaption><code>" << depth_encoding_names[e] << ":" << (format == DepthFormat::float32 ? "float32" : "unorm24")
       << "</code>: " << differing << " of " << w * h << " pixels differ</figcaption></figure>";
  }
  hs << "</div>";
  return hs.str();
}

// Widely used libraries as subjects (docs/peers.md): each op's peers on the kernels' cases.
std::string libraries_section(const ReportData& d, const ReportOptions& o) {
  std::ostringstream h;
  h << "<h2>Libraries</h2><p>Widely used libraries, each wrapped in a peer program (<code>peers/</code>, docs/peers.md) that "
       "answers eval requests, judged like the kernels on the first cases of the same campaign (seed "
    << o.seed << "). Rates are of failing cases with their 95% intervals; a peer may refuse a subject outside its library's "
                 "preconditions (clip2d: a polygon that is not simple), which passes exactly when the precondition fails.</p>";
  if (d.libraries.empty()) return h.str() + "<p>No peer was built (they are built when their Debian packages are present).</p>";
  for (const auto& lib : d.libraries) {
    h << "<h3>" << html_escape(lib.op->name()) << "</h3><ul>";
    for (const auto& p : lib.peers) h << "<li><b>" << html_escape(p.name) << "</b>: " << html_escape(p.version) << " (<code>" << html_escape(p.program) << "</code>)</li>";
    h << "</ul>";
    if (!lib.result) {
      h << "<p>" << html_escape(lib.note) << "</p>";
      continue;
    }
    const CampaignResult& r = *lib.result;
    h << counts_table(r);
    for (const auto& m : r.minimal) {
      const PeerProgram& p = lib.peers.at(m.kernel);
      const json request = lib.op->case_request(m.input.data());
      h << "<div class=\"cx\">" << lib.op->answer_picture(m.input.data(), m.answer, p.name, 260, 170) << "<div><b>" << r.tag_names[m.tag]
        << "</b> from <b>" << html_escape(p.name) << "</b> (" << r.family_names[m.family] << " input; " << html_escape(tag_meaning(r.tag_names[m.tag]))
        << ")<pre>" << html_escape(request.dump()) << "</pre><div>answer " << html_escape(m.answer.dump()) << ", exact "
        << html_escape(lib.op->reference_answer(m.input.data()).dump()) << "</div>";
      if (!m.detail.empty()) h << "<div>" << html_escape(m.detail) << "</div>";
      h << "<div>reproduce: <pre>echo " << html_escape(shell_quote(request.dump())) << " | " << html_escape(shell_quote(p.program)) << "</pre></div></div></div>";
    }
  }
  return h.str();
}

std::string page_html(const ReportData& d, const ReportOptions& o) {
  return page_header(d, o) + heat_map_section(d) + introduction() + summary_section(d) + op_sections(d) + libraries_section(d, o) +
         orientation_maps_section(d) + filter_section(d) + coverage_section(o) + zfighting_section() + failure_modes_section() + kRenderCheck + "</body></html>\n";
}

void write_text_file(const std::string& path, const std::string& text) {
  std::ofstream f(path);
  if (!f || !(f << text)) throw Error(ErrorCode::io_error, "cannot write " + path);
  std::cout << "wrote " << path << "\n";
}

}  // namespace

std::string ReportOptions::default_peers_manifest() {
#ifdef SIGHTLINE_PEERS_MANIFEST
  return SIGHTLINE_PEERS_MANIFEST;
#else
  return {};
#endif
}

int run_report(const ReportOptions& o) {
  check_options(o);
  prepare_output_directory(o.out);
  const ReportData d = measure(o);
  print_summary(std::cout, d, o);
  write_text_file((std::filesystem::path(o.out) / "index.html").string(), page_html(d, o));
  if (!o.markdown.empty()) write_text_file(o.markdown, failure_catalogue(d.results, o, d.seconds));
  return 0;
}

}  // namespace sightline
