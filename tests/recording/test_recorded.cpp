// fcs_recorded without DDS: a recording written here with fcs_mcap (payloads encoded with the IDL
// built in), read back as trace rows and as the run's events, rebuilt into a scenario that the
// loader takes with the recorded values bit for bit; the what-if checks; where two traces part.
#include "fcs/bus/bus_table.hpp"
#include "fcs/config/loader.hpp"
#include "fcs/idl_cdr.hpp"
#include "fcs/idl_text.hpp"
#include "fcs/mcap/writer.hpp"
#include "fcs/recorded/recording.hpp"
#include "fcs/recorded/refly.hpp"
#include "fcs/recording/manifest.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using fcs::idl::Kind;
using fcs::idl::Value;

Value num(double x) {
  Value v;
  v.kind = Kind::Float64;
  v.f = x;
  return v;
}
Value whole(std::int64_t x) {
  Value v;
  v.kind = Kind::Int64;
  v.i = x;
  v.u = static_cast<std::uint64_t>(x);
  return v;
}
Value text(const std::string& s) {
  Value v;
  v.kind = Kind::String;
  v.s = s;
  return v;
}
Value flag(bool b) {
  Value v;
  v.kind = Kind::Bool;
  v.b = b;
  return v;
}

// A recording of the given samples, each (topic, leaf path -> value); the leaves not given are zero,
// empty or their enum's first enumerator.
class RecordingWriter {
 public:
  explicit RecordingWriter(const std::string& path) : schema_(std::string(fcs::idl::fcs_idl_text())) {
    writer_.open(path);
  }
  void add(const std::string& topic, const std::map<std::string, Value>& given) {
    const std::string type = fcs::bus::topic_info(topic).type;
    if (channels_.count(topic) == 0) {
      const auto schema = writer_.add_schema(type, "omgidl", std::string(fcs::idl::fcs_idl_text()));
      channels_[topic] = writer_.add_channel(schema, topic, "cdr");
    }
    const fcs::idl::Type* root = schema_.find(type);
    ASSERT_NE(root, nullptr) << type;
    std::vector<Value> values;
    for (const fcs::idl::Leaf& leaf : fcs::idl::flatten(*root)) {
      const auto it = given.find(leaf.path);
      Value v = it != given.end() ? it->second : Value{};
      v.kind = leaf.kind;
      if (it != given.end() && (leaf.kind == Kind::UInt64 || leaf.kind == Kind::UInt32 || leaf.kind == Kind::UInt16 ||
                                leaf.kind == Kind::Octet))
        v.u = static_cast<std::uint64_t>(it->second.i);
      if (leaf.kind == Kind::Float32 || leaf.kind == Kind::Float64) v.f = it != given.end() ? it->second.f : 0.0;
      if (leaf.kind == Kind::Enum && it == given.end()) v.s = leaf.enum_type->enumerators.front();
      values.push_back(v);
    }
    const std::vector<std::uint8_t> bytes = fcs::idl::encode(*root, values);
    ++sequence_;
    writer_.write(channels_[topic], sequence_, sequence_ * 1000, sequence_ * 1000, bytes.data(), bytes.size());
  }
  void manifest(const fcs::recording::RunManifest& m) { fcs::recording::write_manifest(writer_, m); }
  void close() { writer_.close(); }

 private:
  fcs::idl::Schema schema_;
  fcs::mcap::Writer writer_;
  std::map<std::string, std::uint16_t> channels_;
  std::uint32_t sequence_ = 0;
};

std::map<std::string, Value> loop_sample(const std::string& array, int length, std::int64_t step, double base) {
  std::map<std::string, Value> m = {{"step", whole(step)}, {"sim_time_s", num(0.001 * static_cast<double>(step))}};
  for (int j = 0; j < length; ++j) m[array + "[" + std::to_string(j) + "]"] = num(base + j + 0.5 * step);
  return m;
}

