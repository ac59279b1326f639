// The desk page in a real browser: headless Chromium (Debian's `chromium`) opens the page the
// `rac run --desk` daemon serves, a short simulated campaign runs from the console, and the
// test reads the page's own DOM through the DevTools protocol: the wrench values changed and
// the campaign row appeared. It saves screenshots in the build tree (desk-screenshot.png during
// the insertion, desk-screenshot-row.png after it).
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>

#include "io/console/client_connection.hpp"
#include "rt/core/process/child_process.hpp"
#include "tests/cell/desk/desk_client.hpp"
#include "tests/cell/desk/desk_daemon.hpp"

namespace {

using namespace std::chrono_literals;
using nlohmann::json;
using nlohmann::literals::operator""_json_pointer;
using rac::test::TempDir;
using rac::test::desk::DeskDaemon;
using rac::test::desk::WsClient;

std::filesystem::path find_chromium() {
  for (const char* p : {"/usr/bin/chromium", "/usr/bin/chromium-browser"}) {
    if (::access(p, X_OK) == 0) return p;
  }
  return {};
}

// Headless Chromium in its own process group (so its helpers go with it), a fresh profile.
class Browser {
 public:
  Browser(const std::filesystem::path& exe, const TempDir& dir, const std::string& url)
      : profile_(dir / "chromium-profile"), child_(start(exe, dir, profile_, url)) {}
  Browser(const Browser&) = delete;
  Browser& operator=(const Browser&) = delete;
  ~Browser() { (void)child_.stop(5s); }  // SIGTERM to the group this test started, then SIGKILL

  /// The DevTools port Chromium wrote into its profile, 0 when it did not within `timeout`.
  std::uint16_t devtools_port(std::chrono::seconds timeout) {
    const auto until = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < until) {
      std::ifstream in(profile_ / "DevToolsActivePort");
      int port = 0;
      if (in >> port && port > 0) return static_cast<std::uint16_t>(port);
      std::this_thread::sleep_for(100ms);
    }
    return 0;
  }

 private:
  static rac::rt::ChildProcess start(const std::filesystem::path& exe, const TempDir& dir,
                                     const std::filesystem::path& profile, const std::string& url) {
    std::filesystem::create_directories(profile);
    return rac::rt::ChildProcess(rac::rt::SpawnOptions{
        .argv = {exe.string(), "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
                 "--no-first-run", "--disable-background-networking", "--disable-component-update",
                 "--disable-sync", "--user-data-dir=" + profile.string(),
                 "--remote-debugging-port=0", "--window-size=1400,1900", url},
        .out = rac::rt::Stdio::to_file(dir / "chromium.log"),
        .err = rac::rt::Stdio::same_as_stdout(),
        .group = rac::rt::SpawnOptions::Group::kOwnGroup});
  }
  std::filesystem::path profile_;
  rac::rt::ChildProcess child_;
};

// One page's DevTools session: Runtime.evaluate and Page.captureScreenshot.
class PageSession {
 public:
  PageSession(std::uint16_t port, const std::string& path) : ws_("127.0.0.1", port, path) {}

  json call(const std::string& method, json params) {
    const int id = ++id_;
    ws_.send(json{{"id", id}, {"method", method}, {"params", std::move(params)}}.dump());
    const auto until = std::chrono::steady_clock::now() + 30s;
    while (std::chrono::steady_clock::now() < until) {
      const auto m = ws_.read(500ms);
      if (!m) continue;
      auto j = json::parse(*m);
      if (j.contains("id") && j["id"] == id) return j;
    }
    throw std::runtime_error("DevTools: no answer to " + method);
  }

  json evaluate(const std::string& expression) {
    // An error (the page still loading, say) has no value: the caller asks again.
    const auto r = call("Runtime.evaluate", {{"expression", expression}, {"returnByValue", true}});
    return r.value("/result/result/value"_json_pointer, json());
  }

  void screenshot(const std::filesystem::path& file) {
    const auto r =
        call("Page.captureScreenshot", {{"format", "png"}, {"captureBeyondViewport", true}});
    const auto data = r.value("/result/data"_json_pointer, std::string());
    if (data.empty()) throw std::runtime_error("DevTools: no screenshot: " + r.dump());
    std::ofstream(file, std::ios::binary) << rac::test::desk::base64_decode(data);
  }

 private:
  WsClient ws_;
  int id_ = 0;
};

