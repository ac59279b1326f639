#include "io/console/line_protocol.hpp"

#include <array>
#include <cstdio>
#include <utility>

namespace rac::console {
namespace {

struct CodeName {
  ErrorCode code;
  std::string_view name;
};

constexpr std::array<CodeName, 8> kCodeNames{{
    {ErrorCode::kUnknownCommand, "unknown-command"},
    {ErrorCode::kBadArguments, "bad-arguments"},
    {ErrorCode::kLineTooLong, "line-too-long"},
    {ErrorCode::kBadBytes, "bad-bytes"},
    {ErrorCode::kBusy, "busy"},
    {ErrorCode::kNotAllowed, "not-allowed"},
    {ErrorCode::kUnauthorised, "unauthorised"},
    {ErrorCode::kFailed, "failed"},
}};

constexpr bool is_blank(char c) noexcept { return c == ' ' || c == '\t'; }

bool starts_with_word(std::string_view line, std::string_view word) noexcept {
  return line.substr(0, word.size()) == word &&
         (line.size() == word.size() || line[word.size()] == ' ');
}

// The tokeniser's state machine; one object per line.
class Tokeniser {
 public:
  explicit Tokeniser(std::string_view line) : line_(line) {}

  Tokens run() {
    while (pos_ < line_.size() && result_.ok()) {
      step(line_[pos_++]);
    }
    finish();
    return std::move(result_);
  }

 private:
  enum class State : std::uint8_t { kBetween, kWord, kSingle, kDouble };

  void step(char c) {
    switch (state_) {
      case State::kBetween:
        if (!is_blank(c)) {
          state_ = State::kWord;
          in_word_ = true;
          word_char(c);
        }
        break;
      case State::kWord:
        if (is_blank(c)) {
          end_word();
        } else {
          word_char(c);
        }
        break;
      case State::kSingle:
        if (c == '\'') {
          state_ = State::kWord;
        } else {
          word_.push_back(c);
        }
        break;
      case State::kDouble:
        double_char(c);
        break;
    }
  }

  // A character in an unquoted part of a word.
  void word_char(char c) {
    if (c == '\'') {
      state_ = State::kSingle;
    } else if (c == '"') {
      state_ = State::kDouble;
    } else if (c == '\\') {
      if (pos_ >= line_.size()) {
        result_.error = "trailing backslash at end of line";
        return;
      }
      word_.push_back(line_[pos_++]);
    } else {
      word_.push_back(c);
    }
  }

  void double_char(char c) {
    if (c == '"') {
      state_ = State::kWord;
    } else if (c == '\\' && pos_ < line_.size() && (line_[pos_] == '"' || line_[pos_] == '\\')) {
      word_.push_back(line_[pos_++]);
    } else {
      word_.push_back(c);
    }
  }

  void end_word() {
    if (result_.words.size() >= kMaxWords) {
      result_.error = "more than " + std::to_string(kMaxWords) + " words";
      return;
    }
    result_.words.push_back(std::move(word_));
    word_.clear();
    in_word_ = false;
    state_ = State::kBetween;
  }

  void finish() {
    if (!result_.ok()) {
      result_.words.clear();
      return;
    }
    if (state_ == State::kSingle || state_ == State::kDouble) {
      result_.error = state_ == State::kSingle ? "unterminated ' quote" : "unterminated \" quote";
      result_.words.clear();
      return;
    }
    if (in_word_) end_word();
    if (!result_.ok()) result_.words.clear();
  }

  std::string_view line_;
  std::size_t pos_ = 0;
  State state_ = State::kBetween;
  bool in_word_ = false;
  std::string word_;
  Tokens result_;
};

}  // namespace

std::string_view wire_name(ErrorCode code) noexcept {
  for (const auto& entry : kCodeNames) {
    if (entry.code == code) return entry.name;
  }
  return "failed";
}

std::optional<ErrorCode> parse_error_code(std::string_view name) noexcept {
  for (const auto& entry : kCodeNames) {
    if (entry.name == name) return entry.code;
  }
  return std::nullopt;
}

std::string sanitise(std::string_view text) {
  std::string out(text);
  for (char& c : out) {
    const auto byte = static_cast<unsigned char>(c);
    if (byte < 0x20 || byte > 0x7E) c = '?';
  }
  return out;
}

std::string format_reply(const Reply& reply) {
  std::string line = reply.ok ? "OK" : "ERR ";
  if (!reply.ok) line += wire_name(reply.code);
  if (!reply.text.empty()) {
    line += ' ';
    line += sanitise(reply.text);
  }
  return line;
}

std::vector<std::string> format_reply_lines(const Reply& reply) {
  std::vector<std::string> out;
  if (reply.ok) {
    for (const auto& line : reply.lines) out.push_back("OK- " + sanitise(line));
  }
  out.push_back(format_reply(reply));
  return out;
}

std::string format_event(std::string_view topic, std::string_view text) {
  std::string word = sanitise(topic.empty() ? std::string_view("event") : topic);
  for (char& c : word) {
    if (c == ' ') c = '-';
  }
  std::string line = "EVENT " + word;
  if (!text.empty()) {
    line += ' ';
    line += sanitise(text);
  }
  return line;
}

std::string format_banner(std::string_view server_name, bool auth_required) {
  std::string line = "RAC " + sanitise(server_name) + " console protocol " +
                     std::to_string(kProtocolVersion) + "; one command per line, 'help' lists them";
  if (auth_required) line += "; auth required";
  return line;
}

std::optional<Reply> check_line_bytes(std::string_view line) {
  for (std::size_t i = 0; i < line.size(); ++i) {
    const auto byte = static_cast<unsigned char>(line[i]);
    if (!is_allowed_byte(byte)) {
      std::array<char, 64> what{};
      std::snprintf(what.data(), what.size(), "byte 0x%02X at offset %zu is not printable ASCII",
                    static_cast<unsigned>(byte), i);
      return Reply::error(ErrorCode::kBadBytes, what.data());
    }
  }
  return std::nullopt;
}

bool is_ignorable(std::string_view line) noexcept {
  for (const char c : line) {
    if (is_blank(c)) continue;
    return c == '#';
  }
  return true;
}

bool expects_reply(std::string_view line) {
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  if (line.size() > kMaxLineBytes) return true;
  if (check_line_bytes(line)) return true;
  return !is_ignorable(line);
}

Tokens tokenise(std::string_view line) { return Tokeniser(line).run(); }

std::string quote_word(std::string_view word) {
  const bool plain = !word.empty() && word.find_first_of(" \t'\"\\#") == std::string_view::npos;
  if (plain) return std::string(word);
  std::string out = "\"";
  for (const char c : word) {
    if (c == '"' || c == '\\') out.push_back('\\');
    out.push_back(c);
  }
  out.push_back('"');
  return out;
}

ServerLineKind classify_server_line(std::string_view line) noexcept {
  if (line == "OK" || starts_with_word(line, "OK")) return ServerLineKind::kOk;
  if (line == "OK-" || starts_with_word(line, "OK-")) return ServerLineKind::kContinuation;
  if (starts_with_word(line, "ERR")) return ServerLineKind::kErr;
  if (starts_with_word(line, "EVENT")) return ServerLineKind::kEvent;
  if (starts_with_word(line, "RAC")) return ServerLineKind::kBanner;
  return ServerLineKind::kOther;
}

}  // namespace rac::console
