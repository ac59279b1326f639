#include "nnc/kb_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

#include "nnc/errors.hpp"
#include "nnc/text_fields.hpp"

namespace rac::nnc {
namespace {

constexpr std::array<const char*, 6> kAxes = {"fx", "fy", "fz", "mx", "my", "mz"};
constexpr std::string_view kColumns = "columns,fx,fy,fz,mx,my,mz,motion,origin,insertion,step";

std::string pattern_fields(const KbPair& pair) {
  std::string out;
  for (int k = 0; k < 6; ++k) out += text::format_double(pair.pattern[k]) + ",";
  return out;
}

std::string record_lines(const KnowledgeBase& kb) {
  const FamParams& p = kb.params();
  std::string out = "format,rac-kb," + std::to_string(kKbFormatVersion) + "\nscaling";
  for (std::size_t k = 0; k < 6; ++k) {
    out += std::string(",") + kAxes[k] + "=" + text::format_double(kb.scaling().full_scale[k]);
  }
  out += "\nparams,alpha=" + text::format_double(p.alpha) + ",beta=" + text::format_double(p.beta) +
         ",rho_a=" + text::format_double(p.rho_a) + ",rho_ab=" + text::format_double(p.rho_ab) +
         ",rho_b=" + text::format_double(p.rho_b) + ",epsilon=" + text::format_double(p.epsilon) +
         ",epochs=" + std::to_string(p.epochs) + "\n" + std::string(kColumns) + "\n";
  for (const KbPair& pair : kb.pairs()) {
    out += "pair," + pattern_fields(pair) + std::string(to_string(pair.motion)) + "," +
           std::string(to_string(pair.origin)) + "," + std::to_string(pair.insertion) + "," +
           std::to_string(pair.step) + "\n";
  }
  return out;
}

/// Parser state for one file: which records were seen, where, and the running checksum text.
class KbParser {
 public:
  KbParser(std::string file, std::size_t capacity) : file_(std::move(file)), kb_(capacity) {}

  KnowledgeBase run(std::string_view text) {
    bool ended = false;
    const auto lines = text::split_lines(text, &ended);
    for (std::size_t i = 0; i < lines.size(); ++i) {
      line_ = i + 1;
      const std::string_view line = text::trim(lines[i]);
      if (line.empty() || line.front() == '#') continue;
      if (done_) fail("record after the checksum line");
      record(line);
    }
    if (!done_) {
      line_ = lines.size();
      fail(lines.empty() ? "empty file, expected 'format,rac-kb,1'"
                         : "no checksum line at the end (file truncated?)");
    }
    return std::move(kb_);
  }

 private:
  [[noreturn]] void fail(const std::string& reason) const {
    throw KnowledgeBaseError(file_, line_, reason);
  }

  void record(std::string_view line) {
    const auto fields = text::split_fields(line);
    const std::string_view kind = fields[0];
    if (kind == "checksum") return checksum(fields);
    checksummed_ += std::string(line) + "\n";
    if (kind == "format") return format(fields);
    // Neither of these echoes the line: a file that is not a knowledge base (a config, the
    // daemon's /proc/self/environ) must not have its content shown to whoever asked.
    if (!format_seen_)
      fail("expected 'format,rac-kb,1' as the first record: not a RAC knowledge base");
    if (kind == "scaling") return scaling(fields);
    if (kind == "params") return params(fields);
    if (kind == "columns") return columns(line);
    if (kind == "pair") return pair(fields);
    fail("unknown record (expected format, scaling, params, columns, pair or checksum)");
  }

  void expect_count(const std::vector<std::string_view>& fields, std::size_t n,
                    const char* what) const {
    if (fields.size() != n) {
      fail(std::string(what) + " has " + std::to_string(fields.size()) + " fields, expected " +
           std::to_string(n));
    }
  }

  void once(bool& seen, const char* what) const {
    if (seen) fail(std::string("second '") + what + "' record");
    seen = true;
  }

