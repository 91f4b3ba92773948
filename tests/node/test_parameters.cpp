// Run-time parameters at a node (Tunables): a request is refused with the key and the reason and
// changes nothing (out of range, unknown key, wrong type, not tunable, a step already flown, a step
// named in realtime), a good one is acknowledged with the step it takes effect at and is an event;
// a lockstep request for step K flies exactly as the scenario's parameter_changes for step K.
#include "fcs/components.hpp"
#include "fcs/config/parameters.hpp"
#include "fcs/loop/fly.hpp"
#include "fcs/node/controller.hpp"
#include "fcs/node/guidance.hpp"

#include "node_harness.hpp"

namespace fcs::test {
namespace {

StateVector some_state(std::int64_t k) {
  return (StateVector() << 0.01 * std::sin(0.01 * k), 0.002, 0.03 * std::cos(0.02 * k), -0.01, 0.004).finished();
}

bus::Reference reference_sample(const Scenario& s, std::int64_t k) {
  bus::Reference r;
  r.step = k;
  r.sim_time_s = step_time(k, s.step_s);
  r.r = {0.05, 0.0, 0.1};
  return r;
}

struct ControllerRig {
  ControllerRig(const Scenario& s, bus::Mode mode) : node("controller", s, mode, shipped_settings(), io) {
    node.publish_command = [this](const bus::VirtualCommand& v) { published.push_back(v); };
    node.parameters()->publish_ack = [this](const bus::ParameterAck& a) { acks.push_back(a); };
    node.parameters()->publish_value = [this](const bus::ParameterValue& v) { values.push_back(v); };
  }
  // Lockstep steps [from, to): reference then state.
  void fly(std::int64_t from, std::int64_t to, const Scenario& s) {
    for (std::int64_t k = from; k < to; ++k) {
      node.on_reference(reference_sample(s, k), io.now());
      node.on_state(state_sample(s, k, some_state(k)), io.now());
    }
  }
  FakeIo io;
  node::ControllerNode node;
  std::vector<bus::VirtualCommand> published;
  std::vector<bus::ParameterAck> acks;
  std::vector<bus::ParameterValue> values;
};

bus::ParameterRequest request(std::uint64_t id, const std::string& key, const TunableValue& v, std::int64_t at) {
  bus::ParameterRequest r;
  r.request_id = id;
  r.key = key;
  r.setting = node::setting_sample(v);
  r.at_step = at;
  return r;
}

TunableValue number(double x, const std::string& unit = "") {
  TunableValue v;
  v.number = x;
  v.unit = unit;
  return v;
}

TunableValue name_value(const std::string& n) {
  TunableValue v;
  v.type = TunableValue::Type::kName;
  v.name = n;
  return v;
}

struct Refusal {
  const char* label;
  const char* key;
  TunableValue value;
  const char* reason;  // a part of the acknowledgement's reason
};

TEST(Parameters, BadRequestsAreRefusedWithTheKeyAndTheReasonAndChangeNothing) {
  const Scenario s = load("paper-deadzone");
  const std::vector<Refusal> cases = {
      {"out of range", "controller.k1", number(-2.0), "controller.k1 must be a finite number > 0, got -2"},
      {"unknown key", "controller.k9", number(2.0), "unknown key 'controller.k9'"},
      {"wrong type", "controller.k1", name_value("fast"), "controller.k1 takes a number, not a name"},
      {"wrong unit", "controller.k1", number(2.0, "deg"), "controller.k1 has no unit, the value is given in deg"},
      {"not tunable", "controller.riccati_J_diagonal", number(2.0),
       "controller.riccati_J_diagonal is not tunable at run time"},
  };
  ControllerRig rig(s, bus::Mode::kLockstep);
  ControllerRig untouched(s, bus::Mode::kLockstep);
  rig.fly(0, 10, s);
  std::uint64_t id = 100;
  for (const Refusal& c : cases) {
    rig.node.parameters()->on_request(request(++id, c.key, c.value, 50));
    ASSERT_FALSE(rig.acks.empty()) << c.label;
    const bus::ParameterAck& a = rig.acks.back();
    EXPECT_EQ(a.request_id, id) << c.label;
    EXPECT_EQ(a.outcome, bus::ParameterOutcome::PARAMETER_REFUSED) << c.label;
    EXPECT_NE(a.reason.find(c.reason), std::string::npos) << c.label << ": " << a.reason;
    EXPECT_EQ(a.step, 9) << c.label << ": refused at the service's last step";
  }
  EXPECT_EQ(rig.acks.size(), cases.size());
  EXPECT_EQ(rig.io.rejections.size(), cases.size()) << "each refusal a counted rejection";
  for (const auto& r : rig.io.rejections) EXPECT_EQ(r.topic, bus::topic::kParameterRequest);
  rig.fly(10, 100, s);
  untouched.fly(0, 100, s);
  ASSERT_EQ(rig.published.size(), untouched.published.size());
  for (std::size_t i = 0; i < rig.published.size(); ++i) ASSERT_EQ(rig.published[i].v, untouched.published[i].v) << i;
  EXPECT_TRUE(rig.io.events.empty());
}

TEST(Parameters, AKeyOfAnotherControllerTypeIsRefused) {
  const Scenario s = load("paper-deadzone-baseline");
  ControllerRig rig(s, bus::Mode::kLockstep);
  rig.node.parameters()->on_request(request(1, "controller.k2", number(2.0), 50));
  ASSERT_EQ(rig.acks.size(), 1u);
  EXPECT_EQ(rig.acks[0].outcome, bus::ParameterOutcome::PARAMETER_REFUSED);
  EXPECT_EQ(rig.acks[0].reason,
            "controller.k2 applies only when controller.type is adaptive_nn; in this run it is baseline");
}

TEST(Parameters, AStepFlownAlreadyOrBeyondTheRunIsRefused) {
  const Scenario s = load("paper-deadzone");
  ControllerRig rig(s, bus::Mode::kLockstep);
  rig.fly(0, 20, s);
  rig.node.parameters()->on_request(request(1, "controller.k1", number(2.0), 19));
  rig.node.parameters()->on_request(request(2, "controller.k1", number(2.0), s.steps()));
  ASSERT_EQ(rig.acks.size(), 2u);
  EXPECT_EQ(rig.acks[0].reason, "step 19 is flown already (controller is at step 19)");
  EXPECT_EQ(rig.acks[1].reason, "step 20000 is beyond the run's last step 19999");
  rig.node.parameters()->on_request(request(1, "controller.k1", number(-1.0), 30));  // the same id again: answered once
  EXPECT_EQ(rig.acks.size(), 2u);
}

TEST(Parameters, ALockstepRequestForStepKFliesAsTheScenariosChangeAtStepK) {
  const Scenario s = load("paper-deadzone");
  Scenario scheduled = s;
  ParameterChange c;
  c.step = 40;
  c.key = "controller.k1";
  c.value = config::tunable_value_of_text("controller.k1", "3.5");
  c.source = "parameter_changes[0]";
  scheduled.parameter_changes = {c};

  ControllerRig by_request(s, bus::Mode::kLockstep);
  ControllerRig by_scenario(scheduled, bus::Mode::kLockstep);
  ControllerRig unchanged(s, bus::Mode::kLockstep);
  by_request.fly(0, 5, s);
  by_request.node.parameters()->on_request(request(7, "controller.k1", c.value, 40));
  ASSERT_EQ(by_request.acks.size(), 1u);
  EXPECT_EQ(by_request.acks[0].outcome, bus::ParameterOutcome::PARAMETER_SCHEDULED);
  EXPECT_EQ(by_request.acks[0].step, 40);
  by_request.fly(5, 80, s);
  by_scenario.fly(0, 80, s);
  unchanged.fly(0, 80, s);

  ASSERT_EQ(by_request.acks.size(), 2u);
  EXPECT_EQ(by_request.acks[1].outcome, bus::ParameterOutcome::PARAMETER_APPLIED);
  EXPECT_EQ(by_request.acks[1].step, 40);
  EXPECT_EQ(by_request.acks[1].reason, "controller.k1 = 3.5 (was 1.5)");
  for (std::int64_t k = 0; k < 80; ++k) {
    const auto i = static_cast<std::size_t>(k);
    ASSERT_EQ(by_request.published[i].v, by_scenario.published[i].v) << "step " << k;
    if (k < 40) {
      ASSERT_EQ(by_request.published[i].v, unchanged.published[i].v) << "step " << k;
    }
  }
  EXPECT_NE(by_request.published[40].v, unchanged.published[40].v) << "k1 in force from step 40";
  for (const ControllerRig* r : {&by_request, &by_scenario}) {
    ASSERT_EQ(r->io.events.size(), 1u);
    EXPECT_EQ(r->io.events[0].id, EventId::kParameterChanged);
    EXPECT_EQ(r->io.events[0].step, 40);
  }
  EXPECT_EQ(by_request.io.events[0].text, "controller.k1 = 3.5 (was 1.5) from step 40 (request 7)");
  // The value in force went out with its step and request.
  const bus::ParameterValue* k1 = nullptr;
  for (const bus::ParameterValue& v : by_request.values) {
    if (v.key == "controller.k1") k1 = &v;
  }
  ASSERT_NE(k1, nullptr);
  EXPECT_EQ(k1->setting.value, 3.5);
  EXPECT_EQ(k1->step, 40);
  EXPECT_EQ(k1->request_id, 7u);
}

TEST(Parameters, RealtimeAppliesARequestAtTheNextStepAndRefusesANamedStep) {
  const Scenario s = load("paper-deadzone");
  ControllerRig rig(s, bus::Mode::kRealtime);
  rig.node.on_reference(reference_sample(s, 0), rig.io.now());
  for (std::int64_t k = 0; k < 10; ++k) rig.node.on_state(state_sample(s, k, some_state(k)), rig.io.now());
  rig.node.parameters()->on_request(request(1, "controller.k1", number(2.0), 500));
  ASSERT_EQ(rig.acks.size(), 1u);
  EXPECT_EQ(rig.acks[0].outcome, bus::ParameterOutcome::PARAMETER_REFUSED);
  EXPECT_NE(rig.acks[0].reason.find("a realtime run applies a change at its next step"), std::string::npos);
  rig.node.parameters()->on_request(request(2, "controller.k1", number(2.0), -1));
  EXPECT_EQ(rig.acks.size(), 1u) << "acknowledged when applied";
  rig.node.on_state(state_sample(s, 12, some_state(12)), rig.io.now());
  ASSERT_EQ(rig.acks.size(), 2u);
  EXPECT_EQ(rig.acks[1].outcome, bus::ParameterOutcome::PARAMETER_APPLIED);
  EXPECT_EQ(rig.acks[1].step, 12);
  EXPECT_DOUBLE_EQ(rig.acks[1].sim_time_s, 0.012);
}

TEST(Parameters, KeysAnotherServiceOwnsAreLeftToIt) {
  const Scenario s = load("paper-deadzone");
  ControllerRig rig(s, bus::Mode::kLockstep);
  rig.node.parameters()->on_request(request(1, "allocator.weights_B", number(1.0), 5));
  rig.node.parameters()->on_request(request(2, "step_s", number(0.002), 5));
  EXPECT_TRUE(rig.acks.empty());
  EXPECT_TRUE(rig.io.rejections.empty());
}

TEST(Parameters, TheServicesKeysWithTheirValues) {
  const Scenario s = load("paper-deadzone");
  ControllerRig rig(s, bus::Mode::kLockstep);
  std::vector<std::string> keys;
  for (const TunableKey& k : rig.node.parameters()->keys()) keys.push_back(k.key);
  EXPECT_EQ(keys, (std::vector<std::string>{"controller.k1", "controller.k2", "controller.adaptation_gain_Gamma",
                                            "controller.boundary_layer_delta"}));
  rig.node.parameters()->start();
  ASSERT_EQ(rig.values.size(), keys.size());
  EXPECT_EQ(rig.values[0].setting.value, 1.5);
  EXPECT_EQ(rig.values[0].step, -1);
  EXPECT_EQ(rig.values[0].service, "controller");
}

// `s` with one parameter change: KEY = TEXT from STEP on, as a scenario's parameter_changes[0].
Scenario with_change(const Scenario& s, std::int64_t step, const std::string& key, const std::string& text) {
  ParameterChange c;
  c.step = step;
  c.key = key;
  c.value = config::tunable_value_of_text(key, text);
  c.source = "parameter_changes[0]";
  Scenario tuned = s;
  tuned.parameter_changes = {c};
  return tuned;
}

// fly() of `s` with its trace rows.
Flight fly_traced(const Scenario& s, std::vector<TraceRow>& rows) {
  return fly(s, shipped_settings(), [&](const TraceRow& row, const ControllerDiagnostics&) { rows.push_back(row); });
}

TEST(Parameters, FlyHonoursTheScenariosParameterChanges) {
  const Scenario base = load("paper-deadzone");
  Scenario s = base;
  s.duration_s = 8.0;
  std::vector<TraceRow> a, b;
  const Flight fa = fly_traced(s, a);
  const Flight fb = fly_traced(with_change(s, 6500, "reference[0].value_deg", "2"), b);
  ASSERT_EQ(a.size(), b.size());
  ASSERT_EQ(a.size(), 8000u);
  // alpha's reference steps up at 7 s: 5 deg in the scenario, 2 deg with the change at step 6500.
  for (std::size_t k = 0; k < 7000; ++k) ASSERT_EQ(a[k].x, b[k].x) << k;
  EXPECT_DOUBLE_EQ(a[7500].r[0], 5.0 * kRadPerDeg);
  EXPECT_DOUBLE_EQ(b[7500].r[0], 2.0 * kRadPerDeg);
  EXPECT_NE(a[7500].x, b[7500].x);
  EXPECT_NE(fa.metrics.max_abs_alpha_deg, fb.metrics.max_abs_alpha_deg);
  bool changed = false;
  for (const node::EventRecord& e : fb.events) {
    if (e.id != EventId::kParameterChanged) continue;
    changed = true;
    EXPECT_EQ(e.step, 6500);
    EXPECT_EQ(e.source, "guidance");
  }
  EXPECT_TRUE(changed);
}

// The step of the run's first event `id` (-1: none).
std::int64_t first_event(const Flight& f, EventId id) {
  for (const node::EventRecord& e : f.events) {
    if (e.id == id) return e.step;
  }
  return -1;
}

TEST(Parameters, AnFdirThresholdChangedBeforeTheFaultDelaysItsDetection) {
  const Scenario s = load("fault-stuck-left-elevon-wls-detected");
  const Flight a = fly(s, shipped_settings());
  const Flight b = fly(with_change(s, 100, "fdir.detection.persistence_steps", "60"), shipped_settings());
  const std::int64_t at = first_event(a, EventId::kFaultDetected);
  ASSERT_GT(at, 100);
  EXPECT_EQ(first_event(b, EventId::kFaultDetected), at + 60 - s.fdir.detection.persistence_steps)
      << "the detection waits for 60 failing steps in a row instead of " << s.fdir.detection.persistence_steps;
  EXPECT_EQ(first_event(b, EventId::kParameterChanged), 100);
}

TEST(Parameters, TheAllocatorPresetChangesAtItsStep) {
  Scenario s = load("paper-deadzone");
  s.duration_s = 10.0;
  std::vector<TraceRow> a, b;
  const Flight fa = fly_traced(s, a);
  const Flight fb = fly_traced(with_change(s, 7200, "allocator", "wls"), b);
  for (std::size_t k = 0; k < 7200; ++k) ASSERT_EQ(a[k].u, b[k].u) << k;
  EXPECT_NE(a[7200].u, b[7200].u) << "wls allocates from step 7200";
  ASSERT_EQ(first_event(fb, EventId::kParameterChanged), 7200);
  EXPECT_EQ(first_event(fa, EventId::kParameterChanged), -1);
  for (const node::EventRecord& e : fb.events) {
    if (e.id != EventId::kParameterChanged) continue;
    EXPECT_EQ(e.text, "allocator = wls (was pseudo_inverse) from step 7200 (parameter_changes[0])");
  }
}

}  // namespace
}  // namespace fcs::test
