#pragma once
// Reading a bounded IDL string (string<N>) from CDR straight into its FixedString, for the
// generated <Stem>Cdr.cxx (talus_msgs). fastcdr's std::string overload builds a temporary
// std::string, one heap allocation per string longer than the small-string buffer: in a
// SafetyStatus taken at 200 Hz by the bridge and the controller, most of their per-tick
// allocations. Same result as that overload: the text up to the first NUL, cut at N.
#include <fastcdr/Cdr.h>
#include <fastcdr/exceptions/NotEnoughMemoryException.h>

#include <cstddef>
#include <cstdint>

#include "talus/msg/fixed_string.hpp"

namespace talus::msg {

template <std::size_t N>
void deserialize_bounded(eprosima::fastcdr::Cdr& dcdr, FixedString<N>& out) {
  std::uint32_t length = 0;  // CDR: the byte count, terminating NUL included
  dcdr >> length;
  char text[N + 1];
  const std::size_t keep = length < N + 1 ? length : N + 1;
  dcdr.deserializeArray(text, keep);  // throws NotEnoughMemoryException past the payload
  if (length > keep && !dcdr.jump(length - keep)) {
    throw eprosima::fastcdr::exception::NotEnoughMemoryException(
        eprosima::fastcdr::exception::NotEnoughMemoryException::NOT_ENOUGH_MEMORY_MESSAGE_DEFAULT);
  }
  out.assign(text, keep);
}

}  // namespace talus::msg
