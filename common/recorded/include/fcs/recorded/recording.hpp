// What a recording says about its run, read with the IDL recorded in the file (no DDS): the flight
// as trace rows (fcs/recorded/trace.hpp), the fault commands with the surface health that echoes
// them, the parameter acknowledgements and the loop's mode; and, from those, the run's events as
// entries of its scenario -- `faults:` at the step each fault command took effect, and
// `parameter_changes:` at the step each request was in force from -- so that a flight of the
// scenario with them (fly(), the nodes fcs-sim and the services run) does what the run did.
#pragma once

#include "fcs/bus/types.hpp"
#include "fcs/fault.hpp"
#include "fcs/parameters.hpp"
#include "fcs/scenario.hpp"
#include "fcs/trace.hpp"

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace fcs::recorded {

// A surface_health report as the reconstruction needs it.
struct HealthReport {
  int surface = -1;  // index in kSurfaceNames
  std::int64_t step = -1;
  bus::FaultType active_fault = bus::FaultType::FAULT_NONE;
  std::uint64_t fault_command_id = 0;
  std::uint64_t last_command_id = 0;
  bool last_command_refused = false;
};

struct Recording {
  std::string path;
  std::vector<TraceRow> trace;  // the complete loop steps, in step order
  std::uint64_t incomplete_steps = 0;
  std::vector<bus::FaultCommand> fault_commands;  // in recorded order
  std::vector<HealthReport> health;               // in recorded order
  std::vector<bus::ParameterAck> parameter_acks;  // in recorded order
  std::string mode;                               // "lockstep" or "realtime" (service_status); "" unknown
  std::uint64_t messages = 0;
  std::string damage;  // the reader's report when the file is damaged (everything before it was read)
};

// Reads the whole file. Throws std::runtime_error naming the file when it cannot be read at all;
// a damaged file is read up to the damage (Recording::damage says where).
Recording read_recording(const std::string& path);

// One fault command that took effect, as a `faults:` entry: the keys and texts the scenario file
// takes (angles in degrees, shortest text that loads back to the recorded radians) and the spec the
// loaded entry must equal.
struct FaultEntry {
  std::uint64_t command_id = 0;
  int surface = 0;
  std::int64_t step = 0;  // the first step it acted on
  FaultSpec spec;
  std::vector<std::pair<std::string, std::string>> yaml;
};

struct ChangeEntry {
  std::uint64_t request_id = 0;
  std::string service;
  ParameterChange change;  // step: the first step it was in force
};

struct Reconstruction {
  std::vector<FaultEntry> faults;    // in the order they took effect
  std::vector<ChangeEntry> changes;  // in step order (arrival order within a step)
  std::vector<std::string> notes;    // what was left out or is not exact, and why
};

// The run's fault commands and parameter changes as scenario entries. `scenario`: the recorded
// run's (its step, duration and surfaces). A command refused, never acknowledged or that never
// took effect, and a request refused or only scheduled, is left out with a note.
Reconstruction reconstruct(const Recording& r, const Scenario& scenario);

// The shortest text of x in degrees that a scenario file's `*_deg` key loads back to `rad` exactly
// (the loader multiplies by kRadPerDeg); the nearest otherwise, with exact = false.
std::string degrees_text(double rad, bool* exact = nullptr);

}  // namespace fcs::recorded
