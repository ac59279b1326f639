// rac: the Robotic Assembly Controller's command-line entry point.
#include <CLI/CLI.hpp>
#include <iostream>

#include "rt/cell/doctor.hpp"

int main(int argc, char** argv) {
  CLI::App app{"rac - the Robotic Assembly Controller"};
  app.require_subcommand(1);
  auto* doctor = app.add_subcommand("doctor", "report the machine's real-time capabilities");
  CLI11_PARSE(app, argc, argv);
  if (doctor->parsed()) return rac::cell::run_doctor(std::cout);
  return 0;
}
