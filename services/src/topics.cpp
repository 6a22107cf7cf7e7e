#include "talus/topics.hpp"

namespace talus {

const char* qos_class_name(QosClass c) {
  switch (c) {
    case QosClass::Sensor:
      return "sensor";
    case QosClass::Command:
      return "command";
    case QosClass::State:
      return "state";
    case QosClass::Safety:
      return "safety";
    case QosClass::Event:
      return "event";
    case QosClass::Operator:
      return "operator";
    case QosClass::Heartbeat:
      return "heartbeat";
  }
  return "?";
}

const char* device_name(msg::DeviceId id) { return id == msg::DEVICE_RIGHT ? "right" : "left"; }

namespace topics {
namespace {
std::string device_topic(msg::DeviceId d, const char* leaf) {
  return std::string("talus/") + device_name(d) + "/" + leaf;
}
}  // namespace

Topic<msg::SensorSample> sensor_sample(msg::DeviceId d) { return {device_topic(d, "sensor_sample"), QosClass::Sensor}; }
Topic<msg::ActuatorCommand> actuator_command(msg::DeviceId d) {
  return {device_topic(d, "actuator_command"), QosClass::Command};
}
Topic<msg::ControllerState> controller_state(msg::DeviceId d) {
  return {device_topic(d, "controller_state"), QosClass::State};
}
Topic<msg::SafetyStatus> safety_status() { return {"talus/safety/status", QosClass::Safety}; }
Topic<msg::SafetyEvent> safety_event() { return {"talus/safety/event", QosClass::Event}; }
Topic<msg::OperatorRequest> operator_request() { return {"talus/operator/request", QosClass::Operator}; }
Topic<msg::OperatorResponse> operator_response() { return {"talus/operator/response", QosClass::Event}; }
Topic<msg::Heartbeat> heartbeat() { return {"talus/heartbeat", QosClass::Heartbeat}; }

std::vector<TopicInfo> all(const std::vector<msg::DeviceId>& devices) {
  std::vector<TopicInfo> out;
  auto add = [&out](const auto& topic, const char* type) { out.push_back({topic.name, type, topic.qos}); };
  for (const auto d : devices) {
    add(sensor_sample(d), "talus::msg::SensorSample");
    add(actuator_command(d), "talus::msg::ActuatorCommand");
    add(controller_state(d), "talus::msg::ControllerState");
  }
  add(safety_status(), "talus::msg::SafetyStatus");
  add(safety_event(), "talus::msg::SafetyEvent");
  add(operator_request(), "talus::msg::OperatorRequest");
  add(operator_response(), "talus::msg::OperatorResponse");
  add(heartbeat(), "talus::msg::Heartbeat");
  return out;
}

}  // namespace topics
}  // namespace talus
