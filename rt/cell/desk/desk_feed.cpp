#include "rt/cell/desk/desk_feed.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

#include "nnc/motion.hpp"

namespace rac::cell::desk {
namespace {

using nlohmann::json;

// Events the controller logs carry their subsystem in words: "t=1.234 safety ...", "t=... link
// ...".
std::string event_kind(const std::string& line) {
  if (line.find(" safety ") != std::string::npos) return "safety";
  if (line.find(" link ") != std::string::npos) return "link";
  return "log";
}

json kb_message(const nnc::KnowledgeBase& kb, const std::string& last_change) {
  json per_motion = json::object();
  for (const auto m : nnc::kAllMotions) per_motion[std::string(nnc::to_string(m))] = 0;
  for (const auto& p : kb.pairs())
    per_motion[std::string(nnc::to_string(p.motion))] =
        per_motion[std::string(nnc::to_string(p.motion))].get<int>() + 1;
  return {{"type", "kb"},
          {"size", kb.size()},
          {"pkb", kb.pkb_size()},
          {"learnt", kb.learnt_size()},
          {"per_motion", per_motion},
          {"last_change", last_change}};
}

void push_bounded(std::deque<std::string>& q, std::string m, std::size_t max) {
  if (q.size() >= max) q.pop_front();
  q.push_back(std::move(m));
}

}  // namespace

DeskFeed::DeskFeed(rt::Nanos bucket) : width_(bucket) {}

void DeskFeed::on_sample(const WrenchSample& s) noexcept {
  const rt::Nanos start = s.t - s.t % width_;
  if (has_open_ && start != open_.t) {
    if (!ring_.try_push(open_)) dropped_.fetch_add(1, std::memory_order_relaxed);
    has_open_ = false;
  }
  double f2 = 0;
  for (const double v : s.w) f2 += v * v;
  std::array<float, kDeskChannels> v{};
  for (std::size_t i = 0; i < 6; ++i) v[i] = static_cast<float>(s.w[i]);
  v[6] = static_cast<float>(std::sqrt(f2));
  if (!has_open_) {
    open_ = WrenchBucket{start, v, v, s.flags, 1};
    has_open_ = true;
    return;
  }
  for (std::size_t i = 0; i < kDeskChannels; ++i) {
    open_.lo[i] = std::min(open_.lo[i], v[i]);
    open_.hi[i] = std::max(open_.hi[i], v[i]);
  }
  open_.flags |= s.flags;
  ++open_.samples;
}

std::size_t DeskFeed::take_buckets(std::span<WrenchBucket> out) noexcept {
  std::size_t n = 0;
  while (n < out.size()) {
    auto b = ring_.try_pop();
    if (!b) break;
    out[n++] = *b;
  }
  return n;
}

void DeskFeed::queue(std::string message) {
  push_bounded(messages_, std::move(message), kMaxMessages);
}

void DeskFeed::on_event(const std::string& line) {
  std::string m = json{{"type", "event"}, {"kind", event_kind(line)}, {"text", line}}.dump(
      -1, ' ', false, json::error_handler_t::replace);
  std::lock_guard lock(mutex_);
  push_bounded(events_, m, kMaxEvents);
  queue(std::move(m));
}

void DeskFeed::on_step(const StepView& v) {
  const StepTrace& t = v.trace;
  std::string step =
      json{{"type", "step"},       {"insertion", v.insertion},      {"step", t.step},
           {"motion", t.motion},   {"source", to_string(v.source)}, {"decision", t.decision},
           {"learnt", v.learnt},   {"depth_mm", v.depth_mm},        {"f_before", t.f_before},
           {"f_after", t.f_after}, {"contact", t.contact_state}}
          .dump(-1, ' ', false, json::error_handler_t::replace);
  std::lock_guard lock(mutex_);
  if (v.learnt) {
    last_change_ = "insertion " + std::to_string(v.insertion) + " step " + std::to_string(t.step) +
                   ": learnt " + t.motion;
  }
  last_kb_ = kb_message(v.kb, last_change_).dump();
  last_step_ = step;
  queue(std::move(step));
  queue(last_kb_);
}

void DeskFeed::on_insertion(const InsertionReport& r) {
  std::string row = json{
      {"type", "row"},
      {"index", r.index},
      {"parts", r.parts},
      {"offset", r.offset},
      {"learning", r.learning},
      {"result", r.result},
      {"total_motions", r.total_motions},
      {"alignment_motions", r.alignment_motions},
      {"new_patterns", r.new_patterns},
      {"max_force_lb", r.max_force_lb},
      {"depth_mm", r.depth_mm},
      {"time_s", r.insertion_time_s},
      {"kb_size", r.kb_size},
      {"comment",
       r.comment}}.dump(-1, ' ', false, json::error_handler_t::replace);
  std::lock_guard lock(mutex_);
  push_bounded(rows_, row, kMaxRows);
  queue(std::move(row));
}

std::vector<std::string> DeskFeed::take_messages() {
  std::lock_guard lock(mutex_);
  std::vector<std::string> out(std::make_move_iterator(messages_.begin()),
                               std::make_move_iterator(messages_.end()));
  messages_.clear();
  return out;
}

std::vector<std::string> DeskFeed::history() const {
  std::lock_guard lock(mutex_);
  std::vector<std::string> out(events_.begin(), events_.end());
  out.insert(out.end(), rows_.begin(), rows_.end());
  if (!last_step_.empty()) out.push_back(last_step_);
  if (!last_kb_.empty()) out.push_back(last_kb_);
  return out;
}

}  // namespace rac::cell::desk