const char* kReadDom = R"(JSON.stringify({
  conn: document.getElementById('conn').textContent,
  fz: document.getElementById('fz').textContent,
  F: document.getElementById('F').textContent,
  updates: Number(document.getElementById('wrench-updates').textContent),
  changes: Number(document.getElementById('wrench-updates').dataset.changes || 0),
  step: document.getElementById('ins-step').textContent,
  source: document.getElementById('ins-source').textContent,
  rows: document.querySelectorAll('#campaign tbody tr').length,
  result: (document.querySelector('#campaign tbody tr td:nth-child(5)') || {}).textContent || '',
  cycles: document.getElementById('link-cycles').textContent,
  safety: document.getElementById('safety-state').textContent}))";

TEST(DeskBrowser, ThePageShowsTheWrenchChangingAndTheCampaignRowAppearing) {
  const auto chromium = find_chromium();
  if (chromium.empty()) GTEST_SKIP() << "no chromium (scripts/setup installs Debian's package)";
  TempDir dir;
  DeskDaemon daemon(dir, {"--desk", "127.0.0.1:0"});
  const auto port = daemon.wait_ready(90s);
  ASSERT_TRUE(port && *port != 0) << daemon.log();

  Browser browser(chromium, dir, "http://127.0.0.1:" + std::to_string(*port) + "/");
  const auto devtools = browser.devtools_port(60s);
  ASSERT_NE(devtools, 0) << "chromium wrote no DevToolsActivePort";
  const auto list =
      json::parse(rac::test::desk::body_of(rac::test::desk::http_get(devtools, "/json/list")));
  std::string page_path;
  for (const auto& t : list) {
    if (t["type"] == "page") page_path = t["webSocketDebuggerUrl"].get<std::string>();
  }
  ASSERT_FALSE(page_path.empty()) << list.dump();
  page_path = page_path.substr(page_path.find("/devtools/"));
  PageSession page(devtools, page_path);

  json seen = {{"conn", ""}, {"updates", 0}};
  auto dom = [&] {  // the page's state now, or what was seen last when it cannot say
    const auto v = page.evaluate(kReadDom);
    return v.is_string() ? json::parse(v.get<std::string>()) : seen;
  };
  const auto live_by = std::chrono::steady_clock::now() + 60s;
  do {
    std::this_thread::sleep_for(200ms);
    seen = dom();
  } while ((seen["conn"] != "live" || seen["updates"].get<int>() < 5) &&
           std::chrono::steady_clock::now() < live_by);
  ASSERT_EQ(seen["conn"], "live") << seen.dump();
  const std::string fz_before = seen["fz"];

  auto console = rac::console::ClientConnection::connect_unix(daemon.socket());
  (void)console.read_line();  // banner
  ASSERT_TRUE(console.send_line("campaign circular-chamfered 1"));
  const auto started = console.read_line();
  ASSERT_TRUE(started && started->rfind("OK started", 0) == 0) << started.value_or("(nothing)");

  bool shot_during = false;
  std::set<std::string> fz_values{fz_before};
  const auto until = std::chrono::steady_clock::now() + 300s;
  while (std::chrono::steady_clock::now() < until) {
    std::this_thread::sleep_for(250ms);
    seen = dom();
    fz_values.insert(seen["fz"].get<std::string>());
    if (!shot_during && seen["step"] != "-" &&
        std::atoi(seen["step"].get<std::string>().c_str()) >= 25) {
      page.screenshot(RAC_DESK_SCREENSHOT);
      shot_during = true;
    }
    if (seen["rows"].get<int>() >= 1) break;
  }
  std::printf("page DOM: %s\n", seen.dump().c_str());
  EXPECT_GE(seen["rows"].get<int>(), 1) << daemon.log();
  EXPECT_FALSE(seen["result"].get<std::string>().empty());
  EXPECT_GE(fz_values.size(), 3u) << "the wrench values never changed";
  EXPECT_GT(seen["changes"].get<int>(), 2);
  EXPECT_NE(seen["step"], "-");
  EXPECT_NE(seen["cycles"], "0");
  auto after =
      std::filesystem::path(RAC_DESK_SCREENSHOT).replace_filename("desk-screenshot-row.png");
  page.screenshot(after);
  EXPECT_GT(std::filesystem::file_size(after), 10000u);
  EXPECT_TRUE(shot_during);
}

}  // namespace
