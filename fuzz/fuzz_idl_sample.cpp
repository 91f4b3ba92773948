// libFuzzer targets for the IDL topic types: the input bytes are one sample's serialized payload as it
// arrives from the bus (encapsulation header + CDR). One executable, fcs_fuzz_idl, serves every type;
// the type comes from the name it is run as (fcs_fuzz_idl_surface_command -> SurfaceCommand, links
// made by fuzz/CMakeLists.txt), so each type has its own target, corpus and reproducer. Each input
// goes through what a service does with a received sample:
//   1. deserialize through the type support every process registers, CheckedPubSubType<<Type>PubSubType>
//      (fcs/dds/bus.hpp). Returning false is the rejection (Fast DDS drops the sample, the service
//      counts it as malformed). Any exception escaping is a bug: the DataReader of Fast DDS 2.9 calls
//      the type's deserialize directly, so it would escape take_next_sample() on the listener thread
//      and end the service.
//   2. the conversion to the plain bus type (from_dds) and the transport's value check
//      (bus::check_values), then what the node does with an accepted sample: for a loop topic, a
//      StepGate (lockstep and realtime) and the conversions the nodes read it through; for
//      fcs/fault_command, fault_request_of, validate_fault and ActuatorStage::schedule_fault
//      (std::invalid_argument is the documented refusal), then actuator steps at its activation time;
//      for status, health and events, what the services and fcs-monitor read of them; for a
//      diagnosis, the allocator's view of it.
// Oracles: no crash, no sanitizer report (ASan + UBSan), no other exception, and SPEC §9's rule
// that nothing non-finite is applied: every number of an accepted sample that a consumer uses is
// finite, and an accepted fault leaves the surfaces' outputs finite.
#include "fcs/actuator.hpp"
#include "fcs/components.hpp"
#include "fcs/config/loader.hpp"
#include "fcs/dds/bus.hpp"
#include "fcs/fault.hpp"
#include "fcs/fdir.hpp"
#include "fcs/idl/fcsPubSubTypes.h"
#include "fcs/node/node.hpp"
#include "fcs/node/samples.hpp"

#include <fastcdr/exceptions/Exception.h>
#include <fastdds/rtps/common/SerializedPayload.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <string>
#include <typeinfo>

namespace {

using namespace fcs;
using fcs::dds::CheckedPubSubType;
const char* g_type = "?";  // the IDL type under test, for messages

[[noreturn]] void bug(const std::string& what) {
  std::fprintf(stderr, "fuzz_idl_sample(%s): %s\n", g_type, what.c_str());
  std::abort();
}

// Plausibility bounds of the kind config/services.yaml gives (the values do not matter to the
// checks' logic; fixed here so the target does not depend on that file's current contents).
bus::SampleLimits limits() {
  bus::SampleLimits l;
  l.angle_abs_max_rad = 1.0;
  l.rate_abs_max_rad_s = 10.0;
  l.angular_acceleration_abs_max_rad_s2 = 1000.0;
  return l;
}

// The paper run's step discipline: 20 s at 1 kHz.
constexpr std::int64_t kSteps = 20000;
constexpr double kDt = 0.001;

template <std::size_t N>
void require_finite(const std::array<double, N>& a, const char* field) {
  for (std::size_t i = 0; i < N; ++i) {
    if (!std::isfinite(a[i]))
      bug(std::string("accepted a sample with non-finite ") + field + "[" + std::to_string(i) + "]");
  }
}
void require_finite(double v, const char* field) {
  if (!std::isfinite(v)) bug(std::string("accepted a sample with non-finite ") + field);
}
template <class Vector>
void require_finite_vector(const Vector& v, const char* field) {
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i]))
      bug(std::string("accepted a sample whose ") + field + "[" + std::to_string(i) + "] reads non-finite");
  }
}

// A loop sample: validated as a service's reader and its node do, by the value check, a fresh
// realtime gate and a lockstep gate that has accepted step 99 (so stale, duplicate and
// out-of-sequence are reachable).
template <class T>
bool accepted_loop_sample(const T& s) {
  const bool values_ok = !bus::check_values(s, limits()).has_value();
  node::StepGate realtime(kSteps, kDt, false);
  node::StepGate lockstep(kSteps, kDt, true);
  lockstep.accept(99);
  lockstep.set_ceiling(200);
  const bool realtime_ok = values_ok && !realtime.check(s.step, s.sim_time_s).has_value();
  const bool lockstep_ok = values_ok && !lockstep.check(s.step, s.sim_time_s).has_value();
  if (realtime_ok || lockstep_ok) {
    if (s.step < 0 || s.step >= kSteps) bug("accepted a step outside the run");
    require_finite(s.sim_time_s, "sim_time_s");
  }
  if (lockstep_ok && s.step != 100) bug("lockstep gate accepted a step other than the next one");
  return realtime_ok || lockstep_ok;
}

