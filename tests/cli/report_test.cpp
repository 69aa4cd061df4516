// SPDX-License-Identifier: MIT
// stirdem report: one self-contained HTML page (every figure an SVG inside it, no script, no
// other file or network), its figures also as PNG beside it, one run or several side by side;
// and, where Debian's Chromium is installed, the page as a real browser shows it: every figure
// loaded at its size, and a page that is not blank.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <regex>

#include "stirdem/output/html_report.hpp"
#include "support/cli.hpp"

namespace stirdem {
namespace {

namespace fs = std::filesystem;

const char* kShort = " --set run.spin_up_revolutions=1 --set run.sampling_revolutions=2";

// Two short runs of the small mill (the first with its fields and wear), made once.
const fs::path& runs_dir() {
  static const fs::path dir = [] {
    const fs::path d = test::scratch_dir("report_runs");
    const std::string mill = test::example("08_small_pin_mill");
    for (const auto& [name, more] :
         {std::pair<std::string, std::string>{"mu_0.4",
                                              " --set fields.record=true --set "
                                              "wear.record=true"},
          {"mu_0.2", " --set contact.sliding_friction=0.2"}}) {
      const auto r =
          test::run_stirdem("run " + mill + " --out " + (d / name).string() + kShort + more);
      EXPECT_EQ(r.exit_status, 0) << r.output;
    }
    return d;
  }();
  return dir;
}

// The src of every <img> (found by hand: std::regex recurses through a long data URI).
std::vector<std::string> image_sources(const std::string& html) {
  std::vector<std::string> out;
  const std::string src = "src=\"";
  for (std::size_t at = html.find("<img "); at != std::string::npos;
       at = html.find("<img ", at + 1)) {
    const std::size_t begin = html.find(src, at) + src.size();
    out.push_back(html.substr(begin, html.find('"', begin) - begin));
  }
  return out;
}

TEST(Report, OneRunIsOnePageWithItsFiguresInside) {
  const fs::path out = test::scratch_dir("report_one") / "report";
  const auto r = test::run_stirdem("report " + (runs_dir() / "mu_0.4").string() + " --out " +
                                   out.string() + " --lab-log " + STIRDEM_SOURCE_DIR +
                                   "/examples/09_lab_data/mill_log_coarse_5kWht_excerpt.tsv");
  ASSERT_EQ(r.exit_status, 0) << r.output;
  EXPECT_NE(r.output.find("report: " + (out / "report.html").string()), std::string::npos);
  const std::string html = test::read_text(out / "report.html");
  // Self-contained: no script, no link to another file, nothing fetched.
  for (const char* outside : {"<script", "<link", "src=\"http", "src=\"file", "url("})
    EXPECT_EQ(html.find(outside), std::string::npos) << outside;
  // The run's numbers as its summary has them.
  const auto s = nlohmann::json::parse(test::read_text(runs_dir() / "mu_0.4" / "summary.json"));
  EXPECT_NE(html.find(fmt::format("<td>{:.4g} ± {:.2g}</td>", s["power_mean_W"].get<double>(),
                                  s["power_sem_W"].get<double>())),
            std::string::npos);
  EXPECT_NE(html.find(fmt::format("<td>{:.4g}</td>", s["specific_power_W_kg"].get<double>())),
            std::string::npos);
  // Each figure of the report is inside it, byte for byte its SVG; the PNG beside it.
  const std::vector<std::string> sources = image_sources(html);
  std::size_t own = 0;
  for (const char* stem :
       {"power", "ledger", "where", "spectra", "spectra_by_kind", "spectra_by_size", "lab_power"}) {
    SCOPED_TRACE(stem);
    const std::string svg = test::read_text(out / "figures" / (std::string(stem) + ".svg"));
    EXPECT_NE(std::find(sources.begin(), sources.end(), "data:image/svg+xml;base64," + base64(svg)),
              sources.end());
    EXPECT_GT(fs::file_size(out / "figures" / (std::string(stem) + ".png")), 10000u);
    ++own;
  }
  // And the run's field and surface maps (4 fields and 6 surfaces drawn by the run).
  std::size_t maps = 0;
  for (const char* folder : {"fields", "surfaces"})
    for (const auto& e : fs::directory_iterator(runs_dir() / "mu_0.4" / folder))
      maps += e.path().extension() == ".svg" ? 1 : 0;
  EXPECT_GT(maps, 5u);
  EXPECT_EQ(sources.size(), own + maps);
  // The measured power beside the simulated.
  EXPECT_NE(html.find("measured W"), std::string::npos);
  // The figure data: the power of the run, its mean and the band.
  const auto power = nlohmann::json::parse(test::read_text(out / "figures" / "power.json"));
  EXPECT_EQ(power["panels"][0]["series"].size(), 4u);
  EXPECT_EQ(power["panels"][0]["series"][1]["y"][0].get<double>(), s["power_mean_W"].get<double>());
}

TEST(Report, RunsSideBySide) {
  const fs::path out = test::scratch_dir("report_two") / "report";
  const auto r = test::run_stirdem("report " + (runs_dir() / "mu_0.4").string() + " " +
                                   (runs_dir() / "mu_0.2").string() + " --out " + out.string());
  ASSERT_EQ(r.exit_status, 0) << r.output;
  const std::string html = test::read_text(out / "report.html");
  EXPECT_NE(html.find("<th>mu_0.4</th><th>mu_0.2</th>"), std::string::npos);
  const auto ledger = nlohmann::json::parse(test::read_text(out / "figures" / "ledger.json"));
  ASSERT_EQ(ledger["panels"][0]["series"].size(), 2u);
  for (int k = 0; k < 2; ++k) {
    const auto s = nlohmann::json::parse(
        test::read_text(runs_dir() / (k == 0 ? "mu_0.4" : "mu_0.2") / "summary.json"));
    // The bars: the stirrer's power, then each channel, as the run's balance has them.
    EXPECT_EQ(ledger["panels"][0]["series"][k]["y"][0].get<double>(),
              s["energy_balance_W"]["power"].get<double>());
    EXPECT_EQ(ledger["panels"][0]["series"][k]["y"][1].get<double>(),
              s["dissipation_W"]["normal_damping"].get<double>());
  }
  EXPECT_EQ(ledger["panels"][0]["categories"][1].get<std::string>(), "normal_damping");
  // Written again only with --overwrite.
  EXPECT_EQ(
      test::run_stirdem("report " + (runs_dir() / "mu_0.2").string() + " --out " + out.string())
          .exit_status,
      2);
}

TEST(Report, ASweepIsEveryPointByWhatItSet) {
  const fs::path dir = test::scratch_dir("report_sweep");
  fs::create_directories(dir / "sweep");
  std::ofstream(dir / "sweep" / "sweep.csv") << "point\n0\n1\n";
  fs::copy(runs_dir() / "mu_0.4", dir / "sweep" / "point-000", fs::copy_options::recursive);
  fs::copy(runs_dir() / "mu_0.2", dir / "sweep" / "point-001", fs::copy_options::recursive);
  const auto r = test::run_stirdem("report " + (dir / "sweep").string() + " --out " +
                                   (dir / "report").string());
  ASSERT_EQ(r.exit_status, 0) << r.output;
  const std::string html = test::read_text(dir / "report" / "report.html");
  EXPECT_NE(html.find("<th>point-001: run.spin_up_revolutions=1, run.sampling_revolutions=2, "
                      "contact.sliding_friction=0.2</th>"),
            std::string::npos);
}

TEST(Report, BadInputIsOneLine) {
  const fs::path dir = test::scratch_dir("report_bad");
  fs::create_directories(dir / "empty");
  auto r =
      test::run_stirdem("report " + (dir / "empty").string() + " --out " + (dir / "r").string());
  EXPECT_EQ(r.exit_status, 2);
  EXPECT_NE(r.output.find("not a run directory (no summary.json) nor a sweep (no sweep.csv)"),
            std::string::npos)
      << r.output;
  std::ofstream(dir / "empty" / "summary.json") << "{\"complete\": true}";
  r = test::run_stirdem("report " + (dir / "empty").string() + " --out " + (dir / "r").string());
  EXPECT_EQ(r.exit_status, 2);
  EXPECT_NE(r.output.find("not a mill run (no power_mean_W)"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "r"));
}

// The page in Chromium (headless): a page beside it opens the report in a frame and lists each
// image as the browser loaded it; a screenshot shows the page drawn.
TEST(Report, AsABrowserShowsIt) {
  const fs::path chromium = "/usr/bin/chromium";
  if (!fs::exists(chromium)) GTEST_SKIP() << "no " << chromium << " (Debian's chromium)";
  const fs::path dir = test::scratch_dir("report_browser");
  const auto r = test::run_stirdem("report " + (runs_dir() / "mu_0.4").string() + " --out " +
                                   (dir / "report").string());
  ASSERT_EQ(r.exit_status, 0) << r.output;
  const std::size_t images = image_sources(test::read_text(dir / "report" / "report.html")).size();
  std::ofstream(dir / "check.html")
      << "<html><body><pre id=\"result\">not loaded</pre>"
         "<iframe id=\"f\" src=\"report/report.html\" width=\"1200\" height=\"900\"></iframe>"
         "<script>document.getElementById('f').addEventListener('load', function () {"
         "var out = []; this.contentDocument.querySelectorAll('img').forEach(function (i) {"
         "out.push([i.complete, i.naturalWidth, i.naturalHeight]); });"
         "document.getElementById('result').textContent = JSON.stringify(out); });"
         "</script></body></html>\n";
  const std::string flags =
      " --headless --no-sandbox --disable-gpu --hide-scrollbars --allow-file-access-from-files "
      "--virtual-time-budget=10000 ";
  const auto dom = test::run_shell(chromium.string() + flags + "--dump-dom file://" +
                                   (dir / "check.html").string() + " 2>/dev/null");
  const std::smatch m = [&] {
    std::smatch found;
    std::regex_search(dom.output, found, std::regex("<pre id=\"result\">([^<]*)</pre>"));
    return found;
  }();
  ASSERT_FALSE(m.empty()) << dom.output;
  const auto loaded = nlohmann::json::parse(m[1].str());
  ASSERT_EQ(loaded.size(), images) << m[1];
  for (const auto& image : loaded) {
    EXPECT_TRUE(image[0].get<bool>());
    EXPECT_GT(image[1].get<int>(), 300);  // (matplotlib's 7-inch figures: 504 pt wide)
    EXPECT_GT(image[2].get<int>(), 150);
  }
  // A screenshot of the top of the page: far from blank.
  test::run_shell(chromium.string() + flags +
                  "--window-size=1200,2400 --screenshot=" + (dir / "shot.png").string() +
                  " file://" + (dir / "report" / "report.html").string() + " 2>/dev/null");
  ASSERT_TRUE(fs::exists(dir / "shot.png"));
  const auto ink =
      test::run_shell("/usr/bin/python3 -c \"import matplotlib.image as m; a = m.imread('" +
                      (dir / "shot.png").string() +
                      "'); print('ink', (a[:, :, :3].min(axis=2) < 0.9).mean())\" 2>&1");
  std::smatch share;
  ASSERT_TRUE(std::regex_search(ink.output, share, std::regex("ink ([0-9.e-]+)"))) << ink.output;
  EXPECT_GT(std::stod(share[1]), 0.03) << "the page is (nearly) blank";
}

}  // namespace
}  // namespace stirdem
