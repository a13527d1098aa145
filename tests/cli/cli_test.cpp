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
  EXPECT_EQ(answers[3]["kernels"].size(), 7u);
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
    EXPECT_NE(r.status, 0) << args;
    EXPECT_NE(r.out.find(message), std::string::npos) << args << " -> " << r.out;
  }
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
  const std::string md = read_file(dir / "failure-modes.md");
  for (const char* tag : {"sign-flip", "false-zero", "false-nonzero", "non-finite"}) EXPECT_NE(md.find(tag), std::string::npos);
  EXPECT_NE(md.find("sightline eval"), std::string::npos);
}

}  // namespace
}  // namespace sightline::test
