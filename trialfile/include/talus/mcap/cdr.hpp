#pragma once
// Decodes a serialized CDR payload exactly as on the wire (4-byte encapsulation header, then
// the body) against an IDL type, into JSON. Supports XCDR1 plain CDR (CDR_BE/CDR_LE, what
// Fast DDS 2.x writes) and XCDR2 plain CDR (CDR2_BE/LE) of final and appendable structs.
// Every read is bounds-checked; errors name the field path and byte offset.
#include <cstdint>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "talus/mcap/idl.hpp"

namespace talus::mcap::cdr {

class DecodeError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct DecodeOptions {
  bool enums_as_names = true;  // "DEVICE_RIGHT" instead of 1
  bool require_full = false;   // error if bytes remain after the root (beyond alignment padding)
};

// int64/uint64 become JSON integers; floats JSON numbers (NaN/inf as strings "nan", "inf").
nlohmann::json decode(const idl::Type& root, const uint8_t* data, std::size_t size, const DecodeOptions& opt = {});

// "CDR_LE", "PL_CDR_BE", ... for the representation identifier in the first two bytes.
std::string encapsulation_name(uint16_t id);

}  // namespace talus::mcap::cdr
