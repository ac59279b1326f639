#include "tests/console/console_fixture.hpp"

#include <chrono>
#include <stdexcept>

namespace rac::console::test {
namespace {

// Only a guard against a hung test; no assertion depends on it.
constexpr auto kHangGuard = std::chrono::seconds(20);

}  // namespace

std::function<void(std::string_view)> LogCapture::sink() {
  return [this](std::string_view line) {
    {
      std::lock_guard lock(mutex_);
      lines_.emplace_back(line);
    }
    changed_.notify_all();
  };
}

bool LogCapture::wait_for(std::string_view needle) {
  std::unique_lock lock(mutex_);
  return changed_.wait_for(lock, kHangGuard, [&] {
    for (const auto& line : lines_) {
      if (line.find(needle) != std::string::npos) return true;
    }
    return false;
  });
}

bool LogCapture::contains(std::string_view needle) {
  std::lock_guard lock(mutex_);
  for (const auto& line : lines_) {
    if (line.find(needle) != std::string::npos) return true;
  }
  return false;
}

CommandRegistry make_test_registry(TestCell& cell) {
  CommandRegistry registry;
  registry.add_simple("status", "print the state",
                      [](const CommandCall&) { return Reply::success("state=idle"); });
  registry.add_emergency("estop", "safe state now", [&cell](const CommandCall&) {
    ++cell.estop_calls;
    return Reply::success("safe state");
  });
  registry.add({.name = "place",
                .args = {{"dx", number_in(-50, 50)},
                         {"dy", number_in(-50, 50)},
                         {"drz", number_in(-180, 180)}},
                .min_args = 3,
                .max_args = 3,
                .summary = "reposition the peg [mm, mm, deg]",
                .handler = [&cell](const CommandCall& call) {
                  ++cell.place_calls;
                  return Reply::success("placed " + call.args[0] + " " + call.args[1] + " " +
                                        call.args[2]);
                }});
  registry.add({.name = "learn",
                .args = {{"on|off|start|stop", one_of({"on", "off", "start", "stop"})}},
                .min_args = 1,
                .max_args = 1,
                .summary = "set the learning state",
                .handler = [&cell](const CommandCall& call) {
                  ++cell.learn_calls;
                  return Reply::success("learning " + call.args[0]);
                }});
  for (const char* verb : {"load", "save"}) {
    registry.add({.name = std::string("kb ") + verb,
                  .args = {{"FILE", non_empty()}},
                  .min_args = 1,
                  .max_args = 1,
                  .summary = std::string(verb) + " the knowledge base",
                  .handler = [verb](const CommandCall& call) {
                    return Reply::success((std::string(verb) == "load" ? "loaded " : "saved ") +
                                          call.args[0]);
                  }});
  }
  registry.add_simple("kb show", "summarise the knowledge base",
                      [](const CommandCall&) { return Reply::success("patterns=0"); });
  registry.add({.name = "echo",
                .args = {{"word", any_text()}},
                .min_args = 0,
                .max_args = 8,
                .summary = "reply with the words, each in <>",
                .handler = [](const CommandCall& call) {
                  std::string text;
                  for (const auto& word : call.args) text += "<" + word + ">";
                  return Reply::success(text);
                }});
  registry.add_simple("boom", "a handler that throws", [](const CommandCall&) -> Reply {
    throw std::runtime_error("sensor on fire");
  });
  registry.add_simple("multiline", "a handler whose text has line breaks",
                      [](const CommandCall&) { return Reply::success("one\ntwo\r\nthree"); });
  registry.add_simple(
      "slow", "a job that runs until the test releases it", [&cell](const CommandCall&) {
        return start_job(*cell.jobs, "slow", [&cell](const std::stop_token& stop) {
          std::unique_lock lock(cell.slow_mutex);
          cell.slow_released.wait(lock, stop, [&cell] { return cell.slow_release; });
          return std::string("finished");
        });
      });
  registry.add_simple("tick", "a job that ends at once", [&cell](const CommandCall&) {
    return start_job(*cell.jobs, "tick",
                     [](const std::stop_token&) { return std::string("ticked"); });
  });
  return registry;
}

void TestCell::release_slow() {
  {
    std::lock_guard lock(slow_mutex);
    slow_release = true;
  }
  slow_released.notify_all();
}

ServerConfig config_in(const rac::test::TempDir& dir, LogCapture& log) {
  ServerConfig config;
  config.socket_path = dir / "console.sock";
  config.log = log.sink();
  return config;
}

ServerUnderTest::ServerUnderTest(ServerConfig config) {
  if (config.socket_path == default_socket_path()) config.socket_path = dir / "console.sock";
  if (!config.log) config.log = log.sink();
  socket = config.socket_path;
  server = std::make_unique<ConsoleServer>(std::move(config), make_test_registry(cell));
  cell.jobs = std::make_unique<JobRunner>([this](std::string_view topic, std::string_view text) {
    server->publish_event(topic, text);
  });
  server->start();
}

ServerUnderTest::~ServerUnderTest() {
  cell.release_slow();
  cell.jobs.reset();
  server->stop();
}

}  // namespace rac::console::test
