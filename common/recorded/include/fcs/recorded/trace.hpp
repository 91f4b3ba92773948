// A recording's loop trace: the five loop topics' samples (aircraft_state, reference,
// virtual_command, surface_command, surface_state), decoded with the IDL recorded in the file, paired
// by their step index into trace.csv rows. In lockstep the rows are the plant's trace.csv to the bit;
// in realtime the plant's rows take the latest samples at each tick, so they differ where samples
// arrive late. fcs-export and fcs-refly both rebuild the recorded flight with it.
#pragma once

#include "fcs/idl_cdr.hpp"
#include "fcs/trace.hpp"

#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace fcs::recorded {

// A decoded leaf as a number (integers and enumerator-less kinds converted), and as an integer.
double number_of(const idl::Value& v);
std::int64_t integer_of(const idl::Value& v);

// Which part of a trace row a loop topic supplies.
enum class Part : unsigned { kX = 1, kR = 2, kV = 4, kU = 8, kGamma = 16 };

// Where a loop topic's step, sim time and array sit among the leaves of its recorded type.
struct LoopSlots {
  Part part = Part::kX;
  std::size_t step = 0;
  std::optional<std::size_t> time;  // sim_time_s (aircraft_state's goes into the row)
  std::size_t array = 0;            // its first entry
  std::size_t length = 0;
};
// nullopt for a topic that is not a loop topic, or whose recorded type lacks the step or the array.
std::optional<LoopSlots> loop_slots(const std::string& topic, const std::vector<idl::Leaf>& leaves);

class LoopTrace {
 public:
  // A complete step: its row, and when the recorder received its aircraft_state and surface_state (ns).
  struct Step {
    TraceRow row;
    std::uint64_t state_log_time = 0;
    std::uint64_t gamma_log_time = 0;
  };
  using Sink = std::function<void(const Step& step)>;
  // A step still incomplete once samples this many steps newer have arrived is given up (one of its
  // samples was not recorded).
  static constexpr std::int64_t kGiveUpAfterSteps = 1000;

  explicit LoopTrace(Sink sink) : sink_(std::move(sink)) {}
  // One decoded loop sample (values: one per leaf of its recorded type).
  void add(const LoopSlots& slots, const std::vector<idl::Value>& values, std::uint64_t log_time);
  // The end of the recording: the complete steps left go out, the others are counted.
  void finish() { emit(true); }
  std::uint64_t rows() const { return rows_; }
  std::uint64_t incomplete_steps() const { return incomplete_; }

 private:
  struct Partial {
    Step step;
    unsigned have = 0;
  };
  void emit(bool at_end);

  Sink sink_;
  std::map<std::int64_t, Partial> pending_;
  std::int64_t newest_ = 0;
  std::uint64_t rows_ = 0;
  std::uint64_t incomplete_ = 0;
};

}  // namespace fcs::recorded