std::map<std::string, Value> health(const std::string& surface, std::int64_t step, const std::string& fault,
                                    std::uint64_t fault_id, std::uint64_t last_id, bool refused = false) {
  return {{"surface", text(surface)},
          {"step", whole(step)},
          {"active_fault", text(fault)},
          {"fault_command_id", whole(static_cast<std::int64_t>(fault_id))},
          {"last_command_id", whole(static_cast<std::int64_t>(last_id))},
          {"last_command_refused", flag(refused)}};
}

std::map<std::string, Value> ack(std::uint64_t id, const std::string& service, const std::string& key,
                                 const std::string& outcome, std::int64_t step, std::vector<double> numbers) {
  std::map<std::string, Value> m = {{"request_id", whole(static_cast<std::int64_t>(id))},
                                    {"service", text(service)},
                                    {"key", text(key)},
                                    {"outcome", text(outcome)},
                                    {"step", whole(step)}};
  if (numbers.size() == 1) {
    m["setting.type"] = text("PARAMETER_NUMBER");
    m["setting.value"] = num(numbers[0]);
  } else {
    m["setting.type"] = text("PARAMETER_NUMBERS");
    m["setting.count"] = whole(static_cast<std::int64_t>(numbers.size()));
    for (std::size_t k = 0; k < numbers.size(); ++k) m["setting.values[" + std::to_string(k) + "]"] = num(numbers[k]);
  }
  if (outcome == "PARAMETER_REFUSED") m["reason"] = text(key + " must be a finite number > 0, got -1");
  return m;
}

std::string scenario_file() { return std::string(FCS_SOURCE_DIR) + "/config/scenarios/paper-deadzone.yaml"; }

bool has_note(const std::vector<std::string>& notes, const std::string& part) {
  return std::any_of(notes.begin(), notes.end(),
                     [&](const std::string& n) { return n.find(part) != std::string::npos; });
}

class Recorded : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("fcs_recorded_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    path_ = (dir_ / "run.mcap").string();
    RecordingWriter w(path_);
    w.add("fcs/service_status", {{"service", text("plant")}, {"mode", text("lockstep")}});
    // Two complete steps and a third without its surface_state.
    for (std::int64_t k = 0; k < 3; ++k) {
      w.add("fcs/aircraft_state", loop_sample("x", 5, k, 0.1));
      w.add("fcs/reference", loop_sample("r", 3, k, 0.2));
      w.add("fcs/virtual_command", loop_sample("v", 3, k, 0.3));
      w.add("fcs/surface_command", loop_sample("u", 5, k, 0.4));
      if (k < 2) w.add("fcs/surface_state", loop_sample("gamma", 5, k, 0.5));
    }
    // 11: a bias due at 1 s, in effect from step 1000, cleared (14) after step 1800.
    w.add("fcs/fault_command", {{"surface", text("left_elevon")},
                                {"command_id", whole(11)},
                                {"type", text("FAULT_BIAS")},
                                {"activation_time_s", num(1.0)},
                                {"bias_rad", num(1.0 * fcs::kRadPerDeg)}});
    w.add("fcs/surface_health", health("left_elevon", 2, "FAULT_NONE", 0, 11));
    w.add("fcs/surface_health", health("left_elevon", 1000, "FAULT_BIAS", 11, 11));
    // 12: stuck at 2 deg due at 0.5 s, but arriving at step 1200: in effect from step 1201.
    w.add("fcs/fault_command", {{"surface", text("pitch_flap")},
                                {"command_id", whole(12)},
                                {"type", text("FAULT_STUCK")},
                                {"activation_time_s", num(0.5)},
                                {"stuck_at_given_angle", flag(true)},
                                {"stuck_angle_rad", num(2.0 * fcs::kRadPerDeg)}});
    w.add("fcs/surface_health", health("pitch_flap", 1200, "FAULT_NONE", 0, 12));
    w.add("fcs/surface_health", health("pitch_flap", 1201, "FAULT_STUCK", 12, 12));
    // 13: refused.
    w.add("fcs/fault_command", {{"surface", text("right_amt")},
                                {"command_id", whole(13)},
                                {"type", text("FAULT_FLOAT")},
                                {"activation_time_s", num(0.2)}});
    w.add("fcs/surface_health", health("right_amt", 200, "FAULT_NONE", 0, 13, true));
    w.add("fcs/fault_command",
          {{"surface", text("left_elevon")}, {"command_id", whole(14)}, {"type", text("FAULT_NONE")}});
    w.add("fcs/surface_health", health("left_elevon", 1800, "FAULT_NONE", 0, 14));
    // 21 scheduled then applied at 1500 (and by the hot standby); 22 applied at 700; 23 refused; 24
    // applied at 900.
    w.add("fcs/parameter_ack", ack(21, "controller", "controller.k1", "PARAMETER_SCHEDULED", 1500, {3.5}));
    w.add("fcs/parameter_ack", ack(22, "allocator", "allocator.weights_B", "PARAMETER_APPLIED", 700, {1, 1, 2, 1, 1}));
    w.add("fcs/parameter_ack", ack(21, "controller", "controller.k1", "PARAMETER_APPLIED", 1500, {3.5}));
    w.add("fcs/parameter_ack", ack(21, "controller_standby", "controller.k1", "PARAMETER_APPLIED", 1500, {3.5}));
    w.add("fcs/parameter_ack", ack(23, "controller", "controller.k1", "PARAMETER_REFUSED", 10, {-1}));
    w.add("fcs/parameter_ack", ack(24, "controller", "controller.k2", "PARAMETER_APPLIED", 900, {0.5}));
    w.close();
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }
  fs::path dir_;
  std::string path_;
};

