// cli/: the sightline command as a process.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "run.hpp"

using nlohmann::json;

namespace sightline::test {
namespace {

const std::string cli = SIGHTLINE_CLI;

TEST(Cli, EvalAnswersEveryLineAndExitsZero) {
  const auto dir = temp_dir("eval");
  {
    std::ofstream f(dir / "in.jsonl");
    f << R"({"op":"orient2d","kernel":"double","points":[[0,0],[1,0],[0,1]],"id":1})" << "\n"
      << "this is not json\n"
      << R"({"op":"orient2d","points":[["nan",0],[1,1],[2,2]]})" << "\n"
      << R"({"op":"kernels"})" << "\n";
  }
  const ProcessResult r = run(cli + " eval < " + (dir / "in.jsonl").string());
  EXPECT_EQ(r.status, 0);
  std::istringstream lines(r.out);
  std::string line;
  std::vector<nlohmann::json> answers;
  while (std::getline(lines, line)) answers.push_back(nlohmann::json::parse(line));
  ASSERT_EQ(answers.size(), 4u) << r.out;
  EXPECT_EQ(answers[0]["sign"], 1);
  EXPECT_EQ(answers[0]["id"], 1);
  EXPECT_EQ(answers[1]["error"]["code"], "invalid_json");
  EXPECT_EQ(answers[2]["error"]["code"], "non_finite");
  EXPECT_EQ(answers[3]["kernels"].size(), 8u);
  EXPECT_FALSE(answers[3].contains("kernel"));  // kernels uses no kernel
}

TEST(Cli, EvalOpensMeshesOnlyUnderAllowedDirectories) {
  const auto dir = temp_dir("allow");
  const auto mesh = dir / "mesh";
  std::filesystem::create_directories(mesh);
  std::ofstream(mesh / "quad.off") << "OFF\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n";
  {
    std::ofstream f(dir / "in.jsonl");
    f << R"({"op":"depth_complexity","scene":{"mesh":")" << (mesh / "quad.off").string() << R"("},"origin":[0.5,0.5,1],"direction":[0,0,-1]})"
      << "\n";
  }
  // Run from a sibling directory: the mesh is outside the current one unless allowed.
  std::filesystem::create_directories(dir / "cwd");
  const std::string in = " < " + (dir / "in.jsonl").string(), cd = "cd " + (dir / "cwd").string() + " && ";
  const auto refused = nlohmann::json::parse(run(cd + cli + " eval" + in).out);
  EXPECT_EQ(refused["error"]["code"], "bad_argument") << refused.dump();
  const ProcessResult r = run(cd + cli + " eval --allow-files " + mesh.string() + " --allow-files /nonexistent-dir" + in);
  EXPECT_EQ(r.status, 0);
  EXPECT_EQ(nlohmann::json::parse(r.out)["count"], 1) << r.out;
}

TEST(Cli, EvalSurvivesBinaryGarbage) {
  const auto dir = temp_dir("garbage");
  {
    std::ofstream f(dir / "in.bin", std::ios::binary);
    std::mt19937 g(5);
    for (int i = 0; i < 20000; ++i) f.put(static_cast<char>(g()));
  }
  const ProcessResult r = run(cli + " eval < " + (dir / "in.bin").string() + " > " + (dir / "out.jsonl").string());
  EXPECT_EQ(r.status, 0) << r.out;
  std::istringstream lines(read_file(dir / "out.jsonl"));
  std::string line;
  int n = 0;
  while (std::getline(lines, line)) {
    const auto a = nlohmann::json::parse(line);  // every answer is a whole JSON line
    EXPECT_FALSE(a["ok"].get<bool>());
    ++n;
  }
  EXPECT_GT(n, 10);
}

TEST(Cli, FuzzFindsDoubleSignFlipsAndNoneForFiltered) {
  const auto dir = temp_dir("fuzz");
  const ProcessResult r = run(cli + " fuzz --op orient2d --kernel double,filtered --cases 200000 --seed 3 --jobs 2 --out " + dir.string());
  ASSERT_EQ(r.status, 0) << r.out;
  const auto summary = nlohmann::json::parse(read_file(dir / "summary.json"));
  std::uint64_t double_flips = 0, filtered_failures = 0;
  const auto tags = summary["tags"].get<std::vector<std::string>>();
  const auto flip = static_cast<std::size_t>(std::find(tags.begin(), tags.end(), "sign-flip") - tags.begin());
  for (const auto& c : summary["counts"]) {
    if (c["kernel"] == "double") double_flips += c["tags"][flip].get<std::uint64_t>();
    if (c["kernel"] == "filtered") filtered_failures += c["failing"].get<std::uint64_t>();
  }
  EXPECT_GT(double_flips, 0u);
  EXPECT_EQ(filtered_failures, 0u);
  // Every failure line is a replayable eval request; replaying it gives the recorded outcome.
  std::istringstream lines(read_file(dir / "failures.jsonl"));
  std::string line;
  ASSERT_TRUE(std::getline(lines, line));
  auto failure = nlohmann::json::parse(line);
  auto request = failure["input"];
  request["kernel"] = failure["kernel"];
  {
    std::ofstream f(dir / "replay.jsonl");
    f << request.dump() << "\n";
  }
  const ProcessResult replay = run(cli + " eval < " + (dir / "replay.jsonl").string());
  auto answer = nlohmann::json::parse(replay.out);
  for (const auto& [key, value] : failure["outcome"].items()) EXPECT_EQ(answer[key], value) << replay.out;
  EXPECT_TRUE(std::filesystem::exists(dir / "minimal.jsonl"));
}

TEST(Cli, FuzzShardsMergeIntoTheWholeRun) {
  const auto a = temp_dir("shard0"), b = temp_dir("shard1"), all = temp_dir("whole"), merged = temp_dir("merged");
  const std::string common = cli + " fuzz --op orient3d --kernel double --cases 30000 --seed 9 --no-shrink ";
  ASSERT_EQ(run(common + "--shard 0/2 --out " + a.string()).status, 0);
  ASSERT_EQ(run(common + "--shard 1/2 --out " + b.string()).status, 0);
  ASSERT_EQ(run(common + "--out " + all.string()).status, 0);
  const ProcessResult m = run(cli + " fuzz merge " + a.string() + " " + b.string() + " --out " + merged.string());
  ASSERT_EQ(m.status, 0) << m.out;
  const auto whole = nlohmann::json::parse(read_file(all / "summary.json"));
  const auto sum = nlohmann::json::parse(read_file(merged / "summary.json"));
  EXPECT_EQ(whole["counts"], sum["counts"]);
  // Only disjoint shards of one campaign merge: not a shard twice, not the whole run with
  // one of its shards (both would count cases twice).
  const ProcessResult twice = run(cli + " fuzz merge " + a.string() + " " + a.string());
  EXPECT_EQ(twice.status, 2);
  EXPECT_NE(twice.out.find("included twice"), std::string::npos) << twice.out;
  const ProcessResult mixed = run(cli + " fuzz merge " + all.string() + " " + b.string());
  EXPECT_EQ(mixed.status, 2);
  EXPECT_NE(mixed.out.find("shard counts differ"), std::string::npos) << mixed.out;
  // --no-shrink keeps the first failure of each kernel and tag as its counterexample.
  EXPECT_FALSE(read_file(all / "minimal.jsonl").empty());
}

TEST(Cli, InterruptStopsCleanlyAndKeepsWhatWasFound) {
  const auto dir = temp_dir("sigint");
  // A campaign far too long to finish; SIGINT after a second must still write the results.
  const ProcessResult r = run("timeout --preserve-status -s INT 1 " + cli + " fuzz --op orient2d --kernel double --cases 100000000000 --jobs 2 --out " +
                              dir.string());
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("interrupted"), std::string::npos) << r.out;
  const auto summary = nlohmann::json::parse(read_file(dir / "summary.json"));
  EXPECT_TRUE(summary["interrupted"].get<bool>());
  EXPECT_GT(summary["cases_run"].get<std::uint64_t>(), 0u);
  EXPECT_TRUE(std::filesystem::exists(dir / "minimal.jsonl"));
}

TEST(Cli, BadArgumentsAreClearErrors) {
  const std::pair<std::string, std::string> cases[] = {
      {" fuzz --op nope --cases 10", "unknown op"},
      {" fuzz --op orient2d --kernel quad --cases 10", "unknown kernel"},
      {" fuzz --op orient2d --cases 10 --shard 3/2", "--shard"},
      {" fuzz --op orient2d --cases 10 --families sideways", "unknown input family"},
      {" fuzz --op orient2d --cases 10 --out /proc/sightline-cannot-write", "cannot create directory"},
      {" report --budget -1 --out /tmp/x", "--budget"},
      {" report --budget soon --out /tmp/x", "--budget"},
      {" report --budget 5 --out /proc/sightline-cannot-write", "cannot create directory"},
      {" fuzz merge /nonexistent-dir", "cannot read"},
  };
  for (const auto& [args, message] : cases) {
    const ProcessResult r = run(cli + args);
    EXPECT_EQ(r.status, 2) << args;
    EXPECT_NE(r.out.find(message), std::string::npos) << args << " -> " << r.out;
  }
}

TEST(Cli, VersionPrintsTheProjectVersion) {
  const ProcessResult r = run(cli + " --version");
  EXPECT_EQ(r.status, 0);
  EXPECT_EQ(r.out, std::string("sightline ") + SIGHTLINE_VERSION + "\n");
}

// Usage errors name what was wrong and exit 2, like every other error (not CLI11's 105-114).
TEST(Cli, UsageErrorsNameTheProblemAndExitTwo) {
  const std::pair<std::string, std::vector<std::string>> cases[] = {
      {" rendr x.off", {"unknown subcommand \"rendr\"", "did you mean render?"}},
      {" render --bogus", {"unknown option \"--bogus\"", "sightline render"}},
      {" render --bogus x.off", {"unknown option \"--bogus\""}},
      {" render a.off b.off", {"unexpected argument \"b.off\""}},
      {" report --budgte 3", {"unknown option \"--budgte\"", "did you mean --budget?"}},
      {" fuzz merge /tmp --nope", {"sightline fuzz merge", "unknown option \"--nope\""}},
      {" --bogus", {"unknown option \"--bogus\""}},
      {"", {"a subcommand is required", "render"}},
      {" render", {"mesh is required"}},
      {" fuzz --op orient2d --cases", {"--cases needs a value"}},
      {" fuzz --op orient2d --cases 0", {"--cases", "\"0\" is not a whole number from 1 to 10^15"}},
      {" fuzz --op orient2d --cases -3", {"--cases", "\"-3\" is not a whole number"}},
      {" fuzz --op orient2d --jobs 99999999999", {"--jobs", "from 0 to 1024"}},
      {" fuzz --op orient2d --seed x", {"--seed"}},
  };
  for (const auto& [args, needles] : cases) {
    const ProcessResult r = run(cli + args);
    EXPECT_EQ(r.status, 2) << args << " -> " << r.out;
    for (const auto& needle : needles) EXPECT_NE(r.out.find(needle), std::string::npos) << args << " -> " << r.out;
    EXPECT_EQ(r.out.find("A subcommand is required"), std::string::npos) << args << " -> " << r.out;
    // Readable numbers: no bound of hundreds of digits.
    EXPECT_LT(r.out.size(), 400u) << args << " -> " << r.out;
  }
  EXPECT_EQ(run(cli + " --help").status, 0);
  EXPECT_EQ(run(cli + " render --help").status, 0);
}

// The op names `sightline kernels` lists.
std::vector<std::string> listed_ops() {
  const ProcessResult r = run(cli + " kernels");
  std::vector<std::string> names;
  std::istringstream lines(r.out.substr(r.out.find("ops:\n") + 5));
  std::string line;
  while (std::getline(lines, line))
    if (line.rfind("  ", 0) == 0) names.push_back(line.substr(2, line.find(' ', 2) - 2));
  return names;
}

// `sightline coverage` prints the scheme tables; Exercise 36.7's exact values are in them.
TEST(Cli, CoverageTablesShowTheExactExercise) {
  const ProcessResult r = run(cli + " coverage --edges 24 --fans 12");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("| x = 1/2 | 1/2, 1/2 | 3/4 | 1/4 |"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("| x = 1/3 | 1/3, 2/3 | 7/9 | 2/9 |"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("correlated masks give 1/2"), std::string::npos) << r.out;
  for (const char* scheme : {"| MSAA 16 |", "| A-buffer |", "| CSAA 16/4 |", "| SSAA rotated grid 16 |"})
    EXPECT_NE(r.out.find(scheme), std::string::npos) << scheme;
}

// A one-second budget still measures every op under every kernel and writes every section.
TEST(Cli, ReportOnATinyBudgetHasEverySection) {
  const auto dir = temp_dir("report-tiny");
  const ProcessResult r = run(cli + " report --budget 1 --out " + dir.string());
  ASSERT_EQ(r.status, 0) << r.out;
  const std::string html = read_file(dir / "index.html");
  const auto ops = listed_ops();
  ASSERT_GT(ops.size(), 5u);
  // The heat map comes first: before any table or other picture.
  const auto heat = html.find("<figure id=\"heat-map\"");
  ASSERT_NE(heat, std::string::npos);
  EXPECT_LT(heat, html.find("<table"));
  EXPECT_LT(heat, html.find("<svg"));
  EXPECT_EQ(html.find("data-cases=\"0\""), std::string::npos) << "a cell of the heat map was not run";
  // The implicit kernel has a column: run where the op takes it, "n/a" where it refuses it.
  EXPECT_NE(html.find("<g data-op=\"clip2d\" data-kernel=\"implicit\" data-cases=\""), std::string::npos);
  EXPECT_NE(html.find("<g data-op=\"raster\" data-kernel=\"implicit\" data-unsupported=\"true\">"), std::string::npos);
  for (const auto& op : ops) {
    EXPECT_NE(html.find("<h3 id=\"op-" + op + "\">"), std::string::npos) << op;
    EXPECT_NE(html.find("<g data-op=\"" + op + "\""), std::string::npos) << op;
    EXPECT_NE(r.out.find("\n" + op + "\n"), std::string::npos) << op;  // in the summary on standard output
  }
  for (const char* needle : {"<h2>Summary</h2>", "<h2>Libraries</h2>", "<h2>Orientation maps</h2>", "<h2>The filter at work</h2>", "<h2>Failure modes</h2>",
                             "<h2 id=\"coverage-schemes\">Coverage schemes</h2>", "<h2 id=\"z-fighting\">Z-fighting per encoding</h2>"})
    EXPECT_NE(html.find(needle), std::string::npos) << needle;
  std::size_t maps = 0;
  for (auto at = html.find("data:image/png;base64,"); at != std::string::npos; at = html.find("data:image/png;base64,", at + 1)) ++maps;
  EXPECT_EQ(maps, 3u + 8u) << "three orientation maps and a z-fighting picture per encoding";
  EXPECT_NE(html.find("</body></html>"), std::string::npos);
}

// The Libraries section runs the manifest's peers on their op's cases: a row per peer, the
// version it reports, the summary line, and a counterexample that reproduces through the peer.
TEST(Cli, ReportMeasuresThePeersOfItsManifest) {
#ifndef SIGHTLINE_TEST_PEER
  GTEST_SKIP() << "the GEOS peer is not built";
#else
  const auto dir = temp_dir("report-peers");
  {
    std::ofstream manifest(dir / "peers.txt");
    manifest << "geos|clip2d|" << SIGHTLINE_TEST_PEER << "\n";
  }
  const ProcessResult r = run(cli + " report --budget 2 --peers " + (dir / "peers.txt").string() + " --out " + dir.string());
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("libraries on clip2d: geos (GEOS 3."), std::string::npos) << r.out;
  const std::string html = read_file(dir / "index.html");
  const auto section = html.find("<h2>Libraries</h2>");
  ASSERT_NE(section, std::string::npos);
  for (const char* needle : {"<h3>clip2d</h3>", "<td class=\"k\">geos</td>", "</b> from <b>geos</b>", "reproduce: <pre>echo "})
    EXPECT_NE(html.find(needle, section), std::string::npos) << needle;
  // Without a manifest there is no library campaign.
  const ProcessResult none = run(cli + " report --budget 1 --peers '' --out " + (dir / "none").string());
  ASSERT_EQ(none.status, 0) << none.out;
  EXPECT_EQ(none.out.find("libraries on"), std::string::npos) << none.out;
#endif
}

TEST(Cli, ReportWritesThePageAndTheCatalogue) {
  const auto dir = temp_dir("report");
  const ProcessResult r = run(cli + " report --budget 6 --out " + dir.string() + " --markdown " + (dir / "failure-modes.md").string());
  ASSERT_EQ(r.status, 0) << r.out;
  const std::string html = read_file(dir / "index.html");
  for (const char* needle : {"<svg", "data:image/png;base64,", "orient2d", "orient3d", "Precision sweep", "Minimal counterexamples",
                             "sign-flip", "| sightline eval"})
    EXPECT_NE(html.find(needle), std::string::npos) << needle;
  EXPECT_NE(r.out.find("orientation map double"), std::string::npos);
  // The z-fighting picture per encoding: two planes whose depths differ by up to 8e-3 at
  // distance 100, where unorm24 resolves about 3e-3 under the hyperbolic encodings (so they
  // tie near the crossing) and 6e-5 under linear (no tie); one picture per encoding.
  EXPECT_NE(html.find("Z-fighting per encoding"), std::string::npos);
  std::size_t pictures = 0;
  for (std::size_t at = html.find("pixels differ</figcaption>"); at != std::string::npos; at = html.find("pixels differ</figcaption>", at + 1)) ++pictures;
  EXPECT_EQ(pictures, 8u);
  EXPECT_NE(html.find("<code>linear:unorm24</code>: 0 of 6144 pixels differ"), std::string::npos);
  EXPECT_NE(html.find("<code>w:float32</code>: 0 of 6144 pixels differ"), std::string::npos);
  EXPECT_EQ(html.find("<code>hyperbolic:unorm24</code>: 0 of"), std::string::npos) << "hyperbolic unorm24 ties near the crossing";
  EXPECT_NE(html.find("<code>hyperbolic:unorm24</code>: "), std::string::npos);
  const std::string md = read_file(dir / "failure-modes.md");
  for (const char* tag : {"sign-flip", "false-zero", "false-nonzero", "non-finite"}) EXPECT_NE(md.find(tag), std::string::npos);
  EXPECT_NE(md.find("sightline eval"), std::string::npos);
  // The rows of zeros: implicit ran beside exact and showed no tag on the ops it supports.
  const auto zeros = md.find("## Kernels with no failure");
  ASSERT_NE(zeros, std::string::npos);
  for (const char* op : {"| clip2d | ", "| bsp_visible | ", "| first_hit | "}) {
    const auto row = md.find(op, zeros);
    ASSERT_NE(row, std::string::npos) << op;
    const std::string line = md.substr(row, md.find('\n', row) - row);
    EXPECT_NE(line.find("implicit ("), std::string::npos) << line;
    EXPECT_NE(line.find("exact ("), std::string::npos) << line;
  }
}

}  // namespace
}  // namespace sightline::test