  void format(const std::vector<std::string_view>& fields) {
    once(format_seen_, "format");
    expect_count(fields, 3, "format record");
    if (fields[1] != "rac-kb")
      fail("not a RAC knowledge base: format is " + text::quote(fields[1]));
    const auto version = text::parse_uint32(fields[2]);
    if (!version) fail("format version " + text::quote(fields[2]) + " is not a number");
    if (*version != kKbFormatVersion) {
      fail("unsupported format version " + std::to_string(*version) + " (this build reads " +
           std::to_string(kKbFormatVersion) + ")");
    }
  }

  double keyed_value(std::string_view field, std::string_view key) const {
    const auto eq = field.find('=');
    if (eq == std::string_view::npos || text::trim(field.substr(0, eq)) != key) {
      fail("expected " + std::string(key) + "=VALUE, got " + text::quote(field));
    }
    const auto value = text::parse_double(text::trim(field.substr(eq + 1)));
    if (!value) fail(std::string(key) + " is not a finite number: " + text::quote(field));
    return *value;
  }

  void scaling(const std::vector<std::string_view>& fields) {
    once(scaling_seen_, "scaling");
    expect_count(fields, 7, "scaling record");
    FtScaling s;
    for (std::size_t k = 0; k < 6; ++k) {
      s.full_scale[k] = keyed_value(fields[k + 1], kAxes[k]);
      if (!(s.full_scale[k] >= kMinFullScale && s.full_scale[k] <= kMaxFullScale)) {
        fail(std::string(kAxes[k]) + " full scale " + text::format_double(s.full_scale[k]) +
             " is outside what a JR3 measures (" + text::format_double(kMinFullScale) + " to " +
             text::format_double(kMaxFullScale) + " lb or lb·in)");
      }
    }
    try {
      kb_.set_scaling(s);
    } catch (const ParameterError& e) {
      fail(e.what());
    }
  }

  void params(const std::vector<std::string_view>& fields) {
    once(params_seen_, "params");
    expect_count(fields, 8, "params record");
    FamParams p;
    p.alpha = keyed_value(fields[1], "alpha");
    p.beta = keyed_value(fields[2], "beta");
    p.rho_a = keyed_value(fields[3], "rho_a");
    p.rho_ab = keyed_value(fields[4], "rho_ab");
    p.rho_b = keyed_value(fields[5], "rho_b");
    p.epsilon = keyed_value(fields[6], "epsilon");
    const double epochs = keyed_value(fields[7], "epochs");
    if (epochs != static_cast<int>(epochs) || epochs < 1 || epochs > 1000) {
      fail("epochs must be a whole number from 1 to 1000, got " + text::quote(fields[7]));
    }
    p.epochs = static_cast<int>(epochs);
    try {
      kb_.set_params(p);
    } catch (const ParameterError& e) {
      fail(e.what());
    }
  }

  void columns(std::string_view line) {
    once(columns_seen_, "columns");
    if (!scaling_seen_ || !params_seen_) fail("'columns' before the scaling and params records");
    std::string compact;
    for (const auto f : text::split_fields(line)) compact += std::string(f) + ",";
    compact.pop_back();
    if (compact != kColumns) fail("expected '" + std::string(kColumns) + "'");
  }

  void pair(const std::vector<std::string_view>& fields) {
    if (!columns_seen_) fail("'pair' before the columns record");
    expect_count(fields, 11, "pair record");
    KbPair p;
    for (int k = 0; k < 6; ++k) {
      const auto v = text::parse_double(fields[static_cast<std::size_t>(k) + 1]);
      if (!v || *v < 0.0 || *v > 1.0) {
        fail(std::string(kAxes[static_cast<std::size_t>(k)]) + " must be a number in [0, 1], got " +
             text::quote(fields[static_cast<std::size_t>(k) + 1]));
      }
      p.pattern[k] = *v;
    }
    const auto motion = parse_motion(fields[7]);
    if (!motion) fail("unknown motion " + text::quote(fields[7]) + " (X+ X- ... Rz-)");
    const auto origin = parse_origin(fields[8]);
    if (!origin) fail("unknown origin " + text::quote(fields[8]) + " (pkb or learnt)");
    const auto insertion = text::parse_uint32(fields[9]);
    const auto step = text::parse_uint32(fields[10]);
    if (!insertion) fail("insertion must be a whole number >= 0, got " + text::quote(fields[9]));
    if (!step) fail("step must be a whole number >= 0, got " + text::quote(fields[10]));
    p.motion = *motion;
    p.origin = *origin;
    p.insertion = *insertion;
    p.step = *step;
    if (kb_.size() >= kb_.capacity()) {
      fail("more pairs than the capacity of " + std::to_string(kb_.capacity()));
    }
    try {
      kb_.add(p);
    } catch (const NncError& e) {
      fail(e.what());
    }
  }