TEST_F(Recorded, ReadsTheTraceAndTheEvents) {
  const fcs::recorded::Recording r = fcs::recorded::read_recording(path_);
  EXPECT_EQ(r.mode, "lockstep");
  ASSERT_EQ(r.trace.size(), 2u);
  EXPECT_EQ(r.incomplete_steps, 1u);
  EXPECT_EQ(r.trace[1].step, 1);
  EXPECT_EQ(r.trace[1].t_s, 0.001);
  EXPECT_EQ(r.trace[1].x[4], 0.1 + 4 + 0.5);
  EXPECT_EQ(r.trace[1].gamma[2], 0.5 + 2 + 0.5);
  EXPECT_EQ(r.fault_commands.size(), 4u);
  EXPECT_EQ(r.health.size(), 6u);
  EXPECT_EQ(r.parameter_acks.size(), 6u);
  EXPECT_TRUE(r.damage.empty()) << r.damage;
}

TEST_F(Recorded, RebuildsFaultsAtTheStepsTheyTookEffect) {
  const fcs::Scenario s = fcs::config::load_scenario(scenario_file());
  const fcs::recorded::Reconstruction rb = fcs::recorded::reconstruct(fcs::recorded::read_recording(path_), s);
  ASSERT_EQ(rb.faults.size(), 2u);
  const auto& bias = rb.faults[0];
  EXPECT_EQ(bias.command_id, 11u);
  EXPECT_EQ(bias.step, 1000);
  EXPECT_EQ(bias.spec.activation_s, 1.0);                             // on time: its own activation time
  EXPECT_DOUBLE_EQ(bias.spec.duration_s, 0.5 * (1.8 + 1.801) - 1.0);  // cleared after step 1800
  const auto& stuck = rb.faults[1];
  EXPECT_EQ(stuck.step, 1201);
  EXPECT_EQ(stuck.spec.activation_s, fcs::step_time(1201, s.step_s));  // late: from where it took effect
  EXPECT_TRUE(has_note(rb.notes, "fault command 12"));
  EXPECT_TRUE(has_note(rb.notes, "fault command 13 (float on right_amt): left out: actuator_bank refused it"));

  ASSERT_EQ(rb.changes.size(), 3u);
  EXPECT_EQ(rb.changes[0].request_id, 22u);
  EXPECT_EQ(rb.changes[0].change.step, 700);
  EXPECT_EQ(rb.changes[0].change.value.numbers, (std::vector<double>{1, 1, 2, 1, 1}));
  EXPECT_EQ(rb.changes[1].request_id, 24u);
  EXPECT_EQ(rb.changes[2].request_id, 21u);
  EXPECT_EQ(rb.changes[2].change.step, 1500);
  EXPECT_EQ(rb.changes[2].change.value.number, 3.5);
  EXPECT_TRUE(has_note(rb.notes, "parameter request 23 (controller.k1): refused by controller"));
}

