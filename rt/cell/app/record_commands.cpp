#include "rt/cell/app/record_commands.hpp"

#include <cstdio>

namespace rac::cell {
namespace {
using console::CommandCall;
using console::ErrorCode;
using console::Reply;

std::filesystem::path recording_dir(const ConsoleSession& s, const CommandCall& c) {
  if (c.args.empty()) return s.out_dir / "recordings";
  const std::filesystem::path dir = c.args[0];
  return dir.is_absolute() ? dir : s.out_dir / dir;
}
}  // namespace

std::string recording_summary_text(const RecordingSummary& s) {
  char buf[200];
  std::snprintf(buf, sizeof buf,
                ": %llu samples, %llu dropped (seq %llu..%llu; the ring refused %llu while "
                "recording)",
                static_cast<unsigned long long>(s.counts.rows),
                static_cast<unsigned long long>(s.counts.dropped),
                static_cast<unsigned long long>(s.counts.first_seq.value_or(0)),
                static_cast<unsigned long long>(s.counts.last_seq),
                static_cast<unsigned long long>(s.counts.ring_drops));
  return s.file.string() + buf + (s.error.empty() ? "" : "; write error: " + s.error);
}

void add_record_commands(console::CommandRegistry& reg, CellController& cell, ConsoleSession& s) {
  reg.add({"record start",
           {{"dir", console::non_empty()}},
           0,
           1,
           "record the 8 kHz wrench stream to a file in DIR (default OUT/recordings)",
           [&](const CommandCall& c) {
             try {
               const auto file = cell.recorder().start(recording_dir(s, c));
               return Reply::success("recording to " + file.string() + " (" +
                                     cell.recorder().status() + ")");
             } catch (const RecordingError& e) {
               return Reply::error(ErrorCode::kFailed, e.what());
             }
           }});
  reg.add({"record stop",
           {},
           0,
           0,
           "end the recording: trailer, rename; says what was dropped",
           [&](const CommandCall&) {
             try {
               return Reply::success(recording_summary_text(cell.recorder().stop()));
             } catch (const RecordingError& e) {
               return Reply::error(ErrorCode::kFailed, e.what());
             }
           }});
  reg.add_simple("record status", "the recording's file, rows and dropped samples",
                 [&](const CommandCall&) { return Reply::success(cell.recorder().status()); });
}

}  // namespace rac::cell
