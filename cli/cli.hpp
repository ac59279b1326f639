#pragma once
// The command line every RAC tool shares:
//   --version           "TOOL VERSION (git REVISION)" on stdout, exit 0
//   exit codes          0 ok, 1 failure, 2 usage (CLI11's own codes never leak out)
//   --help              defaults shown, the exit codes in the footer
//   an unknown subcommand is named ("rac: unknown subcommand 'bogus' (one of: ...)")
// Use: rac::cli::prepare(app, "rac") before adding options, then RAC_CLI_PARSE(app, argc, argv).
#include <CLI/CLI.hpp>
#include <iostream>
#include <optional>
#include <string>

#include "cli/version.hpp"

namespace rac::cli {

inline constexpr int kOk = 0;
inline constexpr int kFailure = 1;
inline constexpr int kUsage = 2;

inline constexpr const char* kExitCodesFooter =
    "Exit codes: 0 ok, 1 failure, 2 usage error (bad option or argument).";

/// "TOOL 0.1.0 (git 1a2b3c4d5e6f)".
inline std::string version_line(const std::string& tool) {
  return tool + " " + kVersion + " (git " + kGitRevision + ")";
}

/// Call before adding options or subcommands (both inherit the option defaults).
inline void prepare(CLI::App& app, const std::string& tool) {
  app.name(tool);
  app.set_version_flag("--version", version_line(tool), "print the version and exit");
  app.option_defaults()->always_capture_default();
  app.footer(kExitCodesFooter);
}

namespace detail {

inline void add_footers(CLI::App& app) {
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) {
    if (sub->get_footer().empty()) sub->footer(kExitCodesFooter);
    add_footers(*sub);
  }
}

/// The first argument names a subcommand or an option the app does not have (only for apps
/// that require a subcommand: CLI11 would only say "A subcommand is required").
inline std::optional<std::string> unknown_first_argument(CLI::App& app, int argc, char** argv) {
  if (argc < 2 || app.get_require_subcommand_min() == 0) return std::nullopt;
  const std::string first = argv[1];
  if (first.empty()) return std::nullopt;
  if (first.front() == '-') {
    // An option before any subcommand must be one of the app's own (--help, --version).
    const std::string name = first.substr(0, first.find('='));
    if (app.get_option_no_throw(name) != nullptr) return std::nullopt;
    return "unknown option '" + name + "'";
  }
  const auto subs = app.get_subcommands([](CLI::App*) { return true; });
  for (const CLI::App* sub : subs) {
    if (sub->check_name(first)) return std::nullopt;
  }
  std::string names;
  for (const CLI::App* sub : subs) names += (names.empty() ? "" : ", ") + sub->get_name();
  return "unknown subcommand '" + first + "' (one of: " + names + ")";
}

}  // namespace detail

/// Parses the command line. @return an exit code when the tool must stop now (help, version:
/// 0; a usage error, printed on stderr: 2), nullopt when it should go on.
inline std::optional<int> parse(CLI::App& app, int argc, char** argv) {
  detail::add_footers(app);
  if (const auto unknown = detail::unknown_first_argument(app, argc, argv)) {
    std::cerr << app.get_name() << ": " << *unknown << "\n";
    return kUsage;
  }
  try {
    app.parse(argc, argv);
    return std::nullopt;
  } catch (const CLI::CallForHelp& e) {
    (void)app.exit(e);
    return kOk;
  } catch (const CLI::CallForAllHelp& e) {
    (void)app.exit(e);
    return kOk;
  } catch (const CLI::CallForVersion& e) {
    (void)app.exit(e);
    return kOk;
  } catch (const CLI::ParseError& e) {
    std::cerr << app.get_name() << ": " << e.what() << " (see --help)\n";
    return kUsage;
  }
}

}  // namespace rac::cli

/// CLI11_PARSE with RAC's exit codes.
#define RAC_CLI_PARSE(app, argc, argv)                                                            \
  do {                                                                                            \
    if (const auto rac_cli_exit = ::rac::cli::parse((app), (argc), (argv))) return *rac_cli_exit; \
  } while (false)