TEST_F(Recorded, TheRebuiltScenarioLoadsWithTheRecordedValues) {
  const fcs::Scenario recorded = fcs::config::load_scenario(scenario_file());
  const auto rb = fcs::recorded::reconstruct(fcs::recorded::read_recording(path_), recorded);
  const auto source = fcs::recorded::scenario_of(path_, scenario_file(), dir_.string());
  std::vector<std::string> notes;
  const std::string file = fcs::recorded::write_reflight(source, rb, {}, notes);
  EXPECT_TRUE(notes.empty());
  const fcs::Scenario s = fcs::config::load_scenario(file);
  EXPECT_EQ(s.name, recorded.name);  // metrics.json names it: the same as the run's
  ASSERT_EQ(s.faults.size(), 2u);
  EXPECT_EQ(s.faults[0].surface, 0);
  EXPECT_EQ(s.faults[0].spec.type, fcs::FaultType::kBias);
  EXPECT_EQ(s.faults[0].spec.bias_rad, 1.0 * fcs::kRadPerDeg);  // bit for bit through the degrees in the file
  EXPECT_EQ(s.faults[0].spec.id, "11");
  EXPECT_EQ(s.faults[0].spec.duration_s, rb.faults[0].spec.duration_s);
  EXPECT_EQ(s.faults[1].spec.type, fcs::FaultType::kStuck);
  ASSERT_TRUE(s.faults[1].spec.angle_rad.has_value());
  EXPECT_EQ(*s.faults[1].spec.angle_rad, 2.0 * fcs::kRadPerDeg);
  EXPECT_EQ(s.faults[1].spec.activation_s, fcs::step_time(1201, s.step_s));
  ASSERT_EQ(s.parameter_changes.size(), 3u);
  EXPECT_EQ(s.parameter_changes[0].step, 700);
  EXPECT_EQ(s.parameter_changes[0].key, "allocator.weights_B");
  EXPECT_EQ(s.parameter_changes[1].step, 900);
  EXPECT_EQ(s.parameter_changes[1].key, "controller.k2");
  EXPECT_EQ(s.parameter_changes[2].step, 1500);
  EXPECT_EQ(s.parameter_changes[2].value.number, 3.5);
}

TEST_F(Recorded, WhatIfChanges) {
  const fcs::Scenario recorded = fcs::config::load_scenario(scenario_file());
  const auto rb = fcs::recorded::reconstruct(fcs::recorded::read_recording(path_), recorded);
  const auto source = fcs::recorded::scenario_of(path_, scenario_file(), dir_.string());
  fcs::recorded::WhatIf w;
  w.sets = {{"controller.k1", "2"}};
  w.controller = "baseline";
  w.allocator = "wls";
  std::vector<std::string> notes;
  const fcs::Scenario s = fcs::config::load_scenario(fcs::recorded::write_reflight(source, rb, w, notes));
  EXPECT_EQ(s.controller.kind, fcs::ControllerKind::kBaseline);
  EXPECT_EQ(s.allocator.kind, fcs::AllocatorKind::kWls);
  ASSERT_GE(s.parameter_changes.size(), 1u);
  EXPECT_EQ(s.parameter_changes[0].step, 0);
  EXPECT_EQ(s.parameter_changes[0].key, "controller.k1");
  EXPECT_EQ(s.parameter_changes[0].value.number, 2.0);
  // controller.k2 is the adaptive controller's, not the baseline's: the recorded change is left out, said so.
  EXPECT_TRUE(has_note(notes, "parameter request 24 (controller.k2 = 0.5 from step 900): left out"))
      << (notes.empty() ? "" : notes[0]);
  EXPECT_EQ(s.parameter_changes.size(), 3u);  // --set, 22 and 21

  for (const auto& [key, value, reason] : std::vector<std::tuple<std::string, std::string, std::string>>{
           {"controller.k9", "1", "unknown key 'controller.k9'"},
           {"controller.k1", "-1", "controller.k1 must be a finite number > 0, got -1"},
           {"controller.k1", "fast", "controller.k1 takes a number, got 'fast'"},
           {"step_s", "0.002", "step_s is not tunable at run time"}}) {
    try {
      fcs::recorded::checked_setting(key, value);
      ADD_FAILURE() << key << "=" << value << " accepted";
    } catch (const fcs::recorded::ReflyUsage& e) {
      EXPECT_NE(std::string(e.what()).find(reason), std::string::npos) << e.what();
    }
  }
  // No run manifest in this recording, and no --scenario: nothing to fly.
  EXPECT_THROW(fcs::recorded::scenario_of(path_, std::nullopt, dir_.string()), fcs::recorded::ReflyUsage);
}