  void checksum(const std::vector<std::string_view>& fields) {
    if (!columns_seen_)
      fail("checksum before the header records (format, scaling, params, columns)");
    expect_count(fields, 3, "checksum record");
    if (fields[1] != "fnv1a64") fail("unknown checksum kind " + text::quote(fields[1]));
    const std::string actual = kb_checksum(checksummed_);
    if (fields[2] != actual) {
      fail("checksum mismatch: the file says " + text::quote(fields[2]) + ", its records give '" +
           actual + "' (edited or corrupted?)");
    }
    done_ = true;
  }

  std::string file_;
  KnowledgeBase kb_;
  std::size_t line_ = 0;
  std::string checksummed_;
  bool format_seen_ = false;
  bool scaling_seen_ = false;
  bool params_seen_ = false;
  bool columns_seen_ = false;
  bool done_ = false;
};

std::string system_error(const std::string& what, int err) {
  return what + ": " + std::strerror(err);
}

void write_all(int fd, const std::string& data, const std::string& file) {
  std::size_t written = 0;
  while (written < data.size()) {
    const ssize_t n = ::write(fd, data.data() + written, data.size() - written);
    if (n < 0) {
      const int err = errno;
      if (err == EINTR) continue;
      throw KnowledgeBaseError(file, 0, system_error("cannot write", err));
    }
    written += static_cast<std::size_t>(n);
  }
}

/// Owns the temporary file until it is renamed; removes it if anything fails before.
class TempFile {
 public:
  explicit TempFile(std::filesystem::path path) : path_(std::move(path)) {
    fd_ = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
    if (fd_ < 0) {
      const int err = errno;
      throw KnowledgeBaseError(path_.string(), 0, system_error("cannot create", err));
    }
  }
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  ~TempFile() {
    if (fd_ >= 0) ::close(fd_);
    if (!renamed_) ::unlink(path_.c_str());
  }
  void write_and_sync(const std::string& data) {
    write_all(fd_, data, path_.string());
    if (::fsync(fd_) != 0) {
      const int err = errno;
      throw KnowledgeBaseError(path_.string(), 0, system_error("cannot fsync", err));
    }
    const int rc = ::close(fd_);
    fd_ = -1;
    if (rc != 0) {
      const int err = errno;
      throw KnowledgeBaseError(path_.string(), 0, system_error("cannot close", err));
    }
  }
  void rename_to(const std::filesystem::path& target) {
    if (::rename(path_.c_str(), target.c_str()) != 0) {
      const int err = errno;
      throw KnowledgeBaseError(target.string(), 0, system_error("cannot rename into place", err));
    }
    renamed_ = true;
  }

 private:
  std::filesystem::path path_;
  int fd_ = -1;
  bool renamed_ = false;
};

void sync_directory(const std::filesystem::path& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;  // the data is already durable in the file; best effort for the name
  (void)::fsync(fd);
  ::close(fd);
}

}  // namespace

std::string kb_checksum(std::string_view records) {
  std::uint64_t hash = 14695981039346656037ull;
  for (const char c : records) {
    hash ^= static_cast<unsigned char>(c);
    hash *= 1099511628211ull;
  }
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(hash));
  return hex;
}