void require_finite_lineage(const node::Lineage& l) {
  require_finite_vector(l.r, "lineage r");
  require_finite_vector(l.v, "lineage v");
  require_finite_vector(l.u, "lineage u");
}

void consume(const bus::AircraftState& s) {
  if (!accepted_loop_sample(s)) return;
  require_finite(s.x, "x");
  require_finite_vector(node::state_of(s), "x");
}
void consume(const bus::Reference& s) {
  if (!accepted_loop_sample(s)) return;
  require_finite(s.r, "r");
}
void consume(const bus::VirtualCommand& s) {
  if (!accepted_loop_sample(s)) return;
  require_finite(s.v, "v");
  require_finite_lineage(node::lineage_of(s));  // r, passed on by the allocator
  (void)node::diagnostics_of(s);
}
void consume(const bus::SurfaceCommand& s) {
  if (!accepted_loop_sample(s)) return;
  require_finite(s.u, "u");
  require_finite_lineage(node::lineage_of(s));  // r, v: passed on by the actuator_bank to the plant's trace
  (void)node::allocation_of(s);
}
void consume(const bus::SurfaceState& s) {
  if (!accepted_loop_sample(s)) return;
  require_finite(s.gamma, "gamma");
  require_finite_lineage(node::lineage_of(s));  // the plant's trace row
  // The allocator applies the health a surface state carries.
  for (int i = 0; i < kSurfaces; ++i) {
    const SurfaceAllocationHealth h = allocation_health(node::health_of(s, i), 1.12);
    require_finite(h.effectiveness, "effectiveness");
    if (h.position_fixed) require_finite(h.fixed_position_rad, "fixed_position_rad");
  }
}

// The allocator's view of a diagnosis (reconfiguration: detected).
void consume(const bus::SurfaceDiagnosis& s) {
  if (!accepted_loop_sample(s)) return;
  for (const SurfaceDiagnosis& x : node::diagnoses_of(s)) {
    const SurfaceAllocationHealth h = allocation_health(x, 1.12);
    require_finite(h.effectiveness, "effectiveness");
    if (h.position_fixed) require_finite(h.fixed_position_rad, "position_rad or stuck_position_rad");
  }
}

// What the plant (metrics), fcs-monitor and fcs-record's readers take of an event.
void consume(const bus::Event& e) {
  if (bus::check_values(e, limits()) || node::check_event(e)) return;
  const node::EventRecord r = node::event_of(e);
  (void)fcs::event_name(r.id);
  (void)fcs::severity_name(r.severity);
  if (r.surface >= kSurfaces) bug("accepted an event on surface " + std::to_string(r.surface));
}

// fcs/fault_command as the actuator_bank node handles it (ActuatorBankNode::on_fault_command).
const AircraftModel& aircraft() {
  static const AircraftModel m = config::load_aircraft(std::string(FCS_SOURCE_DIR) + "/config/aircraft/ice101.yaml");
  return m;
}
const ActuatorPreset& preset() {
  static const ActuatorPreset p =
      config::load_actuator_preset(std::string(FCS_SOURCE_DIR) + "/config/actuators/backlash.yaml");
  return p;
}
void consume(const bus::FaultCommand& c) {
  const node::FaultRequest r = node::fault_request_of(c);
  (void)node::fault_type_msg_name(c.type);
  if (!r.error.empty()) return;
  if (r.surface < 0 || r.surface >= kSurfaces) bug("fault_request_of accepted a surface index out of range");
  if (bus::check_values(c, limits())) return;  // refused (counted and reported by actuator_bank)
  ActuatorStage stage(ActuatorBank(aircraft().limits, preset()));
  if (r.clear) {
    stage.clear_faults(r.surface);
    return;
  }
  if (!validate_fault(r.spec, aircraft().limits[static_cast<std::size_t>(r.surface)]).empty()) return;
  try {
    stage.schedule_fault(r.surface, r.spec);
  } catch (const std::invalid_argument&) {
    return;  // refused (counted and reported by actuator_bank)
  }
  // Accepted: run the actuators across the activation time and a little after.
  SurfaceVector u = SurfaceVector::Constant(0.05);
  const double t0 = r.spec.activation_s;
  for (int k = 0; k < 4; ++k) {
    const double t = k == 0 ? 0.0 : t0 + (k - 1) * kDt;
    const SurfaceVector gamma = stage.step(u, t, kDt);
    for (int i = 0; i < kSurfaces; ++i) {
      if (!std::isfinite(gamma[i]))
        bug("an accepted fault command made surface " + std::to_string(i) + "'s output non-finite");
    }
    const SurfaceHealth h = stage.health(r.surface, t);
    if (!std::isfinite(h.effectiveness)) bug("an accepted fault command made the effectiveness non-finite");
  }
}