namespace sightline::test {
namespace {

// sightline depth: the widths it prints against hand-derived ones, the pictures, the errors.
TEST(Cli, DepthAnswersTheOneMillimetreAtTwoKilometresQuestion) {
  const auto dir = temp_dir("depth");
  const ProcessResult r = run(cli + " depth --near 0.1 --far 10000 --at 2000 --step 0.001 --encodings hyperbolic,reversed " +
                              "--formats unorm24,float32 -o " + (dir / "plot.svg").string());
  ASSERT_EQ(r.status, 0) << r.out;
  // hyperbolic: dv/dD = fn/((f - n) D^2) = 2.5e-8 at 2000, a unorm24 cell 1/(2^24 - 1):
  // width 2.39; the width D^2 (f - n)/(f n (2^24 - 1)) is 0.001 at n = 232.9.
  EXPECT_NE(r.out.find("hyperbolic            unorm24       2.39   >= 233"), std::string::npos) << r.out;
  // reversed float32: v = 4.00004e-5, binary32 spacing 2^-38 there, over dv/dD: 1.46e-4,
  // whatever the near plane.
  EXPECT_NE(r.out.find("reversed              float32   0.000146   any"), std::string::npos) << r.out;
  const std::string plot = read_file(dir / "plot.svg");
  std::size_t curves = 0;
  for (std::size_t at = plot.find("<polyline"); at != std::string::npos; at = plot.find("<polyline", at + 1)) ++curves;
  EXPECT_EQ(curves, 4u);
  EXPECT_NE(read_file(dir / "plot-points.svg").find("reversed, toy float"), std::string::npos);
  // z-fighting at a relative separation of 1e-4: reversed float32 resolves a relative step
  // near 2^-23 everywhere, so it never fights; hyperbolic unorm16's step at distance D is
  // about D^2 / (n 65535), beyond 1e-4 D from D = 0.66 on, so most pairs tie.
  const ProcessResult z = run(cli + " depth --near 0.1 --far 1000 --at 100 --zfight 0.0001 --encodings hyperbolic,reversed --formats unorm16,float32");
  ASSERT_EQ(z.status, 0) << z.out;
  EXPECT_NE(z.out.find("reversed              float32   5.82e-06   0% [0, "), std::string::npos) << z.out;
  const auto line = z.out.find("hyperbolic            unorm16");
  ASSERT_NE(line, std::string::npos);
  const auto pct = z.out.find('%', line);
  EXPECT_GT(std::stod(z.out.substr(z.out.rfind(' ', pct) + 1, pct - z.out.rfind(' ', pct) - 1)), 50.0) << z.out;
  EXPECT_EQ(run(cli + " depth --near 1 --far 0.5").status, 2);
  EXPECT_EQ(run(cli + " depth --near 1 --far 5 --encodings reverse").status, 2);
  EXPECT_EQ(run(cli + " depth --far 5").status, 2);
}

}  // namespace
}  // namespace sightline::test
