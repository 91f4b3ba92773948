#include "fcs/service/topics.hpp"

namespace fcs::service::profile {

const char* loop_writer(std::string_view topic_name, Mode mode) {
  return node::topic_info(topic_name).writer_profile(mode);
}
const char* loop_reader(std::string_view topic_name, Mode mode) {
  return node::topic_info(topic_name).reader_profile(mode);
}
const char* loop_writer(Mode mode) { return loop_writer(topic::kAircraftState, mode); }
const char* loop_reader(Mode mode) { return loop_reader(topic::kAircraftState, mode); }

}  // namespace fcs::service::profile