std::string format_knowledge_base(const KnowledgeBase& kb, std::string_view header) {
  std::string out;
  for (const auto line : text::split_lines(header, nullptr)) {
    out += line.empty() ? "#\n" : "# " + std::string(line) + "\n";
  }
  const std::string records = record_lines(kb);
  return out + records + "checksum,fnv1a64," + kb_checksum(records) + "\n";
}

KnowledgeBase parse_knowledge_base(std::string_view text, const std::string& file_name,
                                   std::size_t capacity) {
  if (capacity == 0) {
    std::size_t rows = 0;
    for (const auto line : text::split_lines(text, nullptr)) {
      if (text::trim(line).starts_with("pair")) ++rows;
    }
    capacity = std::max(KnowledgeBase::kDefaultCapacity, rows);
  }
  return KbParser(file_name, capacity).run(text);
}

namespace {

// O_NONBLOCK: opening a FIFO must not wait for a writer; fstat then refuses it.
std::string read_regular_file(const std::filesystem::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    const int err = errno;
    throw KnowledgeBaseError(path.string(), 0, system_error("cannot open", err));
  }
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    const int err = errno;
    throw KnowledgeBaseError(path.string(), 0, system_error("cannot stat", err));
  }
  if (!S_ISREG(st.st_mode)) {
    const char* what = S_ISDIR(st.st_mode)    ? "a directory"
                       : S_ISFIFO(st.st_mode) ? "a FIFO"
                       : S_ISCHR(st.st_mode)  ? "a character device"
                                              : "not a regular file";
    throw KnowledgeBaseError(path.string(), 0, std::string("not a knowledge base file: ") + what);
  }
  std::string out;
  std::array<char, 65536> buf{};
  for (;;) {  // read to the end, never past the limit (a /proc file reports size 0)
    const ssize_t n = ::read(fd, buf.data(), buf.size());
    if (n < 0) {
      const int err = errno;
      if (err == EINTR) continue;
      throw KnowledgeBaseError(path.string(), 0, system_error("read error", err));
    }
    if (n == 0) return out;
    out.append(buf.data(), static_cast<std::size_t>(n));
    if (out.size() > kMaxKbFileBytes) {
      throw KnowledgeBaseError(
          path.string(), 0,
          "larger than " + std::to_string(kMaxKbFileBytes) + " bytes: not a knowledge base file");
    }
  }
}

}  // namespace

KnowledgeBase load_knowledge_base(const std::filesystem::path& path, std::size_t capacity) {
  return parse_knowledge_base(read_regular_file(path), path.string(), capacity);
}

std::size_t remove_stale_temporaries(const std::filesystem::path& path) {
  const std::filesystem::path dir = path.has_parent_path() ? path.parent_path() : ".";
  std::string prefix(1, '.');  // the naming save_knowledge_base uses
  prefix.append(path.filename().string()).append(".tmp.");
  std::size_t removed = 0;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (!name.starts_with(prefix) || !entry.is_regular_file(ec)) continue;
    // ".<name>.tmp.<pid>.<n>": a save by a process still alive may be under way.
    const long pid = std::strtol(name.c_str() + prefix.size(), nullptr, 10);
    if (pid <= 0) continue;
    if (::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;
    if (std::filesystem::remove(entry.path(), ec)) ++removed;
  }
  return removed;
}

void save_knowledge_base(const KnowledgeBase& kb, const std::filesystem::path& path,
                         std::string_view header) {
  const std::string text = format_knowledge_base(kb, header);
  const std::filesystem::path dir = path.has_parent_path() ? path.parent_path() : ".";
  static std::atomic<int> counter{0};
  std::string temp_name(1, '.');  // hidden, same directory: rename() stays atomic
  temp_name.append(path.filename().string());
  temp_name.append(".tmp.").append(std::to_string(::getpid()));
  temp_name.append(".").append(std::to_string(++counter));
  const std::filesystem::path temp = dir / temp_name;
  TempFile file(temp);
  file.write_and_sync(text);
  file.rename_to(path);
  sync_directory(dir);
}

}  // namespace rac::nnc
