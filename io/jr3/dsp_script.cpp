#include "io/jr3/dsp_script.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>
#include <utility>

namespace rac::jr3 {
namespace {
using Verb = ScriptEvent::Verb;

struct VerbSpec {
  Verb verb;
  bool axis;  // takes an AXIS first
  int numbers;
};

const std::map<std::string, VerbSpec>& verbs() {
  static const std::map<std::string, VerbSpec> v{
      {"set", {Verb::kSet, false, 6}},           {"step", {Verb::kStep, true, 1}},
      {"sine", {Verb::kSine, true, 2}},          {"noise", {Verb::kNoise, false, 2}},
      {"drift", {Verb::kDrift, true, 1}},        {"impact", {Verb::kImpact, true, 1}},
      {"saturate", {Verb::kSaturate, true, 1}},  {"errors", {Verb::kErrors, false, 1}},
      {"freeze", {Verb::kFreeze, false, 0}},     {"thaw", {Verb::kThaw, false, 0}},
      {"dropout", {Verb::kDropout, false, 1}},   {"slow", {Verb::kSlow, false, 1}},
      {"commands", {Verb::kCommands, false, 1}}, {"end", {Verb::kEnd, false, 0}},
  };
  return v;
}

int parse_axis(const std::string& word, const std::string& where) {
  static const char* names[] = {"fx", "fy", "fz", "mx", "my", "mz"};
  for (int i = 0; i < kAxes; ++i) {
    if (word == names[i]) return i;
  }
  if (word == "all") return -1;
  throw ScriptError(where + ": unknown axis '" + word + "' (fx fy fz mx my mz all)");
}

double parse_number(const std::string& word, const std::string& where) {
  if (word == "on") return 1;
  if (word == "off") return 0;
  try {
    std::size_t used = 0;
    const double v = word.rfind("0x", 0) == 0 ? static_cast<double>(std::stoul(word, &used, 16))
                                              : std::stod(word, &used);
    if (used == word.size() && std::isfinite(v)) return v;
  } catch (const std::exception&) {
  }
  throw ScriptError(where + ": '" + word + "' is not a number");
}

ScriptEvent parse_line(std::istringstream& words, const std::string& first,
                       const std::string& where) {
  ScriptEvent e;
  const double sample = parse_number(first, where);
  if (sample < 0 || sample != std::floor(sample)) {
    throw ScriptError(where + ": sample '" + first + "' must be a whole number >= 0");
  }
  e.sample = static_cast<std::uint64_t>(sample);
  std::string verb;
  if (!(words >> verb)) throw ScriptError(where + ": missing verb after the sample number");
  const auto it = verbs().find(verb);
  if (it == verbs().end()) throw ScriptError(where + ": unknown verb '" + verb + "'");
  e.verb = it->second.verb;
  std::string w;
  if (it->second.axis) {
    if (!(words >> w)) throw ScriptError(where + ": '" + verb + "' needs an axis");
    e.axis = parse_axis(w, where);
  }
  for (int i = 0; i < it->second.numbers; ++i) {
    if (!(words >> w)) {
      throw ScriptError(where + ": '" + verb + "' needs " + std::to_string(it->second.numbers) +
                        " number(s)");
    }
    e.args[static_cast<std::size_t>(i)] = parse_number(w, where);
  }
  if (words >> w) throw ScriptError(where + ": unexpected '" + w + "' after '" + verb + "'");
  return e;
}
}  // namespace

std::vector<ScriptEvent> parse_script(const std::string& text, const std::string& source_name) {
  std::vector<ScriptEvent> events;
  std::istringstream lines(text);
  std::string line;
  int number = 0;
  while (std::getline(lines, line)) {
    ++number;
    if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    std::istringstream words(line);
    std::string first;
    if (!(words >> first)) continue;
    events.push_back(parse_line(words, first, source_name + ":" + std::to_string(number)));
  }
  return events;
}

std::vector<ScriptEvent> load_script(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ScriptError(path + ": cannot open for reading");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_script(ss.str(), path);
}

ScriptRunner::ScriptRunner(std::vector<ScriptEvent> events, Wrench initial)
    : events_(std::move(events)), level_(std::move(initial)) {
  std::stable_sort(events_.begin(), events_.end(),
                   [](const ScriptEvent& a, const ScriptEvent& b) { return a.sample < b.sample; });
}

void ScriptRunner::apply(const ScriptEvent& e, DspEmulator& dsp) noexcept {
  const auto each_axis = [&](auto&& f) {
    for (int i = 0; i < kAxes; ++i) {
      if (e.axis < 0 || e.axis == i) f(i);
    }
  };
  switch (e.verb) {
    case Verb::kSet:
      for (int i = 0; i < kAxes; ++i) level_[i] = e.args[static_cast<std::size_t>(i)];
      break;
    case Verb::kStep:
      each_axis([&](int i) { level_[i] += e.args[0]; });
      break;
    case Verb::kSine:
      each_axis([&](int i) {
        sine_amp_[i] = e.args[0];
        sine_hz_[i] = e.args[1];
      });
      break;
    case Verb::kNoise: {
      Wrench sigma;
      sigma << e.args[0], e.args[0], e.args[0], e.args[1], e.args[1], e.args[1];
      dsp.faults().set_noise(sigma);
      break;
    }
    case Verb::kDrift: {
      Wrench rate = Wrench::Zero();
      each_axis([&](int i) { rate[i] = e.args[0]; });
      dsp.faults().set_drift_rate(rate);
      break;
    }
    case Verb::kImpact: {
      Impact impact;
      each_axis([&](int i) { impact.amplitude[i] = e.args[0]; });
      dsp.faults().start_impact(impact);
      break;
    }
    case Verb::kSaturate:
      each_axis([&](int i) { dsp.faults().set_saturated(i, e.args[0] != 0); });
      break;
    case Verb::kErrors:
      dsp.set_injected_errors(static_cast<std::uint16_t>(e.args[0]));
      break;
    case Verb::kFreeze:
      dsp.set_frozen(true);
      break;
    case Verb::kThaw:
      dsp.set_frozen(false);
      break;
    case Verb::kDropout:
      dsp.set_frozen(true);
      thaw_at_ = e.sample + static_cast<std::uint64_t>(e.args[0]);
      break;
    case Verb::kSlow:
      dsp.set_slow_down(static_cast<std::uint32_t>(std::max(1.0, e.args[0])));
      break;
    case Verb::kCommands:
      dsp.set_commands_ignored(e.args[0] == 0);
      break;
    case Verb::kEnd:
      ended_ = true;
      break;
  }
}

Wrench ScriptRunner::next(DspEmulator& dsp) noexcept {
  if (thaw_at_ != 0 && n_ >= thaw_at_) {
    dsp.set_frozen(false);
    thaw_at_ = 0;
  }
  while (next_event_ < events_.size() && events_[next_event_].sample <= n_) {
    apply(events_[next_event_++], dsp);
  }
  const double t = static_cast<double>(n_) / kSampleRateHz;
  Wrench raw = level_;
  for (int i = 0; i < kAxes; ++i) {
    if (sine_amp_[i] != 0)
      raw[i] += sine_amp_[i] * std::sin(2.0 * std::numbers::pi * sine_hz_[i] * t);
  }
  ++n_;
  return raw;
}

}  // namespace rac::jr3
