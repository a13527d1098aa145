// The report page opened in a real browser (headless Chromium): it must render every
// picture; the page's own check sets data-rendered="ok" on <body>.
#include <gtest/gtest.h>

#include "run.hpp"

namespace sightline::test {
namespace {

TEST(ReportInBrowser, RendersWithoutErrors) {
  const auto dir = temp_dir("browser");
  const ProcessResult r = run(std::string(SIGHTLINE_CLI) + " report --budget 4 --out " + dir.string());
  ASSERT_EQ(r.status, 0) << r.out;
  const std::string flags = " --headless --no-sandbox --disable-gpu --no-first-run --disable-background-networking "
                            "--disable-component-update --disable-sync --disable-quic --user-data-dir=" +
                            (dir / "profile").string() + " --virtual-time-budget=5000 ";
  const std::string url = "file://" + (dir / "index.html").string();
  const ProcessResult dom = run(std::string(CHROMIUM) + flags + "--dump-dom " + url);
  EXPECT_NE(dom.out.find("data-rendered=\"ok\""), std::string::npos) << dom.out.substr(0, 2000);
  const ProcessResult shot = run(std::string(CHROMIUM) + flags + "--window-size=1200,2400 --screenshot=" + (dir / "shot.png").string() + " " + url);
  ASSERT_TRUE(std::filesystem::exists(dir / "shot.png")) << shot.out;
  EXPECT_GT(std::filesystem::file_size(dir / "shot.png"), 20000u);  // not a blank page
}

}  // namespace
}  // namespace sightline::test