// What the services (peer status) and fcs-monitor read of these.
void consume(const bus::SurfaceHealth& h) {
  if (bus::check_values(h, limits())) return;
  (void)node::fault_type_msg_name(h.active_fault);
  (void)surface_index(h.surface);
}
void consume(const bus::ServiceStatus& s) {
  if (bus::check_values(s, limits())) return;
  const node::PeerStatus p = node::peer_status_of(s);
  (void)node::state_name(p.state);
  (void)node::rejected_total(s);
}

template <class Sample, class SampleType>
int run_one(const std::uint8_t* data, std::size_t size) {
  static CheckedPubSubType<SampleType> type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(size));
  if (size > 0) std::memcpy(payload.data, data, size);
  payload.length = static_cast<std::uint32_t>(size);
  Sample sample = fcs::dds::blank<Sample>();
  bool ok = false;
  try {
    ok = type.deserialize(&payload, &sample);
  } catch (const eprosima::fastcdr::exception::Exception& e) {
    bug(std::string("fastcdr exception escaped the services' ") + g_type + " type support: " + e.what());
  } catch (const std::exception& e) {
    bug(std::string("exception escaped ") + g_type + "PubSubType::deserialize: " + typeid(e).name() + ": " + e.what());
  } catch (...) {
    bug("non-std exception escaped deserialize");
  }
  if (!ok) return 0;  // the documented rejection: Fast DDS drops the sample
  try {
    typename fcs::dds::PlainOf<Sample>::type plain;
    fcs::dds::from_dds(sample, plain);
    consume(plain);
  } catch (const std::exception& e) {
    bug(std::string("exception escaped the consumer: ") + typeid(e).name() + ": " + e.what());
  }
  return 0;
}

struct Target {
  const char* suffix;  // of the executable's name
  const char* type;
  int (*run)(const std::uint8_t*, std::size_t);
};
const Target kTargets[] = {
    {"aircraft_state", "AircraftState", run_one<msg::AircraftState, msg::AircraftStatePubSubType>},
    {"reference", "Reference", run_one<msg::Reference, msg::ReferencePubSubType>},
    {"virtual_command", "VirtualCommand", run_one<msg::VirtualCommand, msg::VirtualCommandPubSubType>},
    {"surface_command", "SurfaceCommand", run_one<msg::SurfaceCommand, msg::SurfaceCommandPubSubType>},
    {"surface_state", "SurfaceState", run_one<msg::SurfaceState, msg::SurfaceStatePubSubType>},
    {"fault_command", "FaultCommand", run_one<msg::FaultCommand, msg::FaultCommandPubSubType>},
    {"surface_health", "SurfaceHealth", run_one<msg::SurfaceHealth, msg::SurfaceHealthPubSubType>},
    {"service_status", "ServiceStatus", run_one<msg::ServiceStatus, msg::ServiceStatusPubSubType>},
    {"surface_diagnosis", "SurfaceDiagnosis", run_one<msg::SurfaceDiagnosis, msg::SurfaceDiagnosisPubSubType>},
    {"event", "Event", run_one<msg::Event, msg::EventPubSubType>},
};
int (*g_run)(const std::uint8_t*, std::size_t) = nullptr;

}  // namespace

extern "C" int LLVMFuzzerInitialize(int* argc, char*** argv) {
  const std::string self = *argc > 0 ? (*argv)[0] : "";
  const std::string name = self.substr(self.find_last_of('/') + 1);
  const std::string prefix = "fcs_fuzz_idl_";
  for (const Target& t : kTargets) {
    if (name == prefix + t.suffix) {
      g_type = t.type;
      g_run = t.run;
    }
  }
  if (g_run == nullptr) {
    std::fprintf(stderr, "fuzz_idl_sample: run me as fcs_fuzz_idl_<type>, one of:");
    for (const Target& t : kTargets) std::fprintf(stderr, " %s%s", prefix.c_str(), t.suffix);
    std::fprintf(stderr, " (not as %s)\n", name.c_str());
    std::exit(2);
  }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) { return g_run(data, size); }
