// Sample validation (SPEC §9): a loop sample that is NaN/Inf or out of range, or written by a
// participant other than its topic's producer, is rejected -- counted, logged and never applied. The
// step discipline (stale, duplicate, out of sequence) is the nodes' (fcs/node/node.hpp StepGate).
#pragma once

#include "fcs/config/services.hpp"
#include "fcs/idl/fcs.h"
#include "fcs/node/node.hpp"

#include <array>
#include <cstdint>
#include <optional>
#include <string>

namespace fcs::service {

using node::kRejectionKinds;
using node::Rejection;
using node::rejection_name;
using node::RejectionCounters;
using node::StepGate;
using node::Verdict;

// Value checks: every number finite and within the configured plausibility bounds.
std::optional<Verdict> check_values(const msg::AircraftState& s, const config::SampleLimits& l);
std::optional<Verdict> check_values(const msg::Reference& s, const config::SampleLimits& l);
std::optional<Verdict> check_values(const msg::VirtualCommand& s, const config::SampleLimits& l);
std::optional<Verdict> check_values(const msg::SurfaceCommand& s, const config::SampleLimits& l);
std::optional<Verdict> check_values(const msg::SurfaceState& s, const config::SampleLimits& l);
std::optional<Verdict> check_values(const msg::SurfaceDiagnosis& s, const config::SampleLimits& l);
// An event's id, severity and surface known, its step and time finite.
std::optional<Verdict> check_values(const msg::Event& e);

// Who may write (SPEC §2, §9): a loop topic has one producer, and a sample from a participant of
// any other name -- a second publisher on the topic -- is rejected (kUnexpectedWriter), however
// plausible its values. `participant` is the writing participant's name ("" if not discovered).
std::optional<Verdict> check_writer(const char* topic_name, const std::string& participant);

}  // namespace fcs::service
