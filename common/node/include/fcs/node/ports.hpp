// What a node reads and writes on the bus, declared by the node itself: an input is a topic with the
// node's handler of its samples, an output a topic with the node's publisher. The service skeleton
// creates the bus table's endpoints for its service (the topics it produces and the ones it reads in
// this run's mode and shape) and connects each to the port of that topic; a port the table does not
// give the service, or a table endpoint the node has no port for, is a programming error it refuses
// at start. fcs-sim calls the nodes' step functions directly and uses no port.
#pragma once

#include "fcs/bus/verdict.hpp"
#include "fcs/node/node.hpp"

#include <functional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <typeindex>
#include <vector>

namespace fcs::node {

class Ports {
 public:
  struct Input {
    const char* topic;
    std::type_index type;
    std::function<void(const void* sample, TimePoint received)> on_sample;
    // Set when the node answers a sample the transport's value check refused (a fault command is
    // refused with an acknowledgement); empty: the transport rejects it (counted, logged).
    std::function<void(const void* sample, const Verdict& why)> on_invalid;
  };
  struct Output {
    const char* topic;
    std::type_index type;
    void* publisher;  // the node's std::function<void(const T&)>
  };

  template <class T, class OnSample>
  void input(const char* topic, OnSample on_sample) {
    inputs_.push_back({topic,
                       typeid(T),
                       [f = std::move(on_sample)](const void* s, TimePoint t) { f(*static_cast<const T*>(s), t); },
                       {}});
  }
  template <class T, class OnSample, class OnInvalid>
  void input(const char* topic, OnSample on_sample, OnInvalid on_invalid) {
    input<T>(topic, std::move(on_sample));
    inputs_.back().on_invalid = [g = std::move(on_invalid)](const void* s, const Verdict& v) {
      g(*static_cast<const T*>(s), v);
    };
  }
  template <class T>
  void output(const char* topic, std::function<void(const T&)>& publisher) {
    outputs_.push_back({topic, typeid(T), &publisher});
  }

  const std::vector<Input>& inputs() const { return inputs_; }
  const std::vector<Output>& outputs() const { return outputs_; }
  const Input* find_input(std::string_view topic) const {
    for (const Input& i : inputs_)
      if (topic == i.topic) return &i;
    return nullptr;
  }
  // The node's publisher of `topic`, whose samples are T; nullptr when it declares none. Throws
  // std::logic_error when it publishes another type there.
  template <class T>
  std::function<void(const T&)>* output_of(std::string_view topic) const {
    for (const Output& o : outputs_) {
      if (topic != o.topic) continue;
      if (o.type != typeid(T)) throw std::logic_error("the output port of " + std::string(topic) + " has another type");
      return static_cast<std::function<void(const T&)>*>(o.publisher);
    }
    return nullptr;
  }

 private:
  std::vector<Input> inputs_;
  std::vector<Output> outputs_;
};

}  // namespace fcs::node
