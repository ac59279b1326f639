#pragma once
// What a campaign reports: the per-insertion table the original cell printed, and a JSON
// document (schema in the controller issue; every count present as an integer even when 0).
#include <array>
#include <cstdint>
#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include "rt/core/latency_histogram.hpp"

namespace rac::cell {

/// One step of an insertion, for the per-insertion trace CSV and plots.
struct StepTrace {
  int step = 0;
  double time_s = 0;
  std::string motion;                  // "X+", ... or "none"
  std::array<double, 6> before{};      // steady wrench before the move [lb, lb·in]
  std::array<double, 6> after{};       // steady wrench after the move
  double f_before = 0;
  double f_after = 0;
  std::string decision;                // learn | recall | error | explore | none
  std::string reason;
  std::array<double, 6> pose{};        // pose VAL reports after the move [mm, deg]
  std::string contact_state;           // simulated cell only
};

struct InsertionReport {
  int index = 0;
  std::string parts;
  std::array<double, 3> offset{};
  std::string learning;
  std::string envelope;  // random campaigns
  int new_patterns = 0;
  std::vector<std::string> learnt_motions;
  int alignment_motions = 0;
  int exploration_motions = 0;
  int total_motions = 0;
  double processing_time_s = 0;  // NNC sensing + train + test
  double insertion_time_s = 0;   // on the clock that ran
  std::string result = "stopped";  // ok | force_limit | oscillation | timeout | alter_abort | sensor_fault | stopped
  double max_force_lb = 0;
  double mean_force_lb = 0;
  double depth_mm = 0;
  int kb_size = 0;  // knowledge base size after the insertion
  std::string comment;
  std::vector<StepTrace> steps;
};

struct AlterFigures {
  std::uint64_t cycles = 0, late = 0, repeated = 0, aborts = 0, near_misses = 0;
  double host_budget_us = 0;
  rt::LatencySummary turnaround;
};

struct SamplerFigures {
  double rate_hz = 0;
  std::uint64_t samples = 0, overruns = 0;
  rt::LatencySummary wakeup;
};

struct RtFigures {
  bool sched_fifo = false, mlockall = false, preempt_rt = false;
  std::string isolated_cpus;
};

struct CampaignReport {
  std::string campaign;
  std::string clock;  // real | sim
  std::string profile;
  std::vector<InsertionReport> insertions;
  AlterFigures alter;
  SamplerFigures sampler;
  rt::LatencySummary predict, retrain;
  RtFigures rt;
  std::vector<std::string> faults;  // safety events, in order
};

/// The report as JSON text (pretty-printed).
std::string to_json(const CampaignReport& report);
/// The original's table: insertion, offset, learning, new patterns, alignment motions, total
/// motions, NNC processing time, result, comment.
void print_table(std::ostream& out, const CampaignReport& report);
/// Writes `text` to `file` atomically (temp file, fsync, rename). @throw std::runtime_error
void write_file_atomically(const std::filesystem::path& file, const std::string& text);
/// One CSV per insertion with every step (time, motion, wrench before/after, F, decision,
/// reason, pose, contact state).
void write_traces(const std::filesystem::path& dir, const CampaignReport& report);

}  // namespace rac::cell
