#pragma once
// Contracts Fast DDS must be told are bounded. fastddsgen 2.3 reports every struct with an enum
// member as unbounded (is_bounded() false), and Fast DDS 2.9 then silently turns a profile's
// data_sharing AUTOMATIC off. SensorSample and ActuatorCommand, the two 1 kHz contracts whose
// profiles ask for data-sharing, hold fixed-size fields only (numbers, booleans, enums, nested
// fixed structs: idl/SensorSample.idl, idl/ActuatorCommand.idl), so they are bounded by their
// generated maximum serialized size. bus::Participant registers them so, and so does the
// recorder's raw type, so that its readers share the writers' pools too.
#include <string>

namespace talus {

bool bounded_contract(const std::string& type_name);

}  // namespace talus
