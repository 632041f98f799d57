// `librarian report` as a user runs it, and its page in a headless browser.

#include "librarian/app/report_command.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "librarian/common/error.h"
#include "support/paths.h"
#include "support/run_command.h"

namespace librarian::app {
namespace {

using ::testing::HasSubstr;
using testing::run_librarian;
using testing::run_program;
using testing::TempDir;

// rows as `librarian batch` writes them: grasps of two scenes (held, failed, timed out) and reads
std::vector<nlohmann::json> batch_rows() {
  std::vector<nlohmann::json> rows;
  for (int i = 0; i < 12; ++i) {
    const bool held = i % 4 != 3;
    const double width = 1.5 + 0.4 * i;
    nlohmann::json result = {{"success", held},
                             {"time_s", 4.0 + 1.6 * width},
                             {"book_width_cm", width},
                             {"failure", held ? "none" : "pads_slipped"},
                             {"reason", held ? "" : "the <pads> slipped"}};
    rows.push_back(
        {{"key", "grasp|scenes/s" + std::to_string(i % 2) + ".yaml|" + std::to_string(i) + "|B" + std::to_string(i)},
         {"kind", "grasp"},
         {"scene", "scenes/s" + std::to_string(i % 2) + ".yaml"},
         {"seed", i},
         {"index", i},
         {"episodes", 15},
         {"wall_s", 20.0 + i},
         {"success", held},
         {"result", result}});
  }
  rows.push_back({{"key", "grasp|default|99|B99"},
                  {"kind", "grasp"},
                  {"scene", "default"},
                  {"index", 12},
                  {"episodes", 15},
                  {"wall_s", 900.0},
                  {"success", false},
                  {"failure", "timeout"},
                  {"result", nullptr}});
  for (int i = 13; i < 15; ++i) {
    rows.push_back({{"key", "read|default|" + std::to_string(i) + "|"},
                    {"kind", "read"},
                    {"scene", "default"},
                    {"index", i},
                    {"episodes", 15},
                    {"wall_s", 5.0},
                    {"success", true},
                    {"result", {{"ocr", {{"as_read", {{"labels", 10}, {"read_fully", 0.9}}}}}}}});
  }
  return rows;
}

std::filesystem::path write_rows(const std::filesystem::path& file, const std::vector<nlohmann::json>& rows) {
  std::ofstream out(file);
  for (const nlohmann::json& row : rows) out << row.dump() << "\n";
  return file;
}

TEST(ReportCommandTest, WritesEveryPlotThatHasDataAndAPageNamingThem) {
  TempDir dir("report_plots");
  const BatchReport report = write_batch_report(batch_rows(), dir.path() / "report", {"results.jsonl"});
  ASSERT_EQ(report.plots.size(), 6u);
  for (const auto& plot : report.plots) {
    const cv::Mat image = cv::imread(plot.string());
    ASSERT_FALSE(image.empty()) << plot;
    EXPECT_EQ(image.cols, 800) << plot;
    EXPECT_GE(image.rows, 300) << plot;  // the rates' plots grow with their categories
  }
  std::ifstream in(report.page);
  const std::string page((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (const auto& plot : report.plots) EXPECT_THAT(page, HasSubstr("src=\"" + plot.filename().string() + "\""));
  // the summary by kind and scene, and the failures with their reasons, escaped
  EXPECT_THAT(page, HasSubstr("<td>grasp</td><td>scenes/s0.yaml</td><td>6</td><td>6</td>"));
  EXPECT_THAT(page, HasSubstr("timeout"));
  EXPECT_THAT(page, HasSubstr("the &lt;pads&gt; slipped"));
}

TEST(ReportCommandTest, PlotsWithoutDataAreLeftOut) {
  TempDir dir("report_reads_only");
  std::vector<nlohmann::json> reads;
  for (const nlohmann::json& row : batch_rows())
    if (row["kind"] == "read") reads.push_back(row);
  const BatchReport report = write_batch_report(reads, dir.path(), {"reads.jsonl"});
  std::vector<std::string> names;
  for (const auto& plot : report.plots) names.push_back(plot.filename().string());
  EXPECT_THAT(names, ::testing::ElementsAre("success_by_scene.png", "labels_read_by_scene.png", "wall_time.png"));
  EXPECT_THROW(write_batch_report({}, dir.path(), {}), InputError);
}

TEST(ReportCommandTest, TheCommandNamesAnEpisodeInTwoFilesAndABadLine) {
  TempDir dir("report_errors");
  const auto rows = batch_rows();
  const auto a = write_rows(dir.path() / "a.jsonl", rows);
  const auto b = write_rows(dir.path() / "b.jsonl", {rows.front()});
  const auto twice = run_librarian("report " + a.string() + " " + b.string() + " --out " + (dir.path() / "r").string());
  EXPECT_EQ(twice.exit_code, 2);
  EXPECT_THAT(twice.stderr_text, HasSubstr("is in " + a.string() + " and in " + b.string()));
  std::ofstream(dir.path() / "bad.jsonl") << rows.front().dump() << "\n{not json\n" << rows.back().dump() << "\n";
  const auto bad =
      run_librarian("report " + (dir.path() / "bad.jsonl").string() + " --out " + (dir.path() / "r").string());
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_THAT(bad.stderr_text, HasSubstr("bad.jsonl:2: not a results row"));
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "r" / "index.html"));
}

// Debian's Chromium, headless, as the machine's notes start it (no network, a fresh profile);
// --virtual-time-budget lets the page's load handler run before the DOM is printed
std::string rendered_dom(const std::filesystem::path& page, const std::filesystem::path& profile) {
  const auto run = run_program("/usr/bin/chromium",
                               "--headless --no-sandbox --disable-gpu --disable-quic --no-first-run "
                               "--disable-background-networking --disable-component-update --disable-sync "
                               "--disable-dev-shm-usage --user-data-dir=" +
                                   profile.string() + " --virtual-time-budget=10000 --dump-dom file://" +
                                   std::filesystem::absolute(page).string());
  EXPECT_EQ(run.exit_code, 0) << run.stderr_text;
  return run.stdout_text;
}

TEST(ReportCommandTest, TheHeadlessBrowserShowsEveryPlot) {
  ASSERT_TRUE(std::filesystem::exists("/usr/bin/chromium")) << "scripts/setup installs chromium for this test";
  TempDir dir("report_browser");
  const auto results = write_rows(dir.path() / "results.jsonl", batch_rows());
  const auto run = run_librarian("report " + results.string() + " --out " + (dir.path() / "report").string());
  ASSERT_EQ(run.exit_code, 0) << run.stderr_text;
  EXPECT_THAT(run.stdout_text, HasSubstr("(6 plots)"));
  const std::string dom = rendered_dom(dir.path() / "report" / "index.html", dir.path() / "profile");
  EXPECT_THAT(dom, HasSubstr("data-plots-shown=\"6 of 6\""));
  EXPECT_THAT(dom, HasSubstr("Plots: 6 of 6 shown."));
  // and a page whose plot is missing says so: the check can fail
  std::filesystem::remove(dir.path() / "report" / "wall_time.png");
  EXPECT_THAT(rendered_dom(dir.path() / "report" / "index.html", dir.path() / "profile2"),
              HasSubstr("data-plots-shown=\"5 of 6\""));
}

}  // namespace
}  // namespace librarian::app