// With a run manifest the scenario comes from it; --scenario overrides it, and the notes say so.
TEST(RecordedManifest, TheScenarioComesFromTheRecording) {
  const fs::path dir = fs::temp_directory_path() / "fcs_recorded_manifest";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string path = (dir / "run.mcap").string();
  const std::string config = std::string(FCS_SOURCE_DIR) + "/config";
  {
    RecordingWriter w(path);
    w.manifest(fcs::recording::make_manifest(config + "/scenarios/paper-deadzone.yaml", config + "/services.yaml",
                                             config + "/qos/fcs_profiles.xml", "run-7", "lockstep"));
    w.add("fcs/aircraft_state", loop_sample("x", 5, 0, 0.1));
    w.close();
  }
  const auto s = fcs::recorded::scenario_of(path, std::nullopt, (dir / "a").string());
  EXPECT_EQ(s.scenario_file, (dir / "a" / "run-config" / "scenarios" / "paper-deadzone.yaml").string());
  EXPECT_EQ(s.mode, "lockstep");
  EXPECT_NE(s.origin.find("run manifest (scenarios/paper-deadzone.yaml, run run-7"), std::string::npos) << s.origin;
  EXPECT_TRUE(s.note.empty());
  EXPECT_EQ(fcs::config::load_scenario(s.scenario_file).name, "paper-deadzone");
  EXPECT_TRUE(fs::exists(s.services_config)) << s.services_config;
  const auto o = fcs::recorded::scenario_of(path, config + "/scenarios/paper-none.yaml", (dir / "b").string());
  EXPECT_EQ(fcs::config::load_scenario(o.scenario_file).name, "paper-none");
  EXPECT_NE(o.note.find("instead of the recording's own scenario (scenarios/paper-deadzone.yaml"), std::string::npos)
      << o.note;
  if (!HasFailure()) fs::remove_all(dir);
}

TEST(RecordedCompare, WhereTracesPart) {
  std::vector<fcs::TraceRow> a(5);
  for (std::size_t k = 0; k < a.size(); ++k) {
    a[k].step = static_cast<std::int64_t>(k);
    a[k].x[0] = 0.01 * static_cast<double>(k);
  }
  auto b = a;
  auto p = fcs::recorded::compare_traces(a, b, true, 0.01, 0.1);
  EXPECT_FALSE(p.first_step.has_value());
  EXPECT_EQ(p.compared_steps, 5);
  b[3].gamma[4] = 1e-9;
  p = fcs::recorded::compare_traces(a, b, true, 0.01, 0.1);
  ASSERT_TRUE(p.first_step.has_value());
  EXPECT_EQ(*p.first_step, 3);
  EXPECT_NE(p.first_what.find("gamma_right_amt_rad"), std::string::npos) << p.first_what;
  p = fcs::recorded::compare_traces(a, b, false, 0.01, 0.1);  // 1e-9 rad is within 0.01 deg
  EXPECT_FALSE(p.first_step.has_value());
  b[4].x[2] = 0.1 * fcs::kRadPerDeg * 1.5;  // p beyond 0.1 deg/s
  p = fcs::recorded::compare_traces(a, b, false, 0.01, 0.1);
  ASSERT_TRUE(p.first_step.has_value());
  EXPECT_EQ(*p.first_step, 4);
  b.pop_back();
  p = fcs::recorded::compare_traces(a, b, false, 0.01, 0.1);
  EXPECT_EQ(p.only_recorded, 1);
}

}  // namespace
